#include "retarget/gltf_skinned_mesh.h"

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "retarget/gltf_accessor.h"
#include "retarget/gltf_rig.h"

namespace gesturegen {

using nlohmann::json;

SkinnedMesh read_gltf_skinned_mesh(const GltfDocument& document, const Rig& rig) {
  const JsonFields root(document.json, document.source, "");
  const size_t skin_index = rig_skin_index(document);
  const std::string skin_field = "skins[" + std::to_string(skin_index) + "]";
  const JsonFields skin(root.array("skins")[skin_index], document.source, skin_field);
  // Skin joint k → rig joint, and its world · inverse-bind transform (the bind-pose skinning
  // matrix). rig_from_gltf has checked that every joint is a node index.
  const json& skin_joints = skin.array("joints");
  std::vector<Eigen::Matrix4f> inverse_bind(skin_joints.size(), Eigen::Matrix4f::Identity());
  if (skin.has("inverseBindMatrices")) {
    const AccessorValues matrices = read_accessor(document, accessor_index(skin, "inverseBindMatrices"), 16);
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
  const json& nodes = root.array("nodes");
  const json& meshes = root.array("meshes");
  for (size_t n = 0; n < nodes.size(); ++n) {
    const JsonFields node(nodes[n], document.source, "nodes[" + std::to_string(n) + "]");
    if (!node.has("mesh") || !node.has("skin") || node.integer("skin", -1, -1, INT32_MAX) != int64_t(skin_index)) continue;
    const int64_t mesh_index = node.integer("mesh", -1, -1, INT32_MAX);
    if (mesh_index < 0 || static_cast<size_t>(mesh_index) >= meshes.size())
      throw InputError(document.source, node.field("mesh"), "does not exist");
    const std::string mesh_field = "meshes[" + std::to_string(mesh_index) + "]";
    const json& primitives = JsonFields(meshes[size_t(mesh_index)], document.source, mesh_field).array("primitives");
    for (size_t p = 0; p < primitives.size(); ++p) {
      const std::string field = mesh_field + ".primitives[" + std::to_string(p) + "]";
      const JsonFields primitive(primitives[p], document.source, field);
      const JsonFields attributes = primitive.fields("attributes");
      if (primitive.integer("mode", 4, 0, 6) != 4 || !attributes.has("POSITION") || !attributes.has("JOINTS_0") ||
          !attributes.has("WEIGHTS_0"))
        continue;  // only skinned triangles make a body surface
      const AccessorValues positions = read_accessor(document, accessor_index(attributes, "POSITION"), 3);
      const AccessorValues joints = read_accessor(document, accessor_index(attributes, "JOINTS_0"), 4);
      const AccessorValues weights = read_accessor(document, accessor_index(attributes, "WEIGHTS_0"), 4);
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
      if (primitive.has("indices")) {
        const AccessorValues indices = read_accessor(document, accessor_index(primitive, "indices"), 1);
        for (double index : indices.values)
          if (index >= double(count))
            throw InputError(document.source, field + ".indices", "names vertex " + std::to_string(size_t(index)) +
                                                                      " of a primitive with " + std::to_string(count));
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
