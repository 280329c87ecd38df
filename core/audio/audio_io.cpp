#include "core/audio/audio_io.h"

#include <samplerate.h>
#include <sndfile.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <system_error>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"

namespace gesturegen {

namespace fs = std::filesystem;

namespace {

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

// Reads every frame (interleaved) rather than trusting SF_INFO::frames, which some containers
// (OGG, piped WAV) only estimate.
std::vector<float> read_interleaved(SNDFILE* file, int channels) {
  constexpr sf_count_t kChunkFrames = 1 << 16;
  std::vector<float> interleaved;
  std::vector<float> chunk(static_cast<size_t>(kChunkFrames) * channels);
  for (;;) {
    const sf_count_t got = sf_readf_float(file, chunk.data(), kChunkFrames);
    if (got <= 0) break;
    interleaved.insert(interleaved.end(), chunk.begin(), chunk.begin() + got * channels);
  }
  return interleaved;
}

}  // namespace

MonoAudio load_audio(const fs::path& path) {
  const std::string source = path.string();
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(source, "", "no such file");
  if (fs::is_directory(path, error)) throw InputError(source, "", "is a folder, not an audio file");

  SF_INFO info{};
  SndfilePtr file(sf_open(source.c_str(), SFM_READ, &info));
  if (!file)
    throw InputError(source, "", std::string("cannot be read as audio: ") + sf_strerror(nullptr));
  if (info.channels <= 0 || info.samplerate <= 0)
    throw InputError(source, "header", "has " + std::to_string(info.channels) + " channels at " +
                                           std::to_string(info.samplerate) + " Hz");
  // Integer formats come back scaled to [-1, 1); float formats keep their values.
  const std::vector<float> interleaved = read_interleaved(file.get(), info.channels);
  const size_t frames = interleaved.size() / static_cast<size_t>(info.channels);
  if (frames == 0) throw InputError(source, "", "contains no audio (0 frames)");

  MonoAudio mono;
  mono.sample_rate = info.samplerate;
  mono.samples.resize(frames);
  for (size_t f = 0; f < frames; ++f) {
    double sum = 0;
    for (int c = 0; c < info.channels; ++c) {
      const float value = interleaved[f * info.channels + c];
      if (!std::isfinite(value))
        throw InputError(source, "frame " + std::to_string(f) + ", channel " + std::to_string(c),
                         "is not a finite number");
      sum += value;
    }
    mono.samples[f] = static_cast<float>(sum / info.channels);
  }
  return resample(mono, kModelSampleRate);
}

MonoAudio resample(const MonoAudio& audio, int target_rate) {
  if (target_rate <= 0)
    throw InputError("resample", "target_rate", "must be positive, got " + std::to_string(target_rate));
  if (audio.sample_rate <= 0)
    throw InputError("resample", "sample_rate", "must be positive, got " + std::to_string(audio.sample_rate));
  if (audio.sample_rate == target_rate || audio.samples.empty()) {
    MonoAudio same = audio;
    same.sample_rate = target_rate;
    return same;
  }
  const double ratio = double(target_rate) / double(audio.sample_rate);
  if (src_is_valid_ratio(ratio) == 0)
    throw InputError("resample", "target_rate",
                     "cannot convert " + std::to_string(audio.sample_rate) + " Hz to " +
                         std::to_string(target_rate) + " Hz (more than 256:1)");
  const long wanted = std::lround(double(audio.samples.size()) * ratio);

  // Room for a few frames more than wanted: libsamplerate may emit one extra on rounding.
  std::vector<float> out(static_cast<size_t>(wanted) + 16, 0.0f);
  SRC_DATA data{};
  data.data_in = audio.samples.data();
  data.input_frames = static_cast<long>(audio.samples.size());
  data.data_out = out.data();
  data.output_frames = static_cast<long>(out.size());
  data.end_of_input = 1;
  data.src_ratio = ratio;
  const int status = src_simple(&data, SRC_SINC_BEST_QUALITY, 1);
  if (status != 0) throw InputError("resample", "", std::string("libsamplerate failed: ") + src_strerror(status));

  // Exactly `wanted` samples: a missing last sample (libsamplerate's rounding) is zero, which is
  // what a band-limited signal decays to past its end.
  out.resize(static_cast<size_t>(data.output_frames_gen));
  out.resize(static_cast<size_t>(wanted), 0.0f);
  MonoAudio result;
  result.sample_rate = target_rate;
  result.samples = std::move(out);
  return result;
}

void write_wav(const fs::path& path, const MonoAudio& audio) {
  const std::string target = path.string();
  if (audio.sample_rate <= 0)
    throw InputError(target, "sample_rate", "must be positive, got " + std::to_string(audio.sample_rate));
  for (size_t i = 0; i < audio.samples.size(); ++i)
    if (!std::isfinite(audio.samples[i]))
      throw InputError(target, "samples[" + std::to_string(i) + "]", "is not a finite number");

  write_file_atomically(path, [&](const fs::path& temp) {
    SF_INFO info{};
    info.samplerate = audio.sample_rate;
    info.channels = 1;
    info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
    SndfilePtr file(sf_open(temp.string().c_str(), SFM_WRITE, &info));
    if (!file) throw InputError(target, "", std::string("cannot be written: ") + sf_strerror(nullptr));
    // Without clipping, libsndfile wraps values beyond ±1 around to the other sign.
    sf_command(file.get(), SFC_SET_CLIPPING, nullptr, SF_TRUE);
    const auto frames = static_cast<sf_count_t>(audio.samples.size());
    if (frames > 0 && sf_writef_float(file.get(), audio.samples.data(), frames) != frames)
      throw InputError(target, "", std::string("could not be written: ") + sf_strerror(file.get()));
    // sf_close flushes the header; a failure there is a failed write too.
    if (sf_close(file.release()) != 0) throw InputError(target, "", "could not be written (disk full?)");
  });
}

}  // namespace gesturegen
