// glTF and GLB rigs: our container reader (GLB chunks, buffers, data: URIs) and the rig taken
// from the JSON (skins, the node tree, transforms).
#include "retarget/gltf_document.h"
#include "retarget/gltf_rig.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static gesturegen::fuzz::InputFile file("input.glb");
  const auto& path = file.write(data, size);
  gesturegen::fuzz::read_or_refuse([&] { gesturegen::rig_from_gltf(gesturegen::read_gltf_document(path)); });
  return 0;
}
