#include "core/audio/wav_data_chunk.h"

#include <algorithm>
#include <cstring>
#include <cerrno>

#include <sys/stat.h>
#include <unistd.h>

namespace gesturegen {

namespace {

std::uint64_t unsigned_at(const unsigned char* bytes, int count, bool big_endian) {
  std::uint64_t value = 0;
  for (int i = 0; i < count; ++i) {
    const int shift = 8 * (big_endian ? count - 1 - i : i);
    value |= std::uint64_t{bytes[i]} << shift;
  }
  return value;
}

// Exactly `count` bytes at `offset`, or false.
bool read_at(int fd, std::uint64_t offset, unsigned char* bytes, size_t count) {
  size_t done = 0;
  while (done < count) {
    const ssize_t got = ::pread(fd, bytes + done, count - done, static_cast<off_t>(offset + done));
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return false;
    done += size_t(got);
  }
  return true;
}

}  // namespace

std::optional<WavDataChunk> find_wav_data_chunk(int fd) {
  struct stat status {};
  if (::fstat(fd, &status) != 0 || status.st_size < 12) return std::nullopt;
  const auto file_bytes = static_cast<std::uint64_t>(status.st_size);
  unsigned char header[12];
  if (!read_at(fd, 0, header, 12)) return std::nullopt;
  const bool riff = std::memcmp(header, "RIFF", 4) == 0, rifx = std::memcmp(header, "RIFX", 4) == 0,
             rf64 = std::memcmp(header, "RF64", 4) == 0;
  if ((!riff && !rifx && !rf64) || std::memcmp(header + 8, "WAVE", 4) != 0) return std::nullopt;

  std::optional<std::uint64_t> rf64_data_bytes;  // from the ds64 chunk, which comes first in RF64
  std::uint64_t at = 12;
  while (at + 8 <= file_bytes) {
    unsigned char chunk[8];
    if (!read_at(fd, at, chunk, 8)) return std::nullopt;
    std::uint64_t size = unsigned_at(chunk + 4, 4, rifx);
    if (rf64 && std::memcmp(chunk, "ds64", 4) == 0 && size >= 16) {
      unsigned char ds64[16];
      if (!read_at(fd, at + 8, ds64, 16)) return std::nullopt;
      rf64_data_bytes = unsigned_at(ds64 + 8, 8, false);  // riffSize, then dataSize
    }
    if (std::memcmp(chunk, "data", 4) == 0) {
      if (rf64 && size == 0xFFFFFFFFu && rf64_data_bytes) size = *rf64_data_bytes;
      WavDataChunk data;
      data.offset = at + 8;
      data.declared_bytes = size;
      data.present_bytes = std::min(size, file_bytes - data.offset);
      return data;
    }
    at += 8 + size + (size & 1);  // chunks are padded to an even length
  }
  return std::nullopt;
}

}  // namespace gesturegen
