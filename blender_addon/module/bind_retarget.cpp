// Python: bone maps and retargeting for callers that describe a rig in plain terms (the Blender
// add-on), and glTF export through retarget/gltf_export.h.
//
//   default_bonemap_presets() -> {preset: {joint: bone name | None}}
//   detect_bonemap(bone_names, source="armature") -> {joint: bone name | None}
//   retarget(clip, rig, bonemap="auto", fps=None) -> {bone name: (frames, 4) float32}
//   export_gltf(clip_path, rig_path, out_path, bonemap="auto", fps=None, name="") -> dict
//
// The rig description `rig` is what Blender knows of an armature (no Blender types needed):
//   {"name": str (for messages), "names": [bone names], "parents": [parent name | None],
//    "matrices": (bones, 4, 4) rest matrices in ARMATURE space}
// `matrices` are Blender's Bone.matrix_local as np.array(bone.matrix_local) gives them: row-major
// (m[row][col]), the columns are the bone's X, Y (head → tail), Z axes, the last column the head.
// Units are the armature's; retargeting reads the body's up and left from the rest pose, so the
// armature's axes (Blender: Z up, faces −Y) need no conversion.
//
// retarget() returns, per moved bone, the pose-bone rotation Blender keys in
// PoseBone.rotation_quaternion: relative to the bone's REST orientation, quaternion order
// (w, x, y, z) — Blender's order, not glTF's (x, y, z, w). Blender evaluates a pose bone as
//   pose(b) = pose(parent) · rest(parent)⁻¹ · rest(b) · basis(b)
// and the Rig's local rotation is R_local = R_rest_local · basis, so basis = R_rest_local⁻¹ ·
// R_local. Frame k of the result is at time k / fps seconds (fps = the clip's when None; other
// rates are slerp-resampled by resample_animation). All arrays are views into one buffer.
#include <algorithm>
#include <map>
#include <optional>
#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "core/skeleton/bone_map.h"
#include "core/skeleton/rig.h"
#include "retarget/animation_resample.h"
#include "retarget/bone_map_choice.h"
#include "retarget/gltf_export.h"
#include "retarget/retarget_solver.h"
#include "retarget/rig_description.h"

