// Praat TextGrids, long and short text form.
#include "core/text/textgrid_reader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(gesturegen::fuzz::as_text(data, size));
  gesturegen::fuzz::read_or_refuse([&] { gesturegen::parse_textgrid(text, "fuzz.TextGrid"); });
  return 0;
}
