#include "retarget/gltf_export.h"

#include <cstring>

#include "core/common/input_error.h"
#include "retarget/animation_resample.h"
#include "retarget/bone_map_choice.h"
#include "retarget/gltf_rig.h"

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

std::string clip_animation_name(const std::filesystem::path& clip_path) {
  std::string name = clip_path.filename().string();
  for (const char* suffix : {".clip.json", ".json"}) {
    const std::string s = suffix;
    if (name.size() > s.size() && name.compare(name.size() - s.size(), s.size(), s) == 0)
      return name.substr(0, name.size() - s.size());
  }
  return clip_path.stem().string();
}

RetargetResult retarget_clip_to_gltf(const RetargetRequest& request) {
  const std::string out_extension = request.out_path.extension().string();
  if (out_extension != ".glb" && out_extension != ".gltf")
    throw InputError("--out", request.out_path.string(), "must end in .glb or .gltf");
  if (request.fps && !(*request.fps > 0 && *request.fps <= 1000))
    throw InputError("--fps", std::to_string(*request.fps), "must be a positive frame rate up to 1000");
  const Clip clip = read_clip(request.clip_path);
  GltfDocument document = read_gltf_document(request.rig_path);
  const Rig rig = rig_from_gltf(document);
  const BoneMap map = choose_bone_map(rig, request.rig_path.string(), request.bone_map);
  const RetargetSolver solver(rig, map, request.rig_path.string());
  JointAnimation animation = solver.solve(clip.dir_vecs, clip.frame, clip.fps);
  if (request.fps) animation = resample_animation(animation, *request.fps);
  RetargetResult result;
  result.animation_name = request.name.empty() ? clip_animation_name(request.clip_path) : request.name;
  append_gltf_animation(document, rig, animation, result.animation_name);
  write_gltf_document(document, request.out_path);
  result.animated_joints = static_cast<int>(animation.joints.size());
  result.keyframes = animation.frame_count();
  result.fps = animation.fps;
  return result;
}

}  // namespace gesturegen
