// Gesture dictionary JSON (*.dict.json); what the reader accepts, the writer writes and the
// reader reads again, entry for entry.
#include <optional>

#include "core/common/json_file.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::optional<gesturegen::GestureDictionary> dictionary;
  gesturegen::fuzz::read_or_refuse([&] {
    dictionary = gesturegen::parse_gesture_dictionary(
        gesturegen::parse_json_text(gesturegen::fuzz::as_text(data, size), "fuzz.dict.json"), "fuzz.dict.json");
  });
  if (dictionary) {
    const gesturegen::GestureDictionary again =
        gesturegen::parse_gesture_dictionary(gesturegen::gesture_dictionary_to_json(*dictionary), "round trip");
    if (again.entries.size() != dictionary->entries.size()) __builtin_trap();
    for (size_t i = 0; i < again.entries.size(); ++i)
      if (again.entries[i].stroke != dictionary->entries[i].stroke ||
          again.entries[i].frame_count() != dictionary->entries[i].frame_count())
        __builtin_trap();
  }
  return 0;
}
