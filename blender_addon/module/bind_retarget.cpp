// Python: bone maps and retargeting for callers that describe a rig in plain terms (the Blender
// add-on), and glTF export through retarget/gltf_export.h.
//
//   default_bonemap_presets() -> {preset: {joint: bone name | None}}
//   detect_bonemap(bone_names, source="armature") -> {joint: bone name | None}
//   retarget(clip, rig, bonemap="auto", fps=None, body_collision=True) -> {bone name: (frames, 4) float32}
//   retarget_armature_space(clip, rig, bonemap="auto", fps=None, body_collision=True)
//       -> {"names": [bone], "matrices": (frames, bones, 4, 4) float32, "bonemap": {joint: bone}}
//   export_gltf(clip_path, rig_path, out_path, bonemap="auto", fps=None, name="", body_collision=True) -> dict
//
// The rig description `rig` is what Blender knows of an armature (no Blender types needed):
//   {"name": str (for messages), "names": [bone names], "parents": [parent name | None],
//    "matrices": (bones, 4, 4) rest matrices in ARMATURE space}
// `matrices` are Blender's Bone.matrix_local as np.array(bone.matrix_local) gives them: row-major
// (m[row][col]), the columns are the bone's X, Y (head → tail), Z axes, the last column the head.
// Units are the armature's; retargeting reads the body's up and left from the rest pose, so the
// armature's axes (Blender: Z up, faces −Y) need no conversion. Optionally
//    "mesh": {"positions": (n, 3) armature space, rest pose; "joints": (n, 4) int bone indices
//             into "names" (−1 = none); "weights": (n, 4)}
// the armature's skinned mesh, which the torso volume of the body collision is fitted to
// (retarget/torso_volume.h); without it the torso comes from the bone lengths.
//
// retarget_armature_space() is the same retargeting, returned as every bone's pose matrix in
// ARMATURE space per frame (Blender's PoseBone.matrix: rotation + head position, row-major): what
// the add-on's control-rig solve makes the deform bones follow.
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
#include "retarget/clip_retargeting.h"
#include "retarget/bone_map_choice.h"
#include "retarget/gltf_export.h"
#include "retarget/retarget_solver.h"
#include "retarget/rig_description.h"
#include "retarget/skinned_mesh.h"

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

// The description's optional "mesh" (see the top of this file) as a SkinnedMesh on `rig`, whose
// joints are the description's bones reordered parents-first (source_index = description index).
SkinnedMesh mesh_from_description(const py::dict& description, const Rig& rig, const std::string& source) {
  SkinnedMesh mesh;
  if (!description.contains("mesh") || description["mesh"].is_none()) return mesh;
  const auto part = description["mesh"].cast<py::dict>();
  for (const char* key : {"positions", "joints", "weights"})
    if (!part.contains(key)) throw InputError(source, std::string("mesh.") + key, "is missing");
  auto positions = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(part["positions"]);
  auto joints = py::array_t<long, py::array::c_style | py::array::forcecast>::ensure(part["joints"]);
  auto weights = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(part["weights"]);
  if (!positions || positions.ndim() != 2 || positions.shape(1) != 3)
    throw InputError(source, "mesh.positions", "must be an (n, 3) array");
  const auto n = positions.shape(0);
  if (!joints || joints.ndim() != 2 || joints.shape(0) != n || joints.shape(1) != 4)
    throw InputError(source, "mesh.joints", "must be an (n, 4) array of bone indices");
  if (!weights || weights.ndim() != 2 || weights.shape(0) != n || weights.shape(1) != 4)
    throw InputError(source, "mesh.weights", "must be an (n, 4) array");
  std::vector<int> rig_joint(rig.joints.size(), -1);  // description index → rig joint
  for (size_t j = 0; j < rig.joints.size(); ++j) rig_joint[rig.joints[j].source_index] = static_cast<int>(j);
  const double* p = positions.data();
  const long* b = joints.data();
  const double* w = weights.data();
  for (py::ssize_t v = 0; v < n; ++v) {
    mesh.rest_positions.emplace_back(static_cast<float>(p[3 * v]), static_cast<float>(p[3 * v + 1]),
                                     static_cast<float>(p[3 * v + 2]));
    std::array<int, 4> influence{};
    Eigen::Vector4f weight;
    for (int k = 0; k < 4; ++k) {
      const long bone = b[4 * v + k];
      if (bone < -1 || bone >= static_cast<long>(rig.joints.size()))
        throw InputError(source, "mesh.joints[" + std::to_string(v) + "]", "names bone " + std::to_string(bone) +
                                                                              ", which is not in names");
      influence[k] = bone < 0 ? -1 : rig_joint[bone];
      weight[k] = static_cast<float>(w[4 * v + k]);
    }
    mesh.joints.push_back(influence);
    mesh.weights.push_back(weight);
  }
  check_skinned_mesh(mesh, rig, source);
  return mesh;
}

RigAsset rig_asset_from_description(const py::dict& description) {
  RigAsset asset;
  asset.rig = rig_from_description(description, asset.source);
  asset.mesh = mesh_from_description(description, asset.rig, asset.source);
  return asset;
}

RetargetedClip retarget_described(const py::handle& clip_argument, const RigAsset& rig, const py::handle& bonemap,
                                  std::optional<double> fps, bool body_collision) {
  if (fps && !(*fps > 0 && *fps <= 1000)) throw InputError("fps", std::to_string(*fps), "must be in (0, 1000]");
  const FramedPoses clip = clip_from_argument(clip_argument);
  RetargetOptions options;
  options.fps = fps;
  options.keep_hands_out = body_collision;
  RigAsset with_map = rig;  // a bone-map dict or string becomes the rig's declared map
  with_map.declared_bone_map = bone_map_from_argument(bonemap, rig.rig, rig.source);
  py::gil_scoped_release release;  // the solve is pure C++; a 60 s clip is ~900 frames
  return retarget_onto(clip, with_map, options);
}

