// load_audio / resample / write_wav on files this test writes itself with libsndfile: every
// container and sample format the design names, mono and stereo, three rates. Checked: 16 kHz
// mono out, duration kept, a sine's frequency kept, a downmix is the channel average, and bad
// files give an InputError that names the file.
#include <gtest/gtest.h>
#include <sndfile.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/common/input_warning.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// Writes `frames` frames; channel_value(frame, channel) gives each sample.
void write_sound_file(const fs::path& path, int format, int channels, int rate, long frames,
                      const std::function<double(long, int)>& channel_value) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  ASSERT_TRUE(sf_format_check(&info)) << "libsndfile cannot write format " << std::hex << format;
  SNDFILE* file = sf_open(path.string().c_str(), SFM_WRITE, &info);
  ASSERT_NE(file, nullptr) << sf_strerror(nullptr);
  std::vector<double> interleaved(static_cast<size_t>(frames) * channels);
  for (long f = 0; f < frames; ++f)
    for (int c = 0; c < channels; ++c) interleaved[static_cast<size_t>(f) * channels + c] = channel_value(f, c);
  ASSERT_EQ(sf_writef_double(file, interleaved.data(), frames), frames);
  sf_close(file);
}

// Frequency from positive-going zero crossings over the middle 80 % (edges hold the resampler's
// start-up and fade).
double zero_crossing_frequency(const MonoAudio& audio) {
  const size_t first = audio.samples.size() / 10, last = audio.samples.size() * 9 / 10;
  int crossings = 0;
  size_t first_crossing = 0, last_crossing = 0;
  for (size_t i = first + 1; i < last; ++i)
    if (audio.samples[i - 1] < 0 && audio.samples[i] >= 0) {
      if (crossings == 0) first_crossing = i;
      last_crossing = i;
      ++crossings;
    }
  return (crossings - 1) / (double(last_crossing - first_crossing) / audio.sample_rate);
}

double middle_peak_amplitude(const MonoAudio& audio) {
  double peak = 0;
  for (size_t i = audio.samples.size() / 10; i < audio.samples.size() * 9 / 10; ++i)
    peak = std::max(peak, double(std::fabs(audio.samples[i])));
  return peak;
}

struct FormatCase {
  const char* name;
  int format;
  int channels;
  int rate;
  double amplitude_tolerance;  // lossy Vorbis needs more room than PCM
};

class LoadAudioFormats : public ::testing::TestWithParam<FormatCase> {};

