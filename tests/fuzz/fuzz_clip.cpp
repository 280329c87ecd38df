// Clip JSON; what the reader accepts, the writer writes and the reader reads again.
#include <optional>

#include "core/common/json_file.h"
#include "core/data/clip.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::optional<gesturegen::Clip> clip;
  gesturegen::fuzz::read_or_refuse([&] {
    clip = gesturegen::parse_clip(gesturegen::parse_json_text(gesturegen::fuzz::as_text(data, size), "fuzz.clip.json"),
                                  "fuzz.clip.json");
  });
  if (clip) {
    const gesturegen::Clip again = gesturegen::parse_clip(gesturegen::clip_to_json(*clip), "round trip");
    if (again.dir_vecs.rows() != clip->dir_vecs.rows()) __builtin_trap();
  }
  return 0;
}