py::dict retarget_to_pose_bones(const py::handle& clip_argument, const py::dict& description,
                                const py::handle& bonemap, std::optional<double> fps, bool body_collision) {
  const RigAsset asset = rig_asset_from_description(description);
  const Rig& rig = asset.rig;
  const JointAnimation animation = retarget_described(clip_argument, asset, bonemap, fps, body_collision).animation;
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

py::dict retarget_to_armature_space(const py::handle& clip_argument, const py::dict& description,
                                    const py::handle& bonemap, std::optional<double> fps, bool body_collision) {
  const RigAsset asset = rig_asset_from_description(description);
  const Rig& rig = asset.rig;
  const RetargetedClip retargeted = retarget_described(clip_argument, asset, bonemap, fps, body_collision);
  const JointAnimation& animation = retargeted.animation;
  const auto frames = static_cast<size_t>(animation.frame_count());
  const size_t bones = rig.joints.size();
  std::vector<float> values(frames * bones * 16);
  for (size_t f = 0; f < frames; ++f) {
    const std::vector<Eigen::Quaternionf> pose = animation.full_pose(rig, static_cast<Eigen::Index>(f));
    const std::vector<Eigen::Affine3f> world = world_transforms(rig, &pose);
    for (size_t j = 0; j < bones; ++j) {
      const Eigen::Matrix4f m = world[j].matrix();
      float* out = values.data() + (f * bones + j) * 16;
      for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) out[r * 4 + c] = m(r, c);  // row-major, as numpy reads it
    }
  }
  py::array_t<float> matrices({static_cast<py::ssize_t>(frames), static_cast<py::ssize_t>(bones), py::ssize_t(4),
                               py::ssize_t(4)});
  std::copy(values.begin(), values.end(), matrices.mutable_data());
  py::list names;
  for (size_t j = 0; j < bones; ++j) names.append(rig.joints[j].name);
  py::dict result;
  result["names"] = names;
  result["matrices"] = matrices;
  result["bonemap"] = bone_map_to_dict(retargeted.bone_map);
  result["hands_adjusted_frames"] = static_cast<long>(retargeted.hands.frames_adjusted);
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
      "read_bonemap",
      [](const std::string& argument) {
        const auto presets = bone_map_preset_names();
        const BoneMap map = std::find(presets.begin(), presets.end(), argument) != presets.end()
                                ? bone_map_preset(argument)
                                : read_bone_map(argument);
        const std::string text = bone_map_to_json(map).dump();
        return py::module_::import("json").attr("loads")(text);
      },
      py::arg("preset_or_path"),
      "A preset or bone-map JSON file as the checked document: {'format', 'version', 'joints': {joint: name | "
      "None}, 'controls': {part: control bone} (control rigs), 'fk_switches': [{'bone', 'property', 'value'}]}. "
      "Raises InputError naming the file and field.");
  m.def(
      "detect_bonemap",
      [](const std::vector<std::string>& names, const std::string& source) {
        return bone_map_to_dict(detect_bone_map(names, source));
      },
      py::arg("bone_names"), py::arg("source") = "armature",
      "Finds the ted10 joints among bone names (Mixamo, Rigify DEF-, Unreal, SMPL-X, side-marker "
      "variants). Returns {joint: bone name or None}; raises InputError listing what it could not find.");
  m.def("retarget", &retarget_to_pose_bones, py::arg("clip"), py::arg("rig"), py::arg("bonemap") = "auto",
        py::arg("fps") = py::none(), py::arg("body_collision") = true,
        "Retargets a clip (a .clip.json path or a dict as read_clip returns) onto a rig described as "
        "{'name', 'names', 'parents', 'matrices': (bones, 4, 4) armature-space rest matrices (Blender's "
        "Bone.matrix_local)}. bonemap: 'auto', a preset, a bone-map JSON path or a {joint: name} dict. "
        "Returns {bone name: (frames, 4) float32} pose-bone rotations relative to the rest pose, in "
        "Blender's (w, x, y, z) order; frame k is at k / fps seconds (fps: the clip's when None). "
        "body_collision: keep forearms and hands out of the torso (fitted to rig['mesh'] when given).");
  m.def("retarget_armature_space", &retarget_to_armature_space, py::arg("clip"), py::arg("rig"),
        py::arg("bonemap") = "auto", py::arg("fps") = py::none(), py::arg("body_collision") = true,
        "The same retargeting as retarget(), returned as {'names': every bone (parents first), 'matrices': "
        "(frames, bones, 4, 4) float32 armature-space pose matrices (row-major, as PoseBone.matrix), "
        "'bonemap': {joint: bone}, 'hands_adjusted_frames': int}.");
  m.def(
      "export_gltf",
      [](const std::string& clip_path, const std::string& rig_path, const std::string& out_path,
         const std::string& bonemap, std::optional<double> fps, const std::string& name, bool body_collision) {
        RetargetRequest request;
        request.clip_path = clip_path;
        request.rig_path = rig_path;
        request.out_path = out_path;
        request.options.bone_map = bonemap == "AUTO" ? "auto" : bonemap;
        request.options.fps = fps;
        request.options.keep_hands_out = body_collision;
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
      py::arg("fps") = py::none(), py::arg("name") = "", py::arg("body_collision") = true,
      "Retargets a .clip.json onto the skin of a .glb/.gltf rig and writes the rig with the clip "
      "appended as a LINEAR rotation animation (.glb or .gltf by out_path's extension, atomically). "
      "Returns {animation, animated_joints, keyframes, fps}.");
}

}  // namespace gesturegen::python
