#include "retarget/gltf_export.h"

#include <algorithm>
#include <cstring>

#include "core/common/input_error.h"

namespace gesturegen {

using nlohmann::json;

namespace {

constexpr int kFloat = 5126;  // GL_FLOAT

std::vector<uint8_t> float_bytes(const std::vector<float>& values) {
  std::vector<uint8_t> bytes(values.size() * sizeof(float));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return bytes;
}

int add_accessor(GltfDocument& document, const std::vector<float>& values, const char* type,
                 size_t count, bool with_bounds) {
  const int view = document.append_buffer_view(float_bytes(values));
  json accessor{{"bufferView", view}, {"componentType", kFloat}, {"count", count}, {"type", type}};
  if (with_bounds) {  // animation inputs must carry min and max
    accessor["min"] = json::array({values.front()});
    accessor["max"] = json::array({values.back()});
  }
  if (!document.json.contains("accessors")) document.json["accessors"] = json::array();
  document.json["accessors"].push_back(accessor);
  return static_cast<int>(document.json["accessors"].size()) - 1;
}

void split_matrix_into_trs(json& node, const RigJoint& joint) {
  if (!node.contains("matrix")) return;
  node.erase("matrix");
  const auto& t = joint.rest_translation;
  const auto& r = joint.rest_rotation;
  const auto& s = joint.rest_scale;
  node["translation"] = {t.x(), t.y(), t.z()};
  node["rotation"] = {r.x(), r.y(), r.z(), r.w()};
  node["scale"] = {s.x(), s.y(), s.z()};
}

}  // namespace

int append_gltf_animation(GltfDocument& document, const Rig& rig, const JointAnimation& animation,
                          const std::string& name) {
  const Eigen::Index frames = animation.frame_count();
  if (frames == 0) throw InputError(name, "", "the animation has no frames");
  std::vector<float> times;
  for (Eigen::Index k = 0; k < frames; ++k) times.push_back(static_cast<float>(static_cast<double>(k) / animation.fps));
  const int input = add_accessor(document, times, "SCALAR", times.size(), true);
  json samplers = json::array(), channels = json::array();
  for (size_t j = 0; j < animation.joints.size(); ++j) {
    std::vector<float> xyzw;
    for (Eigen::Index k = 0; k < frames; ++k) {
      const Eigen::Quaternionf q = animation.rotations[k][j].normalized();
      xyzw.insert(xyzw.end(), {q.x(), q.y(), q.z(), q.w()});
    }
    const int output = add_accessor(document, xyzw, "VEC4", static_cast<size_t>(frames), false);
    samplers.push_back({{"input", input}, {"output", output}, {"interpolation", "LINEAR"}});
    const RigJoint& joint = rig.joints[animation.joints[j]];
    split_matrix_into_trs(document.json["nodes"][joint.source_index], joint);
    channels.push_back({{"sampler", static_cast<int>(samplers.size()) - 1},
                        {"target", {{"node", joint.source_index}, {"path", "rotation"}}}});
  }
  if (!document.json.contains("animations")) document.json["animations"] = json::array();
  document.json["animations"].push_back({{"name", name}, {"samplers", samplers}, {"channels", channels}});
  return static_cast<int>(document.json["animations"].size()) - 1;
}

RetargetResult retarget_clip_to_gltf(const RetargetRequest& request) {
  std::string out_extension = request.out_path.extension().string();
  std::transform(out_extension.begin(), out_extension.end(), out_extension.begin(), ::tolower);
  if (out_extension != ".glb" && out_extension != ".gltf" && out_extension != ".vrm")
    throw InputError("--out", request.out_path.string(), "must end in .glb, .gltf or .vrm");
  ClipOnRig on_rig = retarget_clip_file(request);
  if (!on_rig.rig.document)
    throw InputError(request.rig_path.string(), "", "glTF output needs a glTF rig (.glb, .gltf, .vrm or default)");
  const JointAnimation& animation = on_rig.retargeted.animation;
  RetargetResult result;
  result.animation_name = request.name.empty() ? clip_animation_name(request.clip_path) : request.name;
  append_gltf_animation(*on_rig.rig.document, on_rig.rig.rig, animation, result.animation_name);
  write_gltf_document(*on_rig.rig.document, request.out_path);
  result.animated_joints = static_cast<int>(animation.joints.size());
  result.keyframes = animation.frame_count();
  result.fps = animation.fps;
  result.hands = on_rig.retargeted.hands;
  return result;
}

}  // namespace gesturegen