TEST_P(LoadAudioFormats, GivesSixteenKilohertzMonoWithDurationFrequencyAndDownmixKept) {
  const FormatCase& c = GetParam();
  const fs::path dir = test::scratch_dir(std::string("audio-io-") + c.name);
  const fs::path path = dir / (std::string(c.name) + ((c.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC  ? ".flac"
                                                      : (c.format & SF_FORMAT_TYPEMASK) == SF_FORMAT_OGG ? ".ogg"
                                                                                                          : ".wav"));
  const double frequency = 440.0, seconds = 1.5;
  const long frames = std::lround(seconds * c.rate);
  // Left 0.6·sin, right 0.2·sin (when stereo): the average has amplitude 0.4.
  const double left = c.channels == 2 ? 0.6 : 0.4, right = 0.2;
  write_sound_file(path, c.format, c.channels, c.rate, frames, [&](long f, int channel) {
    return (channel == 0 ? left : right) * std::sin(2 * kPi * frequency * f / c.rate);
  });

  const MonoAudio audio = load_audio(path);
  EXPECT_EQ(audio.sample_rate, 16000);
  EXPECT_EQ(audio.samples.size(), size_t(std::lround(frames * 16000.0 / c.rate)));
  EXPECT_NEAR(audio.duration_s(), seconds, 1.0 / 16000);
  EXPECT_NEAR(zero_crossing_frequency(audio), frequency, 0.5);
  EXPECT_NEAR(middle_peak_amplitude(audio), 0.4, c.amplitude_tolerance);
}

INSTANTIATE_TEST_SUITE_P(
    EveryFormat, LoadAudioFormats,
    ::testing::Values(FormatCase{"wav_int16_stereo_44k", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 2, 44100, 0.004},
                      FormatCase{"wav_int24_mono_8k", SF_FORMAT_WAV | SF_FORMAT_PCM_24, 1, 8000, 0.004},
                      FormatCase{"wav_int32_stereo_16k", SF_FORMAT_WAV | SF_FORMAT_PCM_32, 2, 16000, 0.004},
                      FormatCase{"wav_float_mono_44k", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1, 44100, 0.004},
                      FormatCase{"wav_float_stereo_8k", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 2, 8000, 0.004},
                      FormatCase{"flac_stereo_44k", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 2, 44100, 0.004},
                      FormatCase{"flac_mono_16k", SF_FORMAT_FLAC | SF_FORMAT_PCM_24, 1, 16000, 0.004},
                      FormatCase{"ogg_stereo_44k", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 2, 44100, 0.03},
                      FormatCase{"ogg_mono_16k", SF_FORMAT_OGG | SF_FORMAT_VORBIS, 1, 16000, 0.03}),
    [](const ::testing::TestParamInfo<FormatCase>& info) { return std::string(info.param.name); });

TEST(LoadAudio, SixteenKilohertzInt16MonoComesBackSampleForSample) {
  const fs::path path = test::scratch_dir("audio-io-exact") / "exact.wav";
  const std::vector<short> values = {0, 1, -1, 16384, -16384, 32767, -32768, 1234};
  // Written as raw shorts: libsndfile's double → PCM16 scaling (×32767) would not be exact.
  SF_INFO info{};
  info.samplerate = 16000;
  info.channels = 1;
  info.format = SF_FORMAT_WAV | SF_FORMAT_PCM_16;
  SNDFILE* file = sf_open(path.string().c_str(), SFM_WRITE, &info);
  ASSERT_NE(file, nullptr);
  ASSERT_EQ(sf_writef_short(file, values.data(), sf_count_t(values.size())), sf_count_t(values.size()));
  sf_close(file);
  const MonoAudio audio = load_audio(path);
  ASSERT_EQ(audio.samples.size(), values.size());
  for (size_t i = 0; i < values.size(); ++i) EXPECT_EQ(audio.samples[i], values[i] / 32768.0f) << i;
}

TEST(LoadAudio, OppositeChannelsCancelInTheDownmix) {
  const fs::path path = test::scratch_dir("audio-io-cancel") / "cancel.wav";
  write_sound_file(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 2, 16000, 8000,
                   [](long f, int c) { return (c == 0 ? 0.5 : -0.5) * std::sin(2 * kPi * 300 * f / 16000.0); });
  const MonoAudio audio = load_audio(path);
  for (float v : audio.samples) ASSERT_EQ(v, 0.0f);
}

TEST(LoadAudio, FourChannelsAreAveraged) {
  const fs::path path = test::scratch_dir("audio-io-quad") / "quad.wav";
  write_sound_file(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 4, 16000, 100, [](long, int c) { return 0.1 * (c + 1); });
  const MonoAudio audio = load_audio(path);
  for (float v : audio.samples) ASSERT_NEAR(v, 0.25, 1e-6);
}

void expect_input_error_naming(const fs::path& path, const std::string& also) {
  try {
    load_audio(path);
    FAIL() << path << " was accepted";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(path.string()), std::string::npos) << message;
    EXPECT_NE(message.find(also), std::string::npos) << message;
    EXPECT_EQ(e.source(), path.string());
  }
}

TEST(LoadAudio, MissingFileIsAnInputErrorNamingIt) {
  expect_input_error_naming(test::scratch_dir("audio-io-missing") / "nowhere.wav", "no such file");
}

TEST(LoadAudio, TextFileRenamedWavIsAnInputErrorNamingIt) {
  const fs::path path = test::scratch_dir("audio-io-text") / "notes.wav";
  std::ofstream(path) << "these are not samples\n";
  expect_input_error_naming(path, "cannot be read as audio");
}

TEST(LoadAudio, ZeroFrameWavIsAnInputErrorNamingIt) {
  const fs::path path = test::scratch_dir("audio-io-empty") / "empty.wav";
  write_sound_file(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 1, 16000, 0, [](long, int) { return 0.0; });
  ASSERT_TRUE(fs::exists(path));
  expect_input_error_naming(path, "no audio");
}

TEST(LoadAudio, NanInAFloatWavIsAnInputErrorNamingFileAndFrame) {
  const fs::path path = test::scratch_dir("audio-io-nan") / "nan.wav";
  write_sound_file(path, SF_FORMAT_WAV | SF_FORMAT_FLOAT, 2, 16000, 50,
                   [](long f, int c) { return f == 17 && c == 1 ? std::nan("") : 0.1; });
  expect_input_error_naming(path, "frame 17, channel 1");
}

