#include "retarget/default_rig.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>

#include <Eigen/Geometry>

#include "core/skeleton/bone_map.h"
#include "retarget/rotation_math.h"

namespace gesturegen {

using Eigen::Vector3f;
using nlohmann::json;

namespace {

struct JointSpec {
  std::string name;
  int parent;
  Vector3f position;  // world (glTF frame), metres
  float radius;       // the limb's radius around the bone, for skin weights
};

// A-pose arm: from the shoulder, 40° below horizontal, slightly forward.
Vector3f arm_point(float side, float along) {
  const float angle = 40.0f * static_cast<float>(kPi) / 180;
  return Vector3f(side * (0.175f + along * std::cos(angle)), 1.43f - along * std::sin(angle), -0.01f + 0.03f * along);
}

std::vector<JointSpec> skeleton() {
  std::vector<JointSpec> joints = {
      {"hips", -1, {0, 0.95f, 0}, 0.14f},
      {"spine_01", 0, {0, 1.03f, -0.005f}, 0.13f},
      {"spine_02", 1, {0, 1.15f, -0.01f}, 0.13f},
      {"spine_03", 2, {0, 1.28f, -0.01f}, 0.14f},
      {"neck", 3, {0, 1.47f, 0.0f}, 0.05f},
      {"head", 4, {0, 1.56f, 0.01f}, 0.09f},
  };
  for (float side : {1.0f, -1.0f}) {
    const std::string s = side > 0 ? ".L" : ".R";
    const int base = static_cast<int>(joints.size());
    auto name = [&](const char* stem) { return stem + s; };
    joints.push_back({name("clavicle"), 3, {side * 0.025f, 1.42f, 0.025f}, 0.06f});
    joints.push_back({name("upper_arm"), base, arm_point(side, 0), 0.05f});
    joints.push_back({name("forearm"), base + 1, arm_point(side, 0.28f), 0.042f});
    joints.push_back({name("hand"), base + 2, arm_point(side, 0.53f), 0.035f});
    joints.push_back({name("thigh"), 0, {side * 0.09f, 0.91f, 0}, 0.075f});
    joints.push_back({name("shin"), base + 4, {side * 0.095f, 0.50f, 0.005f}, 0.055f});
    joints.push_back({name("foot"), base + 5, {side * 0.10f, 0.08f, -0.01f}, 0.04f});
    joints.push_back({name("toe"), base + 6, {side * 0.105f, 0.025f, 0.13f}, 0.03f});
  }
  return joints;
}

// Where each bone's segment ends (its main child, or an end point for leaves).
Vector3f bone_end(const std::vector<JointSpec>& joints, int j) {
  const std::string name = joints[j].name;
  auto child = [&](const std::string& child_name) {
    for (const auto& joint : joints)
      if (child_name == joint.name) return joint.position;
    return joints[j].position;
  };
  const std::string side = name.size() > 2 ? name.substr(name.size() - 2) : "";
  if (name == "hips") return child("spine_01");
  if (name == "spine_01") return child("spine_02");
  if (name == "spine_02") return child("spine_03");
  if (name == "spine_03") return child("neck");
  if (name == "neck") return child("head");
  if (name == "head") return joints[j].position + Vector3f(0, 0.2f, 0.02f);
  if (name.rfind("clavicle", 0) == 0) return child("upper_arm" + side);
  if (name.rfind("upper_arm", 0) == 0) return child("forearm" + side);
  if (name.rfind("forearm", 0) == 0) return child("hand" + side);
  if (name.rfind("hand", 0) == 0)
    return joints[j].position + (joints[j].position - child("forearm" + side)).normalized() * 0.17f;
  if (name.rfind("thigh", 0) == 0) return child("shin" + side);
  if (name.rfind("shin", 0) == 0) return child("foot" + side);
  if (name.rfind("foot", 0) == 0) return child("toe" + side);
  return joints[j].position + Vector3f(0, 0, 0.06f);  // toe
}

// ---- the body as a signed distance field (negative inside), metres --------------------------

float capsule(const Vector3f& p, const Vector3f& a, const Vector3f& b, float ra, float rb) {
  const Vector3f ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (p - (a + t * ab)).norm() - (ra + t * (rb - ra));
}

float ellipsoid(const Vector3f& p, const Vector3f& centre, const Vector3f& radii) {
  // A common, good-enough approximation of the distance to an ellipsoid.
  const Vector3f q = (p - centre).cwiseQuotient(radii);
  const float k0 = q.norm();
  const float k1 = (p - centre).cwiseQuotient(radii.cwiseProduct(radii)).norm();
  return k0 < 1e-6f ? -radii.minCoeff() : k0 * (k0 - 1.0f) / k1;
}

float smooth_union(float a, float b, float k) {
  const float h = std::clamp(0.5f + 0.5f * (b - a) / k, 0.0f, 1.0f);
  return b + (a - b) * h - k * h * (1.0f - h);
}

struct Body {
  std::vector<JointSpec> joints;
  Vector3f at(const char* name) const {
    for (const auto& joint : joints)
      if (joint.name == name) return joint.position;
    return Vector3f::Zero();
  }

