#pragma once
// Speech audio as the models see it: 16 kHz mono float32, nominally in [-1, 1] (DESIGN §4).
// Times are seconds; sample i lies at i / sample_rate seconds.
#include <filesystem>
#include <string>
#include <vector>

namespace gesturegen {

constexpr int kModelSampleRate = 16000;

struct MonoAudio {
  // Mono samples, nominally in [-1, 1]. Integer files map to [-1, 1) as libsndfile scales them;
  // float files keep their values and band-limited resampling may overshoot ±1 by a little.
  std::vector<float> samples;
  int sample_rate = kModelSampleRate;  // Hz
  double duration_s() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

// Reads anything libsndfile reads (WAV int16/24/32/float, FLAC, OGG, …; any channel count and
// rate), downmixes to mono by averaging channels and resamples to 16 kHz with libsamplerate
// (SRC_SINC_BEST_QUALITY; see resample for the output length).
// Throws InputError naming the file for a missing, unreadable, empty (0 frames) or non-finite
// (NaN/inf samples) file.
MonoAudio load_audio(const std::filesystem::path& path);

// Averages `frames` frames of `channels` interleaved channels into mono samples appended to
// `mono` — how load_audio mixes a file down and the Python module mixes an array, so both give
// the same numbers. Throws InputError(source, "frame F, channel C") for a non-finite value (F
// counts the samples `mono` already holds) and for fewer than 1 channel.
void append_mixed_down(std::vector<float>& mono, const float* interleaved, size_t frames, int channels,
                       const std::string& source);

// Resamples mono audio to `target_rate` Hz with libsamplerate, SRC_SINC_BEST_QUALITY. The output
// has exactly lround(n · target_rate / sample_rate) samples, so the duration is preserved to
// within half a sample. The same rate returns a copy. Throws InputError for a rate ≤ 0 or a
// ratio libsamplerate cannot do (beyond 256:1).
MonoAudio resample(const MonoAudio& audio, int target_rate);

// Writes 16-bit PCM mono WAV at audio.sample_rate, atomically (temp file, then rename).
// Samples outside [-1, 1] are clipped. Throws InputError naming the path for non-finite
// samples, a rate ≤ 0, a missing folder or a failed write; the target is then untouched.
void write_wav(const std::filesystem::path& path, const MonoAudio& audio);

}  // namespace gesturegen