TEST(LoadAudio, AFolderIsAnInputError) {
  expect_input_error_naming(test::scratch_dir("audio-io-folder"), "folder");
}

// A RIFF/WAVE file written byte by byte: 16-bit PCM mono at `rate` whose data chunk header
// declares `declared_bytes` and which holds `samples`.
std::string pcm16_wav_bytes(uint32_t declared_bytes, const std::vector<int16_t>& samples, uint32_t rate = 16000) {
  std::string bytes;
  auto u32 = [&](uint32_t v) { for (int i = 0; i < 4; ++i) bytes.push_back(char((v >> (8 * i)) & 0xff)); };
  auto u16 = [&](uint16_t v) { for (int i = 0; i < 2; ++i) bytes.push_back(char((v >> (8 * i)) & 0xff)); };
  bytes += "RIFF";
  u32(declared_bytes > 0xFFFFFFFFu - 36 ? 0xFFFFFFFFu : 36 + declared_bytes);
  bytes += "WAVEfmt ";
  u32(16), u16(1), u16(1), u32(rate), u32(rate * 2), u16(2), u16(16);
  bytes += "data";
  u32(declared_bytes);
  for (int16_t s : samples) u16(static_cast<uint16_t>(s));
  return bytes;
}

// Regression (issue #18): a header claiming 4 GB of samples over 64 bytes of them was read as
// 2 ms of speech without a word. It is still read — a cut-short recording is worth using — but
// the user is told what the header promised and what the file holds.
TEST(LoadAudio, AWavCutShortOfItsHeaderIsReadWithAWarningSayingSo) {
  const fs::path path = test::scratch_dir("audio-io-cut-short") / "cut.wav";
  std::vector<int16_t> samples(32);
  for (size_t i = 0; i < samples.size(); ++i) samples[i] = static_cast<int16_t>(1000 * (i % 7));
  std::ofstream(path, std::ios::binary) << pcm16_wav_bytes(0xFFFFFFF0u, samples);
  ASSERT_EQ(fs::file_size(path), 44u + 64u);

  std::vector<std::string> warnings;
  MonoAudio audio;
  {
    const ScopedInputWarningSink collect([&](const std::string& m) { warnings.push_back(m); });
    audio = load_audio(path);
  }

  ASSERT_EQ(audio.samples.size(), 32u);
  EXPECT_FLOAT_EQ(audio.samples[3], 3000.0f / 32768.0f);
  ASSERT_EQ(warnings.size(), 1u);
  const std::string& warning = warnings[0];
  EXPECT_EQ(warning.rfind(path.string() + ": data: ", 0), 0u) << warning;
  // 0xFFFFFFF0 bytes of 16-bit mono at 16 kHz are 134,217.728 s; 64 bytes are 2 ms.
  EXPECT_NE(warning.find("134217.728 s"), std::string::npos) << warning;
  EXPECT_NE(warning.find("0.002 s (64 bytes)"), std::string::npos) << warning;
  EXPECT_NE(warning.find("cut short"), std::string::npos) << warning;
}

TEST(LoadAudio, AWholeWavGivesNoWarning) {
  const fs::path path = test::scratch_dir("audio-io-whole") / "whole.wav";
  std::ofstream(path, std::ios::binary) << pcm16_wav_bytes(64, std::vector<int16_t>(32, 100));
  std::vector<std::string> warnings;
  {
    const ScopedInputWarningSink collect([&](const std::string& m) { warnings.push_back(m); });
    EXPECT_EQ(load_audio(path).samples.size(), 32u);
  }
  EXPECT_TRUE(warnings.empty()) << warnings[0];
}

TEST(LoadAudio, SpeechLongerThanTwoHoursIsRefused) {
  // 7201 frames at 1 Hz: 7201 s of audio in 14 kB, one second over the limit (input_limits.h).
  const fs::path path = test::scratch_dir("audio-io-long") / "long.wav";
  write_sound_file(path, SF_FORMAT_WAV | SF_FORMAT_PCM_16, 1, 1, 7201, [](long, int) { return 0.0; });
  expect_input_error_naming(path, "longer than 7200.000 s");
}