  float distance(const Vector3f& p) const {
    float d = ellipsoid(p, {0, 0.96f, -0.005f}, {0.155f, 0.12f, 0.105f});                  // pelvis
    d = smooth_union(d, ellipsoid(p, {0, 1.12f, 0.0f}, {0.135f, 0.14f, 0.095f}), 0.04f);   // belly
    d = smooth_union(d, ellipsoid(p, {0, 1.30f, 0.0f}, {0.165f, 0.15f, 0.105f}), 0.05f);   // chest
    d = smooth_union(d, capsule(p, {-0.15f, 1.40f, -0.01f}, {0.15f, 1.40f, -0.01f}, 0.055f, 0.055f), 0.04f);
    d = smooth_union(d, capsule(p, at("neck") - Vector3f(0, 0.05f, 0), at("head"), 0.05f, 0.048f), 0.03f);
    d = smooth_union(d, ellipsoid(p, at("head") + Vector3f(0, 0.085f, 0.015f), {0.08f, 0.105f, 0.095f}), 0.03f);
    d = smooth_union(d, ellipsoid(p, at("head") + Vector3f(0, 0.06f, 0.11f), {0.014f, 0.022f, 0.02f}), 0.01f);  // nose
    for (const char* s : {".L", ".R"}) {
      auto j = [&](const char* stem) { return at((std::string(stem) + s).c_str()); };
      const Vector3f hand_end = j("hand") + (j("hand") - j("forearm")).normalized() * 0.15f;
      float arm = capsule(p, j("upper_arm") + (j("upper_arm") - j("forearm")).normalized() * 0.01f,
                          j("forearm"), 0.052f, 0.04f);
      arm = smooth_union(arm, capsule(p, j("forearm"), j("hand"), 0.04f, 0.03f), 0.02f);
      arm = smooth_union(arm, capsule(p, j("hand"), hand_end, 0.032f, 0.024f), 0.015f);
      d = smooth_union(d, arm, 0.03f);
      float leg = capsule(p, j("thigh"), j("shin"), 0.08f, 0.052f);
      leg = smooth_union(leg, capsule(p, j("shin"), j("foot"), 0.052f, 0.036f), 0.02f);
      leg = smooth_union(leg, capsule(p, j("foot") + Vector3f(0, -0.03f, -0.04f), j("toe") + Vector3f(0, -0.005f, 0.03f), 0.038f, 0.028f), 0.03f);
      d = smooth_union(d, leg, 0.04f);
    }
    return d;
  }

  Vector3f gradient(const Vector3f& p) const {
    const float e = 1e-3f;
    const Vector3f g(distance(p + Vector3f(e, 0, 0)) - distance(p - Vector3f(e, 0, 0)),
                     distance(p + Vector3f(0, e, 0)) - distance(p - Vector3f(0, e, 0)),
                     distance(p + Vector3f(0, 0, e)) - distance(p - Vector3f(0, 0, e)));
    return g.normalized();
  }
};

// ---- marching tetrahedra -----------------------------------------------------------------------

struct Mesh {
  std::vector<Vector3f> positions, normals;
  std::vector<uint32_t> indices;
};

Mesh polygonise(const Body& body, float spacing) {
  const Vector3f lo(-0.75f, -0.02f, -0.2f), hi(0.75f, 1.82f, 0.25f);
  const int nx = static_cast<int>((hi.x() - lo.x()) / spacing) + 2;
  const int ny = static_cast<int>((hi.y() - lo.y()) / spacing) + 2;
  const int nz = static_cast<int>((hi.z() - lo.z()) / spacing) + 2;
  auto point = [&](int x, int y, int z) -> Vector3f { return lo + spacing * Vector3f(float(x), float(y), float(z)); };
  auto id = [&](int x, int y, int z) { return (static_cast<int64_t>(z) * ny + y) * nx + x; };
  std::vector<float> field(static_cast<size_t>(nx) * ny * nz);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) field[id(x, y, z)] = body.distance(point(x, y, z));

