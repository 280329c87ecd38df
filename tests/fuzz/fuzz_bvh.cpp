// BVH motion capture: the reader, then the import to a ted10 clip (bone-map detection,
// resampling to 15 fps, forward kinematics, the body frame).
#include "core/data/bvh_import.h"
#include "core/data/bvh_reader.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(gesturegen::fuzz::as_text(data, size));
  gesturegen::fuzz::read_or_refuse([&] {
    const gesturegen::BvhMotion motion = gesturegen::parse_bvh(text, "fuzz.bvh");
    gesturegen::import_bvh(motion, {}, "fuzz.bvh");
  });
  return 0;
}
