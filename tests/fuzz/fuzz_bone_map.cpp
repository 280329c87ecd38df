// Bone map JSON; what the reader accepts, the writer writes and the reader reads again.
#include <optional>

#include "core/common/json_file.h"
#include "core/skeleton/bone_map.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::optional<gesturegen::BoneMap> map;
  gesturegen::fuzz::read_or_refuse([&] {
    map = gesturegen::parse_bone_map(
        gesturegen::parse_json_text(gesturegen::fuzz::as_text(data, size), "fuzz.bonemap.json"), "fuzz.bonemap.json");
  });
  if (map) {
    const gesturegen::BoneMap again = gesturegen::parse_bone_map(gesturegen::bone_map_to_json(*map), "round trip");
    if (again.joints != map->joints) __builtin_trap();
  }
  return 0;
}