  Mesh mesh;
  std::unordered_map<uint64_t, uint32_t> edge_vertex;
  auto edge = [&](int64_t a, int64_t b, const Vector3f& pa, const Vector3f& pb) -> uint32_t {
    const uint64_t key = static_cast<uint64_t>(std::min(a, b)) * 0x100000000ull + static_cast<uint64_t>(std::max(a, b));
    auto it = edge_vertex.find(key);
    if (it != edge_vertex.end()) return it->second;
    const float fa = field[a], fb = field[b];
    const float t = fa / (fa - fb);
    const Vector3f p = pa + t * (pb - pa);
    mesh.positions.push_back(p);
    mesh.normals.push_back(body.gradient(p));
    const auto index = static_cast<uint32_t>(mesh.positions.size() - 1);
    edge_vertex.emplace(key, index);
    return index;
  };
  auto triangle = [&](uint32_t a, uint32_t b, uint32_t c) {
    const Vector3f n = (mesh.positions[b] - mesh.positions[a]).cross(mesh.positions[c] - mesh.positions[a]);
    const Vector3f outward = mesh.normals[a] + mesh.normals[b] + mesh.normals[c];
    if (n.squaredNorm() < 1e-14f) return;  // degenerate sliver
    if (n.dot(outward) < 0) std::swap(b, c);
    mesh.indices.insert(mesh.indices.end(), {a, b, c});
  };
  // Cube corners 0..7 as (dx, dy, dz) bits; six tetrahedra around the 0–7 diagonal.
  static const int tets[6][4] = {{0, 1, 3, 7}, {0, 3, 2, 7}, {0, 2, 6, 7}, {0, 6, 4, 7}, {0, 4, 5, 7}, {0, 5, 1, 7}};
  for (int z = 0; z + 1 < nz; ++z)
    for (int y = 0; y + 1 < ny; ++y)
      for (int x = 0; x + 1 < nx; ++x) {
        int64_t corner[8];
        Vector3f where[8];
        bool any_in = false, any_out = false;
        for (int c = 0; c < 8; ++c) {
          const int cx = x + (c & 1), cy = y + ((c >> 1) & 1), cz = z + ((c >> 2) & 1);
          corner[c] = id(cx, cy, cz);
          where[c] = point(cx, cy, cz);
          (field[corner[c]] < 0 ? any_in : any_out) = true;
        }
        if (!any_in || !any_out) continue;
        for (const auto& tet : tets) {
          std::vector<int> in, out;
          for (int k = 0; k < 4; ++k) (field[corner[tet[k]]] < 0 ? in : out).push_back(tet[k]);
          auto e = [&](int a, int b) { return edge(corner[a], corner[b], where[a], where[b]); };
          if (in.size() == 1 || in.size() == 3) {
            const auto& lone = in.size() == 1 ? in : out;
            const auto& rest = in.size() == 1 ? out : in;
            triangle(e(lone[0], rest[0]), e(lone[0], rest[1]), e(lone[0], rest[2]));
          } else if (in.size() == 2) {
            const uint32_t a = e(in[0], out[0]), b = e(in[0], out[1]), c = e(in[1], out[1]), d = e(in[1], out[0]);
            triangle(a, b, c);
            triangle(a, c, d);
          }
        }
      }
  return mesh;
}

// ---- skin weights ------------------------------------------------------------------------------

float smoothstep01(float x) {
  const float t = std::clamp(x, 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

struct Influence {
  std::array<int, 4> joints{0, 0, 0, 0};
  std::array<float, 4> weights{0, 0, 0, 0};
};

Influence skin_vertex(const std::vector<JointSpec>& joints, const std::vector<Vector3f>& ends,
                      const Vector3f& p) {
  // The nearest bone, measured to its segment less the limb radius (so a chest vertex belongs to
  // the spine, not the nearby clavicle).
  int best = 0;
  float best_distance = INFINITY, best_t = 0;
  for (size_t j = 0; j < joints.size(); ++j) {
    const Vector3f a = joints[j].position, b = ends[j];
    const float t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0f, 1.0f);
    const float d = (p - (a + t * (b - a))).norm() - joints[j].radius;
    if (d < best_distance) {
      best_distance = d;
      best = static_cast<int>(j);
      best_t = t;
    }
  }
  (void)best_t;
  // Blend zone half-width across a joint: about the limb's radius, at most 40 % of the bone.
  auto zone = [&](int j) { return std::min(joints[j].radius * 0.9f, 0.4f * (ends[j] - joints[j].position).norm()); };
  // Signed distance of p past joint c's head along its bone (negative: on the parent's side).
  auto past_head = [&](int c) { return (p - joints[c].position).dot((ends[c] - joints[c].position).normalized()); };
  // The child's weight across joint c depends only on that distance, whichever of the two bones
  // the vertex is nearest to, so the weights are continuous over the whole surface.
  auto child_weight = [&](int c, float s) {
    const float x = smoothstep01(std::abs(s) / zone(c));
    return 0.5f + 0.5f * (s < 0 ? -x : x);
  };
  Influence influence;
  influence.joints[0] = best;
  influence.weights[0] = 1;
  int pair_child = -1;
  float pair_s = INFINITY;
  if (joints[best].parent >= 0) {
    const float s = past_head(best);
    if (std::abs(s) < zone(best)) pair_child = best, pair_s = s;
  }
  for (size_t c = 0; c < joints.size(); ++c) {
    if (joints[c].parent != best) continue;
    const int child = static_cast<int>(c);
    const float s = past_head(child);
    const Vector3f along = (ends[child] - joints[child].position).normalized();
    const Vector3f off_axis = (p - joints[child].position) - along * s;
    if (std::abs(s) < zone(child) && std::abs(s) < std::abs(pair_s) && off_axis.norm() < 2.0f * joints[child].radius)
      pair_child = child, pair_s = s;
  }
  if (pair_child >= 0) {
    const float w = child_weight(pair_child, pair_s);
    influence.joints = {pair_child, joints[pair_child].parent, 0, 0};
    influence.weights = {w, 1 - w, 0, 0};
    if (influence.weights[1] <= 0) influence.joints[1] = 0, influence.weights[1] = 0;
  }
  return influence;
}

template <typename T>
std::vector<uint8_t> bytes_of(const std::vector<T>& values) {
  std::vector<uint8_t> bytes(values.size() * sizeof(T));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

int add_accessor(GltfDocument& document, const std::vector<uint8_t>& bytes, int component_type,
                 size_t count, const char* type, int target, json extra = json::object()) {
  const int view = document.append_buffer_view(bytes);
  if (target) document.json["bufferViews"][view]["target"] = target;
  json accessor{{"bufferView", view}, {"componentType", component_type}, {"count", count}, {"type", type}};
  accessor.update(extra);
  document.json["accessors"].push_back(accessor);
  return static_cast<int>(document.json["accessors"].size()) - 1;
}

}  // namespace

GltfDocument make_default_rig_document(DefaultRigStats* stats) {
  Body body{skeleton()};
  const auto& joints = body.joints;
  std::vector<Vector3f> ends;
  for (size_t j = 0; j < joints.size(); ++j) ends.push_back(bone_end(joints, static_cast<int>(j)));
  const Mesh mesh = polygonise(body, 0.0165f);

  GltfDocument document;
  document.source = "default rig";
  document.json = {{"asset", {{"version", "2.0"}, {"generator", "gesturegen rig make-default"}}},
                   {"accessors", json::array()}, {"bufferViews", json::array()}};

  // Nodes: the joints in skeleton order (node index = joint index), then the mesh node.
  json nodes = json::array();
  for (size_t j = 0; j < joints.size(); ++j) {
    const Vector3f offset = joints[j].parent < 0 ? joints[j].position
                                                 : Vector3f(joints[j].position - joints[joints[j].parent].position);
    json node{{"name", joints[j].name}, {"translation", {offset.x(), offset.y(), offset.z()}}};
    json children = json::array();
    for (size_t c = 0; c < joints.size(); ++c)
      if (joints[c].parent == static_cast<int>(j)) children.push_back(c);
    if (!children.empty()) node["children"] = children;
    nodes.push_back(node);
  }
  const int mesh_node = static_cast<int>(nodes.size());
  nodes.push_back({{"name", "body"}, {"mesh", 0}, {"skin", 0}});

  std::vector<float> positions, normals, weights;
  std::vector<uint8_t> joint_ids;
  Vector3f lo = Vector3f::Constant(INFINITY), hi = Vector3f::Constant(-INFINITY);
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    const Vector3f& p = mesh.positions[v];
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
    positions.insert(positions.end(), {p.x(), p.y(), p.z()});
    const Vector3f& n = mesh.normals[v];
    normals.insert(normals.end(), {n.x(), n.y(), n.z()});
    const Influence influence = skin_vertex(joints, ends, p);
    // Unused slots: joint 0 with weight 0, as the glTF validator expects.
    std::array<int, 4> ids = influence.joints;
    for (int k = 1; k < 4; ++k)
      if (influence.weights[k] == 0) ids[k] = 0;
    for (int k = 0; k < 4; ++k) {
      joint_ids.push_back(static_cast<uint8_t>(ids[k]));
      weights.push_back(influence.weights[k]);
    }
  }
  const int position = add_accessor(document, bytes_of(positions), 5126, mesh.positions.size(), "VEC3", 34962,
                                    {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}});
  const int normal = add_accessor(document, bytes_of(normals), 5126, mesh.positions.size(), "VEC3", 34962);
  const int joint_accessor = add_accessor(document, joint_ids, 5121, mesh.positions.size(), "VEC4", 34962);
  const int weight = add_accessor(document, bytes_of(weights), 5126, mesh.positions.size(), "VEC4", 34962);
  int indices;
  if (mesh.positions.size() < 65536) {
    std::vector<uint16_t> small(mesh.indices.begin(), mesh.indices.end());
    indices = add_accessor(document, bytes_of(small), 5123, small.size(), "SCALAR", 34963);
  } else {
    indices = add_accessor(document, bytes_of(mesh.indices), 5125, mesh.indices.size(), "SCALAR", 34963);
  }
  // Inverse bind matrices: the joints have identity rotations, so each is a pure translation.
  std::vector<float> inverse_bind;
  for (const auto& joint : joints) {
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.topRightCorner<3, 1>() = -joint.position;
    inverse_bind.insert(inverse_bind.end(), m.data(), m.data() + 16);  // column-major, as glTF
  }
  const int ibm = add_accessor(document, bytes_of(inverse_bind), 5126, joints.size(), "MAT4", 0);

