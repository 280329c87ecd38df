#include "retarget/gltf_skinned_mesh.h"

#include "core/common/input_error.h"
#include "retarget/gltf_accessor.h"
#include "retarget/gltf_rig.h"

namespace gesturegen {

using nlohmann::json;

SkinnedMesh read_gltf_skinned_mesh(const GltfDocument& document, const Rig& rig) {
  const json& root = document.json;
  const size_t skin_index = rig_skin_index(document);
  const json& skin = root["skins"][skin_index];
  const std::string skin_field = "skins[" + std::to_string(skin_index) + "]";
  // Skin joint k → rig joint, and its world · inverse-bind transform (the bind-pose skinning matrix).
  const json& skin_joints = skin.value("joints", json::array());
  std::vector<Eigen::Matrix4f> inverse_bind(skin_joints.size(), Eigen::Matrix4f::Identity());
  if (skin.contains("inverseBindMatrices")) {
    const AccessorValues matrices = read_accessor(document, skin["inverseBindMatrices"].get<int>(), 16);
    if (matrices.count() < skin_joints.size())
      throw InputError(document.source, skin_field + ".inverseBindMatrices", "has fewer matrices than the skin has joints");
    for (size_t k = 0; k < skin_joints.size(); ++k)
      for (int i = 0; i < 16; ++i) inverse_bind[k](i % 4, i / 4) = static_cast<float>(matrices.values[k * 16 + i]);
  }
  const std::vector<Eigen::Affine3f> world = world_transforms(rig);
  std::vector<int> rig_joint(skin_joints.size());
  std::vector<Eigen::Matrix4f> bind(skin_joints.size());
  for (size_t k = 0; k < skin_joints.size(); ++k) {
    rig_joint[k] = rig.find("#" + std::to_string(skin_joints[k].get<int>()));
    bind[k] = world[rig_joint[k]].matrix() * inverse_bind[k];
  }

  SkinnedMesh mesh;
  const json& nodes = root.value("nodes", json::array());
  for (size_t n = 0; n < nodes.size(); ++n) {
    const json& node = nodes[n];
    if (!node.contains("mesh") || !node.contains("skin") || node["skin"] != skin_index) continue;
    const int mesh_index = node["mesh"].get<int>();
    if (!root.contains("meshes") || mesh_index < 0 || static_cast<size_t>(mesh_index) >= root["meshes"].size())
      throw InputError(document.source, "nodes[" + std::to_string(n) + "].mesh", "does not exist");
    const json& primitives = root["meshes"][mesh_index].value("primitives", json::array());
    for (size_t p = 0; p < primitives.size(); ++p) {
      const json& primitive = primitives[p];
      const std::string field = "meshes[" + std::to_string(mesh_index) + "].primitives[" + std::to_string(p) + "]";
      const json& attributes = primitive.value("attributes", json::object());
      if (primitive.value("mode", 4) != 4 || !attributes.contains("POSITION") || !attributes.contains("JOINTS_0") ||
          !attributes.contains("WEIGHTS_0"))
        continue;  // only skinned triangles make a body surface
      const AccessorValues positions = read_accessor(document, attributes["POSITION"].get<int>(), 3);
      const AccessorValues joints = read_accessor(document, attributes["JOINTS_0"].get<int>(), 4);
      const AccessorValues weights = read_accessor(document, attributes["WEIGHTS_0"].get<int>(), 4);
      const size_t count = positions.count();
      if (joints.count() != count || weights.count() != count)
        throw InputError(document.source, field + ".attributes", "POSITION, JOINTS_0 and WEIGHTS_0 differ in count");
      const int base = static_cast<int>(mesh.rest_positions.size());
      for (size_t v = 0; v < count; ++v) {
        const Eigen::Vector4f p4(static_cast<float>(positions.values[3 * v]), static_cast<float>(positions.values[3 * v + 1]),
                                 static_cast<float>(positions.values[3 * v + 2]), 1.0f);
        Eigen::Vector4f sum = Eigen::Vector4f::Zero();
        std::array<int, 4> influence{-1, -1, -1, -1};
        Eigen::Vector4f weight = Eigen::Vector4f::Zero();
        float total = 0;
        for (int k = 0; k < 4; ++k) {
          const double joint = joints.values[4 * v + k];
          const auto w = static_cast<float>(weights.values[4 * v + k]);
          if (w <= 0) continue;
          if (joint < 0 || joint >= static_cast<double>(skin_joints.size()))
            throw InputError(document.source, field + ".attributes.JOINTS_0",
                             "vertex " + std::to_string(v) + " names skin joint " + std::to_string(joint) +
                                 ", which the skin does not have");
          const auto skin_joint = static_cast<size_t>(joint);
          influence[k] = rig_joint[skin_joint];
          weight[k] = w;
          sum += w * (bind[skin_joint] * p4);
          total += w;
        }
        mesh.rest_positions.push_back(total > 0 ? Eigen::Vector3f(sum.head<3>() / total) : p4.head<3>());
        mesh.joints.push_back(influence);
        mesh.weights.push_back(weight);
      }
      if (primitive.contains("indices")) {
        const AccessorValues indices = read_accessor(document, primitive["indices"].get<int>(), 1);
        for (size_t i = 0; i + 2 < indices.values.size(); i += 3)
          mesh.triangles.push_back({base + static_cast<int>(indices.values[i]), base + static_cast<int>(indices.values[i + 1]),
                                    base + static_cast<int>(indices.values[i + 2])});
      } else {
        for (size_t i = 0; i + 2 < count; i += 3)
          mesh.triangles.push_back({base + static_cast<int>(i), base + static_cast<int>(i + 1), base + static_cast<int>(i + 2)});
      }
    }
  }
  check_skinned_mesh(mesh, rig, document.source);
  return mesh;
}

}  // namespace gesturegen
