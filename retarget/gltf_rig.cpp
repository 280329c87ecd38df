#include "retarget/gltf_rig.h"

#include <cmath>
#include <functional>
#include <set>

#include "core/common/input_error.h"
#include "core/common/input_limits.h"
#include "core/common/json_fields.h"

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
      // Checked as the float it is stored as: 1e300 is a finite double but no finite float.
      out[i] = values[i].is_number() ? static_cast<float>(values[i].get<double>()) : NAN;
      if (!std::isfinite(out[i])) throw InputError(source, field + "." + key, "has a value that is not a finite float");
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

// The node hierarchy as glTF requires it: every child a valid node index, no node with two
// parents, no cycle. A file that breaks it would make the walks below loop or recurse for ever.
struct NodeTree {
  std::vector<int> parent;
  std::vector<std::vector<int>> children;
};

NodeTree node_tree(const json& nodes, const std::string& source) {
  NodeTree tree{std::vector<int>(nodes.size(), -1), std::vector<std::vector<int>>(nodes.size())};
  for (size_t n = 0; n < nodes.size(); ++n) {
    const JsonFields node(nodes[n], source, "nodes[" + std::to_string(n) + "]");
    const json& children = node.array("children");
    for (size_t c = 0; c < children.size(); ++c) {
      const std::string field = node.field("children") + "[" + std::to_string(c) + "]";
      if (!children[c].is_number_integer() || children[c].get<int64_t>() < 0 ||
          children[c].get<int64_t>() >= int64_t(nodes.size()))
        throw InputError(source, field, "is not a node index");
      const int child = children[c].get<int>();
      if (tree.parent[child] >= 0)
        throw InputError(source, field, "node " + std::to_string(child) + " already has a parent, node " +
                                            std::to_string(tree.parent[child]) + "; a glTF node has at most one");
      tree.parent[child] = int(n);
      tree.children[n].push_back(child);
    }
  }
  // Each node's depth, found walking up to the first node whose depth is known: every node is
  // walked over once, and meeting a node of the walk in progress is a cycle.
  constexpr int kUnknown = -1, kOnWalk = -2;
  std::vector<int> depth(nodes.size(), kUnknown), walk;
  for (size_t n = 0; n < nodes.size(); ++n) {
    walk.clear();
    int p = int(n);
    for (; p >= 0 && depth[p] == kUnknown; p = tree.parent[p]) {
      depth[p] = kOnWalk;
      walk.push_back(p);
    }
    if (p >= 0 && depth[p] == kOnWalk)
      throw InputError(source, "nodes[" + std::to_string(p) + "]", "is its own ancestor: the node hierarchy has a cycle");
    int d = p >= 0 ? depth[p] : -1;
    for (auto it = walk.rbegin(); it != walk.rend(); ++it) {
      depth[*it] = ++d;
      if (d > limits::kMaxJointDepth)
        throw InputError(source, "nodes[" + std::to_string(*it) + "]",
                         "lies more than " + std::to_string(limits::kMaxJointDepth) + " levels deep in the node hierarchy");
    }
  }
  return tree;
}

}  // namespace

size_t rig_skin_index(const GltfDocument& document) {
  const json& skins = JsonFields(document.json, document.source, "").array("skins");
  if (skins.empty()) throw InputError(document.source, "skins", "the asset has no skin, so it has no rig to animate");
  size_t best = 0, most = 0;
  for (size_t s = 0; s < skins.size(); ++s) {
    const size_t joints = JsonFields(skins[s], document.source, "skins[" + std::to_string(s) + "]").array("joints").size();
    if (joints > most) best = s, most = joints;
  }
  return best;
}

Rig rig_from_gltf(const GltfDocument& document) {
  const JsonFields root(document.json, document.source, "");
  const std::string& source = document.source;
  const size_t best = rig_skin_index(document);
  const json& nodes = root.array("nodes");
  const json& joints = JsonFields(root.array("skins")[best], source, "skins[" + std::to_string(best) + "]").array("joints");
  std::set<int> members;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (!joints[i].is_number_integer() || joints[i].get<int64_t>() < 0 || joints[i].get<int64_t>() >= int64_t(nodes.size()))
      throw InputError(source, "skins[" + std::to_string(best) + "].joints[" + std::to_string(i) + "]",
                       "is not a node index");
    members.insert(joints[i].get<int>());
  }
  const NodeTree tree = node_tree(nodes, source);
  // Non-joint nodes between two joints carry transforms of the chain: take them in too.
  const std::set<int> skin_joints = members;
  for (int joint : skin_joints) {
    std::vector<int> path;
    for (int p = tree.parent[joint]; p >= 0; p = tree.parent[p]) {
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
    const std::string field = "nodes[" + std::to_string(node) + "]";
    RigJoint joint;
    joint.name = JsonFields(nodes[size_t(node)], source, field).text("name", "");
    joint.parent = rig_parent;
    joint.source_index = node;
    read_node_transform(nodes[size_t(node)], source, field, joint);
    rig_index[node] = static_cast<int>(rig.joints.size());
    rig.joints.push_back(joint);
    for (int child : tree.children[node])
      if (members.count(child)) visit(child, rig_index[node]);
  };
  for (int node : members)
    if (tree.parent[node] < 0 || !members.count(tree.parent[node])) visit(node, -1);
  return rig;
}

Rig read_gltf_rig(const std::filesystem::path& path) { return rig_from_gltf(read_gltf_document(path)); }

}  // namespace gesturegen