  json skin_joints = json::array();
  for (size_t j = 0; j < joints.size(); ++j) skin_joints.push_back(j);
  document.json["nodes"] = nodes;
  document.json["skins"] = json::array({{{"name", "default"}, {"joints", skin_joints}, {"skeleton", 0},
                                         {"inverseBindMatrices", ibm}}});
  document.json["meshes"] = json::array({{{"name", "body"},
                                          {"primitives", json::array({{{"attributes", {{"POSITION", position},
                                                                                        {"NORMAL", normal},
                                                                                        {"JOINTS_0", joint_accessor},
                                                                                        {"WEIGHTS_0", weight}}},
                                                                       {"indices", indices},
                                                                       {"material", 0}}})}}});
  document.json["materials"] = json::array({{{"name", "skin"},
                                             {"pbrMetallicRoughness", {{"baseColorFactor", {0.80, 0.62, 0.50, 1.0}},
                                                                       {"metallicFactor", 0.0},
                                                                       {"roughnessFactor", 0.65}}}}});
  document.json["scenes"] = json::array({{{"name", "default"}, {"nodes", {0, mesh_node}}}});
  document.json["scene"] = 0;
  if (stats) {
    stats->joints = static_cast<int>(joints.size());
    stats->vertices = static_cast<int>(mesh.positions.size());
    stats->triangles = static_cast<int>(mesh.indices.size() / 3);
  }
  return document;
}

GltfDocument default_rig_document() {
  const std::filesystem::path bundled = std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets/rigs/default.glb";
  std::error_code error;
  GltfDocument document = std::filesystem::is_regular_file(bundled, error) ? read_gltf_document(bundled)
                                                                           : make_default_rig_document();
  document.source = "the default rig";
  return document;
}

Rig default_rig_skeleton() {
  const auto joints = skeleton();
  Rig rig;
  for (size_t j = 0; j < joints.size(); ++j) {
    RigJoint joint;
    joint.name = joints[j].name;
    joint.parent = joints[j].parent;
    joint.source_index = static_cast<int>(j);
    joint.rest_translation = joint.parent < 0 ? joints[j].position
                                              : Vector3f(joints[j].position - joints[joint.parent].position);
    rig.joints.push_back(joint);
  }
  return rig;
}

DefaultRigStats write_default_rig(const std::filesystem::path& glb_path,
                                  const std::filesystem::path& bone_map_path) {
  DefaultRigStats stats;
  const GltfDocument document = make_default_rig_document(&stats);
  write_gltf_document(document, glb_path);
  write_bone_map(bone_map_path, bone_map_preset("default"));
  return stats;
}

}  // namespace gesturegen