namespace gesturegen::python {

namespace {

py::dict bone_map_to_dict(const BoneMap& map) {
  py::dict joints;
  for (int j = 0; j < ted10::kJointCount; ++j) {
    const std::string key(ted10::joint_names()[j]);
    if (map.joints[j])
      joints[key.c_str()] = *map.joints[j];
    else
      joints[key.c_str()] = py::none();
  }
  return joints;
}

// A bone-map argument: "auto"/"" → detection on the rig's names, a preset name or a JSON path
// (retarget/bone_map_choice.h), or a dict {joint: name | None} as detect_bonemap returns it.
BoneMap bone_map_from_argument(const py::handle& argument, const Rig& rig, const std::string& rig_source) {
  if (py::isinstance<py::str>(argument)) {
    std::string text = argument.cast<std::string>();
    if (text == "AUTO") text = "auto";
    return choose_bone_map(rig, rig_source, text);
  }
  if (py::isinstance<py::dict>(argument)) {
    const std::string text = py::module_::import("json").attr("dumps")(argument).cast<std::string>();
    nlohmann::json document{{"format", "gesturegen-bonemap"},
                            {"version", kBoneMapFormatVersion},
                            {"joints", nlohmann::json::parse(text)}};
    for (auto it = document["joints"].begin(); it != document["joints"].end();) {
      if (it->is_null()) it = document["joints"].erase(it); else ++it;  // None = unmapped
    }
    BoneMap map = parse_bone_map(document, "bonemap");
    check_bone_map_against_rig(map, "bonemap", rig, rig_source);
    return map;
  }
  throw InputError("bonemap", "", "must be 'auto', a preset name, a bone-map JSON path or a dict");
}

// The plain description above → BoneRest list (rig_description.h checks and orders the bones).
// Parents may be given by name or by index.
Rig rig_from_description(const py::dict& description, std::string& source) {
  source = description.contains("name") ? py::str(description["name"]).cast<std::string>() : "armature";
  for (const char* key : {"names", "parents", "matrices"})
    if (!description.contains(key)) throw InputError(source, key, "is missing from the rig description");
  const auto names = description["names"].cast<std::vector<std::string>>();
  const py::list parents_list = py::list(description["parents"]);
  auto matrices = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(description["matrices"]);
  const size_t n = names.size();
  if (n == 0) throw InputError(source, "names", "has no bones");
  if (parents_list.size() != n)
    throw InputError(source, "parents", "has " + std::to_string(parents_list.size()) + " entries for " +
                                            std::to_string(n) + " bones");
  if (!matrices || !((matrices.ndim() == 3 && matrices.shape(1) == 4 && matrices.shape(2) == 4) ||
                     (matrices.ndim() == 2 && matrices.shape(1) == 16)) ||
      static_cast<size_t>(matrices.shape(0)) != n)
    throw InputError(source, "matrices", "must be a (" + std::to_string(n) + ", 4, 4) array of rest matrices");

  std::map<std::string, int> index_of;
  for (size_t i = 0; i < n; ++i) index_of.emplace(names[i], static_cast<int>(i));
  std::vector<BoneRest> bones(n);
  const double* m = matrices.data();
  for (size_t i = 0; i < n; ++i) {
    bones[i].name = names[i];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) bones[i].rest_world(r, c) = m[i * 16 + size_t(r) * 4 + size_t(c)];
    const py::handle p = parents_list[i];
    if (p.is_none()) continue;
    if (py::isinstance<py::int_>(p)) {
      bones[i].parent = static_cast<int>(p.cast<long>());
      continue;
    }
    const auto name = py::str(p).cast<std::string>();
    const auto it = index_of.find(name);
    if (it == index_of.end())
      throw InputError(source, "parents[" + std::to_string(i) + "]", "names \"" + name + "\", which is not a bone");
    bones[i].parent = it->second;
  }
  return rig_from_rest_matrices(bones, source);
}

struct ClipInput {
  PoseSequence dir_vecs;
  CoordinateFrame frame = CoordinateFrame::Dataset;
  double fps = 15.0;
};

// A clip argument: a .clip.json path, or a dict as read_clip returns it (dir_vecs, fps, frame).
ClipInput clip_from_argument(const py::handle& argument) {
  ClipInput input;
  if (py::isinstance<py::str>(argument) || py::hasattr(argument, "__fspath__")) {
    Clip clip = read_clip(py::str(argument).cast<std::string>());
    input.dir_vecs = std::move(clip.dir_vecs);
    input.frame = clip.frame;
    input.fps = clip.fps;
    return input;
  }
  if (!py::isinstance<py::dict>(argument))
    throw InputError("clip", "", "must be a .clip.json path or a dict with dir_vecs, fps and frame");
  const auto clip = argument.cast<py::dict>();
  if (!clip.contains("dir_vecs")) throw InputError("clip", "dir_vecs", "is missing");
  input.dir_vecs = pose_sequence_from_numpy(clip["dir_vecs"], "clip.dir_vecs");
  if (input.dir_vecs.rows() == 0) throw InputError("clip", "dir_vecs", "has no frames");
  validate_dir_vecs(input.dir_vecs, "clip.dir_vecs");
  if (clip.contains("fps")) input.fps = clip["fps"].cast<double>();
  if (!(input.fps > 0)) throw InputError("clip", "fps", "must be positive");
  if (clip.contains("frame")) {
    const auto name = clip["frame"].cast<std::string>();
    const auto frame = parse_frame_name(name);
    if (!frame) throw InputError("clip", "frame", "must be 'dataset' or 'gltf', got '" + name + "'");
    input.frame = *frame;
  }
  return input;
}

py::dict retarget_to_pose_bones(const py::handle& clip_argument, const py::dict& description,
                                const py::handle& bonemap, std::optional<double> fps) {
  if (fps && !(*fps > 0 && *fps <= 1000)) throw InputError("fps", std::to_string(*fps), "must be in (0, 1000]");
  const ClipInput clip = clip_from_argument(clip_argument);
  std::string source;
  const Rig rig = rig_from_description(description, source);
  const BoneMap map = bone_map_from_argument(bonemap, rig, source);
  JointAnimation animation;
  {
    py::gil_scoped_release release;  // the solve is pure C++; a 60 s clip is ~900 frames
    const RetargetSolver solver(rig, map, source);
    animation = solver.solve(clip.dir_vecs, clip.frame, clip.fps);
    if (fps && *fps != animation.fps) animation = resample_animation(animation, *fps);
  }
  const size_t joints = animation.joints.size();
  const auto frames = static_cast<size_t>(animation.frame_count());
  std::vector<float> values(joints * frames * 4);
  for (size_t k = 0; k < joints; ++k) {
    const Eigen::Quaternionf rest_inverse = rig.joints[animation.joints[k]].rest_rotation.conjugate();
    float* out = values.data() + k * frames * 4;
    for (size_t f = 0; f < frames; ++f) {
      const Eigen::Quaternionf basis = (rest_inverse * animation.rotations[f][k]).normalized();
      out[f * 4 + 0] = basis.w();
      out[f * 4 + 1] = basis.x();
      out[f * 4 + 2] = basis.y();
      out[f * 4 + 3] = basis.z();
    }
  }
  // One owning buffer; each bone's (frames, 4) array is a view into it.
  const py::array_t<float> owner = to_numpy(std::move(values));
  const float* base = owner.data();
  py::dict result;
  for (size_t k = 0; k < joints; ++k) {
    py::array_t<float> view({static_cast<py::ssize_t>(frames), py::ssize_t(4)},
                            {py::ssize_t(4 * sizeof(float)), py::ssize_t(sizeof(float))},
                            base + k * frames * 4, owner);
    result[py::str(rig.joints[animation.joints[k]].name)] = view;
  }
  return result;
}

}  // namespace

