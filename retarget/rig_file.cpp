#include "retarget/rig_file.h"

#include <algorithm>

#include "core/common/input_error.h"
#include "core/data/bvh_reader.h"
#include "retarget/gltf_rig.h"

namespace gesturegen {

Rig read_rig_file(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), ::tolower);
  if (extension == ".glb" || extension == ".gltf") return read_gltf_rig(path);
  if (extension == ".bvh") return read_bvh(path).rig;
  throw InputError(path.string(), "", "is not a rig file this reads (.glb, .gltf or .bvh)");
}

}  // namespace gesturegen
