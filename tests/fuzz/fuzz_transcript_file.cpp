// Any transcript file as read_transcript sees it: the encoding (UTF-8 with or without a BOM,
// UTF-16 either way round), then the form by content (TextGrid, JSON, plain text).
#include "core/text/transcript_io.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static gesturegen::fuzz::InputFile file("input.txt");
  const auto& path = file.write(data, size);
  gesturegen::fuzz::read_or_refuse([&] { gesturegen::read_transcript(path); });
  return 0;
}