void bind_retarget(py::module_& m) {
  m.def(
      "default_bonemap_presets",
      []() {
        py::dict presets;
        for (const std::string& name : bone_map_preset_names())
          presets[py::str(name)] = bone_map_to_dict(bone_map_preset(name));
        return presets;
      },
      "The built-in bone maps: {preset name: {ted10 joint: bone name or None}}. Joints: spine, neck, "
      "nose, head, l_shoulder, l_elbow, l_wrist, r_shoulder, r_elbow, r_wrist (l_ = the character's left).");
  m.def(
      "detect_bonemap",
      [](const std::vector<std::string>& names, const std::string& source) {
        return bone_map_to_dict(detect_bone_map(names, source));
      },
      py::arg("bone_names"), py::arg("source") = "armature",
      "Finds the ted10 joints among bone names (Mixamo, Rigify DEF-, Unreal, SMPL-X, side-marker "
      "variants). Returns {joint: bone name or None}; raises InputError listing what it could not find.");
  m.def("retarget", &retarget_to_pose_bones, py::arg("clip"), py::arg("rig"), py::arg("bonemap") = "auto",
        py::arg("fps") = py::none(),
        "Retargets a clip (a .clip.json path or a dict as read_clip returns) onto a rig described as "
        "{'name', 'names', 'parents', 'matrices': (bones, 4, 4) armature-space rest matrices (Blender's "
        "Bone.matrix_local)}. bonemap: 'auto', a preset, a bone-map JSON path or a {joint: name} dict. "
        "Returns {bone name: (frames, 4) float32} pose-bone rotations relative to the rest pose, in "
        "Blender's (w, x, y, z) order; frame k is at k / fps seconds (fps: the clip's when None).");
  m.def(
      "export_gltf",
      [](const std::string& clip_path, const std::string& rig_path, const std::string& out_path,
         const std::string& bonemap, std::optional<double> fps, const std::string& name) {
        RetargetRequest request;
        request.clip_path = clip_path;
        request.rig_path = rig_path;
        request.out_path = out_path;
        request.bone_map = bonemap == "AUTO" ? "auto" : bonemap;
        request.fps = fps;
        request.name = name;
        RetargetResult result;
        {
          py::gil_scoped_release release;
          result = retarget_clip_to_gltf(request);
        }
        py::dict summary;
        summary["animation"] = result.animation_name;
        summary["animated_joints"] = result.animated_joints;
        summary["keyframes"] = static_cast<long>(result.keyframes);
        summary["fps"] = result.fps;
        return summary;
      },
      py::arg("clip_path"), py::arg("rig_path"), py::arg("out_path"), py::arg("bonemap") = "auto",
      py::arg("fps") = py::none(), py::arg("name") = "",
      "Retargets a .clip.json onto the skin of a .glb/.gltf rig and writes the rig with the clip "
      "appended as a LINEAR rotation animation (.glb or .gltf by out_path's extension, atomically). "
      "Returns {animation, animated_joints, keyframes, fps}.");
}

}  // namespace gesturegen::python
