// Audio files through load_audio (libsndfile: WAV, RF64, FLAC, OGG …; our WAV chunk walker, the
// downmix, the duration limit, the resampler).
#include "core/audio/audio_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static gesturegen::fuzz::InputFile file("input.wav");
  const auto& path = file.write(data, size);
  gesturegen::fuzz::read_or_refuse([&] { gesturegen::load_audio(path); });
  return 0;
}
