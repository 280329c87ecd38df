#include "core/data/motion_file.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/common/input_error.h"
#include "core/data/bvh_import.h"

namespace gesturegen {

Clip read_motion_file(const std::filesystem::path& path, const std::optional<BoneMap>& bvh_bone_map) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".bvh") {
    BvhImportOptions options;  // 15 fps, the rate of every ted10 figure
    options.bone_map = bvh_bone_map;
    return import_bvh_file(path, options).clip;
  }
  if (bvh_bone_map)
    throw InputError(path.string(), "", "is not a BVH file; a bone map applies to BVH motion only");
  return read_clip(path);
}

}  // namespace gesturegen
