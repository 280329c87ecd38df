#pragma once
// Where a WAV file's samples are and how many bytes of them its header promises, read from the
// RIFF chunk headers directly: libsndfile quietly shortens a data chunk that runs past the end
// of the file, so only this tells a cut-short file (or one written by a streaming tool that
// never went back to fill in the size) from a whole one.
#include <cstdint>
#include <optional>

namespace gesturegen {

struct WavDataChunk {
  std::uint64_t offset = 0;          // bytes from the start of the file to the first sample
  std::uint64_t declared_bytes = 0;  // what the chunk header (or RF64's ds64) says
  std::uint64_t present_bytes = 0;   // what the file holds from offset on (at most declared)
  bool cut_short() const { return present_bytes < declared_bytes; }
};

// The data chunk of the RIFF/RIFX/RF64 WAVE file open on `fd`; nullopt for other files and for a
// file whose chunk headers end before a data chunk. Reads with pread, so the descriptor's
// position is left alone: load_audio opens a file once, and libsndfile decodes from the same
// descriptor.
std::optional<WavDataChunk> find_wav_data_chunk(int fd);

}  // namespace gesturegen
