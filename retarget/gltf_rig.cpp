#include "retarget/gltf_rig.h"

#include <functional>
#include <set>

#include "core/common/input_error.h"

namespace gesturegen {

using nlohmann::json;

namespace {

void read_node_transform(const json& node, const std::string& source, const std::string& field,
                         RigJoint& joint) {
  auto numbers = [&](const char* key, size_t count, float* out) {
    if (!node.contains(key)) return false;
    const json& values = node[key];
    if (!values.is_array() || values.size() != count)
      throw InputError(source, field + "." + key, "must be " + std::to_string(count) + " numbers");
    for (size_t i = 0; i < count; ++i) {
      if (!values[i].is_number() || !std::isfinite(values[i].get<double>()))
        throw InputError(source, field + "." + key, "has a value that is not a finite number");
      out[i] = values[i].get<float>();
    }
    return true;
  };
  float m[16];
  if (numbers("matrix", 16, m)) {  // column-major; decompose into T · R · S
    Eigen::Matrix4f matrix = Eigen::Map<Eigen::Matrix4f>(m);
    Eigen::Affine3f transform(matrix);
    Eigen::Matrix3f rotation, scaling;
    transform.computeRotationScaling(&rotation, &scaling);
    joint.rest_translation = transform.translation();
    joint.rest_rotation = Eigen::Quaternionf(rotation).normalized();
    joint.rest_scale = scaling.diagonal();
  }
  float t[3], r[4], s[3];
  if (numbers("translation", 3, t)) joint.rest_translation = Eigen::Vector3f(t[0], t[1], t[2]);
  if (numbers("rotation", 4, r)) joint.rest_rotation = Eigen::Quaternionf(r[3], r[0], r[1], r[2]).normalized();
  if (numbers("scale", 3, s)) joint.rest_scale = Eigen::Vector3f(s[0], s[1], s[2]);
}

}  // namespace

size_t rig_skin_index(const GltfDocument& document) {
  const json& root = document.json;
  if (!root.contains("skins") || !root["skins"].is_array() || root["skins"].empty())
    throw InputError(document.source, "skins", "the asset has no skin, so it has no rig to animate");
  size_t best = 0;
  for (size_t s = 0; s < root["skins"].size(); ++s)
    if (root["skins"][s].value("joints", json::array()).size() >
        root["skins"][best].value("joints", json::array()).size())
      best = s;
  return best;
}

Rig rig_from_gltf(const GltfDocument& document) {
  const json& root = document.json;
  const std::string& source = document.source;
  const size_t best = rig_skin_index(document);
  const json& nodes = root.contains("nodes") ? root["nodes"] : json::array();
  const json& joints = root["skins"][best].value("joints", json::array());
  std::set<int> members;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (!joints[i].is_number_integer() || joints[i].get<int>() < 0 ||
        joints[i].get<size_t>() >= nodes.size())
      throw InputError(source, "skins[" + std::to_string(best) + "].joints[" + std::to_string(i) + "]",
                       "is not a node index");
    members.insert(joints[i].get<int>());
  }
  std::vector<int> parent(nodes.size(), -1);
  for (size_t n = 0; n < nodes.size(); ++n)
    for (const json& child : nodes[n].value("children", json::array()))
      if (child.is_number_integer() && child.get<size_t>() < nodes.size()) parent[child.get<int>()] = static_cast<int>(n);
  // Non-joint nodes between two joints carry transforms of the chain: take them in too.
  const std::set<int> skin_joints = members;
  for (int joint : skin_joints) {
    std::vector<int> path;
    for (int p = parent[joint]; p >= 0; p = parent[p]) {
      if (skin_joints.count(p)) {
        members.insert(path.begin(), path.end());
        break;
      }
      path.push_back(p);
    }
  }
  Rig rig;
  std::vector<int> rig_index(nodes.size(), -1);
  std::function<void(int, int)> visit = [&](int node, int rig_parent) {
    RigJoint joint;
    joint.name = nodes[node].value("name", std::string());
    joint.parent = rig_parent;
    joint.source_index = node;
    read_node_transform(nodes[node], source, "nodes[" + std::to_string(node) + "]", joint);
    rig_index[node] = static_cast<int>(rig.joints.size());
    rig.joints.push_back(joint);
    for (const json& child : nodes[node].value("children", json::array()))
      if (members.count(child.get<int>())) visit(child.get<int>(), rig_index[node]);
  };
  for (int node : members)
    if (parent[node] < 0 || !members.count(parent[node])) visit(node, -1);
  return rig;
}

Rig read_gltf_rig(const std::filesystem::path& path) { return rig_from_gltf(read_gltf_document(path)); }

}  // namespace gesturegen