// Optional tier: a real 62 s recording (third-party sample beside the checkout).
TEST(LoadAudio, RealSpeechSampleLoadsToAbout62Seconds) {
  const auto shared = test::shared_data_dir();
  if (!shared || !fs::exists(*shared / "speech" / "beat2_2_scott_0_2_2.wav")) GTEST_SKIP() << "no shared data";
  const MonoAudio audio = load_audio(*shared / "speech" / "beat2_2_scott_0_2_2.wav");
  EXPECT_EQ(audio.sample_rate, 16000);
  EXPECT_NEAR(audio.duration_s(), 62.0, 1.5);
  EXPECT_GT(middle_peak_amplitude(audio), 0.01);  // speech, not silence
}

TEST(Resample, KeepsDurationAndFrequencyBothWays) {
  MonoAudio tone;
  tone.sample_rate = 16000;
  tone.samples.resize(16000);
  for (size_t i = 0; i < tone.samples.size(); ++i) tone.samples[i] = float(0.5 * std::sin(2 * kPi * 1000 * i / 16000.0));
  const MonoAudio up = resample(tone, 22050);
  EXPECT_EQ(up.sample_rate, 22050);
  EXPECT_EQ(up.samples.size(), 22050u);
  EXPECT_NEAR(zero_crossing_frequency(up), 1000, 0.5);
  const MonoAudio back = resample(up, 16000);
  ASSERT_EQ(back.samples.size(), tone.samples.size());
  for (size_t i = 1000; i < 15000; ++i) ASSERT_NEAR(back.samples[i], tone.samples[i], 2e-3) << i;
}

TEST(Resample, SameRateIsACopyAndBadRatesAreInputErrors) {
  MonoAudio audio;
  audio.samples = {0.1f, -0.2f, 0.3f};
  EXPECT_EQ(resample(audio, 16000).samples, audio.samples);
  EXPECT_THROW(resample(audio, 0), InputError);
  EXPECT_THROW(resample(audio, 16000 * 300), InputError);
}

TEST(WriteWav, RoundTripsToWithinOneInt16StepAndClipsOutOfRangeValues) {
  const fs::path path = test::scratch_dir("audio-io-write") / "out.wav";
  MonoAudio audio;
  for (int i = 0; i < 1000; ++i) audio.samples.push_back(float(0.9 * std::sin(i * 0.05)));
  audio.samples.push_back(1.5f);    // clipped to the largest positive value
  audio.samples.push_back(-1.5f);   // and the largest negative one, not wrapped around
  write_wav(path, audio);
  SF_INFO info{};
  SNDFILE* file = sf_open(path.string().c_str(), SFM_READ, &info);
  ASSERT_NE(file, nullptr);
  sf_close(file);
  EXPECT_EQ(info.format, SF_FORMAT_WAV | SF_FORMAT_PCM_16);
  EXPECT_EQ(info.channels, 1);
  EXPECT_EQ(info.samplerate, 16000);
  const MonoAudio back = load_audio(path);
  ASSERT_EQ(back.samples.size(), audio.samples.size());
  for (size_t i = 0; i < 1000; ++i) ASSERT_NEAR(back.samples[i], audio.samples[i], 1.0 / 32768) << i;
  EXPECT_GT(back.samples[1000], 0.999f);
  EXPECT_LT(back.samples[1001], -0.999f);
}

TEST(WriteWav, NonFiniteSamplesAreRefusedAndTheOldFileIsKept) {
  const fs::path dir = test::scratch_dir("audio-io-write-nan");
  const fs::path path = dir / "keep.wav";
  MonoAudio good;
  good.samples.assign(100, 0.25f);
  write_wav(path, good);
  const std::vector<float> before = load_audio(path).samples;
  MonoAudio bad = good;
  bad.samples[42] = std::nanf("");
  try {
    write_wav(path, bad);
    FAIL() << "NaN written";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("samples[42]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(load_audio(path).samples, before);
  // Nothing but the target is left in the folder (no temp file).
  int entries = 0;
  for (const auto& entry : fs::directory_iterator(dir)) entries += entry.exists();
  EXPECT_EQ(entries, 1);
}

TEST(WriteWav, MissingFolderIsAnInputError) {
  MonoAudio audio;
  audio.samples.assign(10, 0.0f);
  EXPECT_THROW(write_wav(test::scratch_dir("audio-io-nofolder") / "no" / "such" / "x.wav", audio), InputError);
}

}  // namespace
}  // namespace gesturegen
