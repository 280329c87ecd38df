#include "core/audio/audio_io.h"

#include <samplerate.h>
#include <sndfile.h>
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <system_error>

#include "core/audio/wav_data_chunk.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/input_limits.h"
#include "core/common/input_warning.h"

namespace gesturegen {

namespace fs = std::filesystem;

namespace {

struct SndfileCloser {
  void operator()(SNDFILE* file) const { sf_close(file); }
};
using SndfilePtr = std::unique_ptr<SNDFILE, SndfileCloser>;

struct DescriptorCloser {
  int fd;
  ~DescriptorCloser() { ::close(fd); }
};

// Bytes per sample of the PCM and float subtypes (0 for compressed ones: ADPCM, GSM, …).
int bytes_per_sample(int format) {
  switch (format & SF_FORMAT_SUBMASK) {
    case SF_FORMAT_PCM_S8: case SF_FORMAT_PCM_U8: case SF_FORMAT_ULAW: case SF_FORMAT_ALAW: return 1;
    case SF_FORMAT_PCM_16: return 2;
    case SF_FORMAT_PCM_24: return 3;
    case SF_FORMAT_PCM_32: case SF_FORMAT_FLOAT: return 4;
    case SF_FORMAT_DOUBLE: return 8;
    default: return 0;
  }
}

std::string seconds_text(double seconds) {
  char text[64];
  std::snprintf(text, sizeof text, "%.3f s", seconds);
  return text;
}

// A WAV whose header promises more samples than the file holds was cut short (a copy or a
// recording that stopped) or written by a streaming tool that never filled in the size.
// libsndfile reads what is there; the user hears about the difference.
void warn_when_cut_short(const fs::path& path, int fd, const SF_INFO& info) {
  const int type = info.format & SF_FORMAT_TYPEMASK;
  if (type != SF_FORMAT_WAV && type != SF_FORMAT_WAVEX && type != SF_FORMAT_RF64) return;
  const std::optional<WavDataChunk> data = find_wav_data_chunk(fd);
  if (!data || !data->cut_short()) return;
  const int frame_bytes = bytes_per_sample(info.format) * info.channels;
  std::string what = std::to_string(data->declared_bytes) + " bytes of samples, but the file holds " +
                     std::to_string(data->present_bytes);
  if (frame_bytes > 0)
    what = seconds_text(double(data->declared_bytes / frame_bytes) / info.samplerate) + " of audio (" +
           std::to_string(data->declared_bytes) + " bytes), but the file holds " +
           seconds_text(double(data->present_bytes / frame_bytes) / info.samplerate) + " (" +
           std::to_string(data->present_bytes) + " bytes)";
  report_input_warning(path.string(), "data",
                       "the header declares " + what +
                           ": the file was cut short or its size never filled in; using the audio that is there");
}

}  // namespace

MonoAudio load_audio(const fs::path& path) {
  const std::string source = path.string();
  std::error_code error;
  if (!fs::exists(path, error)) throw InputError(source, "", "no such file");
  if (fs::is_directory(path, error)) throw InputError(source, "", "is a folder, not an audio file");

  // One open for the whole read: the header check and libsndfile share the descriptor.
  const int fd = ::open(source.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(source, "", std::string("cannot be read as audio: ") + std::strerror(errno));
  const DescriptorCloser close_fd{fd};  // declared before `file`, so closed after it
  SF_INFO info{};
  SndfilePtr file(sf_open_fd(fd, SFM_READ, &info, SF_FALSE));
  if (!file)
    throw InputError(source, "", std::string("cannot be read as audio: ") + sf_strerror(nullptr));
  if (info.channels <= 0 || info.samplerate <= 0)
    throw InputError(source, "header", "has " + std::to_string(info.channels) + " channels at " +
                                           std::to_string(info.samplerate) + " Hz");
  const double max_frames = limits::kMaxAudioSeconds * info.samplerate;
  auto too_long = [&] {
    return InputError(source, "", "is longer than " + seconds_text(limits::kMaxAudioSeconds) +
                                      ", the longest speech gesturegen reads at once: split it");
  };
  // SF_INFO::frames is what the header declares (some containers, OGG or piped WAV, only
  // estimate it): refused early when it is too long, and counted again while reading.
  if (double(info.frames) > max_frames) throw too_long();
  warn_when_cut_short(path, fd, info);

  // Downmixed chunk by chunk, so memory holds mono samples only. Integer formats come back
  // scaled to [-1, 1); float formats keep their values.
  const int channels = info.channels;
  const sf_count_t chunk_frames = std::max<sf_count_t>(1, (sf_count_t{1} << 16) / channels);
  std::vector<float> chunk(static_cast<size_t>(chunk_frames) * channels);
  MonoAudio mono;
  mono.sample_rate = info.samplerate;
  for (;;) {
    const sf_count_t got = sf_readf_float(file.get(), chunk.data(), chunk_frames);
    if (got <= 0) break;
    if (double(mono.samples.size()) + double(got) > max_frames) throw too_long();
    append_mixed_down(mono.samples, chunk.data(), static_cast<size_t>(got), channels, source);
  }
  if (mono.samples.empty()) throw InputError(source, "", "contains no audio (0 frames)");
  return resample(mono, kModelSampleRate);
}

void append_mixed_down(std::vector<float>& mono, const float* interleaved, size_t frames, int channels,
                       const std::string& source) {
  if (channels < 1) throw InputError(source, "channels", "must be at least 1, got " + std::to_string(channels));
  for (size_t f = 0; f < frames; ++f) {
    double sum = 0;
    for (int c = 0; c < channels; ++c) {
      const float value = interleaved[f * size_t(channels) + size_t(c)];
      if (!std::isfinite(value))
        throw InputError(source, "frame " + std::to_string(mono.size()) + ", channel " + std::to_string(c),
                         "is not a finite number");
      sum += value;
    }
    mono.push_back(static_cast<float>(sum / channels));
  }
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
