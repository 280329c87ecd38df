#pragma once
// Speech audio as the models see it: 16 kHz mono float32 in [-1, 1] (DESIGN §4).
#include <filesystem>
#include <vector>

namespace gesturegen {

constexpr int kModelSampleRate = 16000;

struct MonoAudio {
  std::vector<float> samples;  // mono, in [-1, 1]
  int sample_rate = kModelSampleRate;
  double duration_s() const { return sample_rate > 0 ? double(samples.size()) / sample_rate : 0.0; }
};

// Reads anything libsndfile reads (WAV int16/24/32/float, FLAC, OGG, …; any channel count and
// rate), downmixes to mono by averaging channels and resamples to 16 kHz with libsamplerate.
// Throws InputError naming the file for a missing, unreadable, empty or non-finite file.
MonoAudio load_audio(const std::filesystem::path& path);

// Resamples mono audio to `target_rate` (libsamplerate, best quality).
MonoAudio resample(const MonoAudio& audio, int target_rate);

// Writes 16-bit PCM mono WAV atomically.
void write_wav(const std::filesystem::path& path, const MonoAudio& audio);

}  // namespace gesturegen
