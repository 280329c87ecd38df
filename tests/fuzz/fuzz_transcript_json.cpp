// JSON transcripts; what the reader accepts, the writer writes and the reader reads again.
#include <optional>

#include "core/text/transcript_json.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(gesturegen::fuzz::as_text(data, size));
  std::optional<gesturegen::Transcript> words;
  gesturegen::fuzz::read_or_refuse([&] { words = gesturegen::parse_transcript_json(text, "fuzz.json"); });
  if (words) {
    // Not under read_or_refuse: a transcript the reader accepted must be writable and re-readable.
    const gesturegen::Transcript again =
        gesturegen::parse_transcript_json(gesturegen::transcript_to_json_text(*words, "fuzz.json"), "round trip");
    if (again.size() != words->size()) __builtin_trap();
  }
  return 0;
}
