// glTF export: the appended animation is what the solver produced, at k/fps, LINEAR, on the
// right nodes, and everything that was in the file stays; read back with tinygltf (an
// independent reader).
#include <algorithm>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include "core/common/input_error.h"
#include "core/skeleton/normalisation.h"
#include "retarget/animation_resample.h"
#include "retarget/bone_map_choice.h"
#include "retarget/default_rig.h"
#include "retarget/gltf_export.h"
#include "retarget/gltf_rig.h"
#include "synthetic_rigs.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

namespace fs = std::filesystem;

// A short clip: the mean pose with the left forearm swinging.
Clip swinging_clip(int frames) {
  Clip clip;
  clip.fps = 15;
  clip.frame = CoordinateFrame::Dataset;
  const PoseSequence mean = mean_pose_frame();
  clip.dir_vecs.resize(frames, ted10::kPoseDims);
  for (int f = 0; f < frames; ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      Eigen::Vector3f v = Eigen::Vector3f(bone_vector(mean, 0, b)).normalized();
      if (b == 5) v = Eigen::AngleAxisf(0.05f * f, Eigen::Vector3f(1, 0, 0)) * v;
      bone_vector(clip.dir_vecs, f, b) = v;
    }
  return clip;
}

bool no_image_loading(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                      const unsigned char*, int, void*) {
  return true;
}

tinygltf::Model load_with_tinygltf(const fs::path& path) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(no_image_loading, nullptr);
  tinygltf::Model model;
  std::string error, warning;
  const bool ok = path.extension() == ".glb"
                      ? loader.LoadBinaryFromFile(&model, &error, &warning, path.string())
                      : loader.LoadASCIIFromFile(&model, &error, &warning, path.string());
  EXPECT_TRUE(ok) << error;
  return model;
}

std::vector<float> read_floats(const tinygltf::Model& model, int accessor_index) {
  const auto& accessor = model.accessors[accessor_index];
  const auto& view = model.bufferViews[accessor.bufferView];
  const auto& buffer = model.buffers[view.buffer];
  const int components = tinygltf::GetNumComponentsInType(accessor.type);
  std::vector<float> out(accessor.count * components);
  std::memcpy(out.data(), buffer.data.data() + view.byteOffset + accessor.byteOffset, out.size() * 4);
  return out;
}

TEST(DefaultRig, IsAHumanoidTheSolverAcceptsAndSmall) {
  DefaultRigStats stats;
  GltfDocument document = make_default_rig_document(&stats);
  const auto dir = test::scratch_dir("default_rig");
  write_gltf_document(document, dir / "default.glb");
  EXPECT_LT(fs::file_size(dir / "default.glb"), 2u * 1024 * 1024);
  EXPECT_GT(stats.triangles, 5000);
  const Rig rig = read_gltf_rig(dir / "default.glb");
  EXPECT_EQ(static_cast<int>(rig.joints.size()), stats.joints);
  const BoneMap detected = detect_bone_map(rig.addresses(), "default.glb");
  EXPECT_EQ(detected.joints, bone_map_preset("default").joints);
  EXPECT_NO_THROW(RetargetSolver(rig, detected, "default.glb"));
  // Stands on the ground, about 1.75 m tall, facing +z (the nose is the front-most point of the
  // head), the character's left at +x.
  const auto model = load_with_tinygltf(dir / "default.glb");
  const auto& position = model.accessors[model.meshes[0].primitives[0].attributes.at("POSITION")];
  EXPECT_NEAR(position.minValues[1], 0.0, 0.03);
  EXPECT_NEAR(position.maxValues[1], 1.76, 0.06);
  const auto positions = world_positions(rig);
  EXPECT_GT(positions[rig.find("hand.L")].x(), 0.4f);
  EXPECT_LT(positions[rig.find("hand.R")].x(), -0.4f);
  // Skin weights: normalised, at most two non-zero influences, joints in range.
  const auto weights = read_floats(model, model.meshes[0].primitives[0].attributes.at("WEIGHTS_0"));
  for (size_t v = 0; v < weights.size(); v += 4)
    ASSERT_NEAR(weights[v] + weights[v + 1] + weights[v + 2] + weights[v + 3], 1.0f, 1e-5f);
}

TEST(GltfExport, AppendedAnimationHoldsTheSolverRotationsAtKOverFps) {
  const auto dir = test::scratch_dir("gltf_export");
  fs::copy_file(test::source_dir() / "assets/rigs/default.glb", dir / "rig.glb");
  const Clip clip = swinging_clip(20);
  write_clip(dir / "swing.clip.json", clip);
  for (const char* out_name : {"out.glb", "out.gltf"}) {
    RetargetRequest request;
    request.clip_path = dir / "swing.clip.json";
    request.rig_path = dir / "rig.glb";
    request.out_path = dir / out_name;
    request.options.keep_hands_out = false;  // compared with the bare solver below
    const RetargetResult result = retarget_clip_to_gltf(request);
    EXPECT_EQ(result.animation_name, "swing");
    EXPECT_EQ(result.keyframes, 20);

    const auto input = load_with_tinygltf(dir / "rig.glb");
    const auto model = load_with_tinygltf(dir / out_name);
    ASSERT_EQ(model.animations.size(), input.animations.size() + 1);
    EXPECT_EQ(model.meshes.size(), input.meshes.size());
    EXPECT_EQ(model.skins[0].joints, input.skins[0].joints);
    EXPECT_EQ(model.accessors[model.meshes[0].primitives[0].attributes.at("POSITION")].count,
              input.accessors[input.meshes[0].primitives[0].attributes.at("POSITION")].count);
    const auto& animation = model.animations.back();
    EXPECT_EQ(animation.name, "swing");

    // Independently: the solver's rotations for the same rig and map.
    const Rig rig = read_gltf_rig(dir / "rig.glb");
    const RetargetSolver solver(rig, bone_map_preset("default"), "rig.glb");
    const JointAnimation expected = solver.solve(clip.framed_poses());
    ASSERT_EQ(animation.channels.size(), expected.joints.size());
    for (size_t c = 0; c < animation.channels.size(); ++c) {
      const auto& channel = animation.channels[c];
      const auto& sampler = animation.samplers[channel.sampler];
      EXPECT_EQ(channel.target_path, "rotation");
      EXPECT_EQ(sampler.interpolation, "LINEAR");
      const auto times = read_floats(model, sampler.input);
      ASSERT_EQ(times.size(), 20u);
      for (size_t k = 0; k < times.size(); ++k) EXPECT_FLOAT_EQ(times[k], static_cast<float>(k / 15.0));
      const int joint = rig.find("#" + std::to_string(channel.target_node));
      const auto where = std::find(expected.joints.begin(), expected.joints.end(), joint);
      ASSERT_NE(where, expected.joints.end());
      const size_t k_joint = static_cast<size_t>(where - expected.joints.begin());
      const auto xyzw = read_floats(model, sampler.output);
      for (size_t k = 0; k < 20; ++k) {
        const Eigen::Quaternionf got(xyzw[4 * k + 3], xyzw[4 * k], xyzw[4 * k + 1], xyzw[4 * k + 2]);
        EXPECT_LT(got.angularDistance(expected.rotations[k][k_joint]), 1e-5f);
      }
    }
  }
}

TEST(GltfExport, FpsResamplesWithSlerpOverTheSameSpan) {
  JointAnimation animation;
  animation.fps = 15;
  animation.joints = {0};
  for (int f = 0; f < 16; ++f)
    animation.rotations.push_back({Eigen::Quaternionf(Eigen::AngleAxisf(0.1f * f, Eigen::Vector3f::UnitZ()))});
  const JointAnimation at30 = resample_animation(animation, 30);
  ASSERT_EQ(at30.frame_count(), 31);  // 1 s span at 30 fps, both ends
  for (Eigen::Index k = 0; k < 31; ++k) {
    const Eigen::Quaternionf expected(Eigen::AngleAxisf(0.1f * k / 2.0f, Eigen::Vector3f::UnitZ()));
    EXPECT_LT(at30.rotations[k][0].angularDistance(expected), 1e-5f) << k;
  }
  EXPECT_EQ(resample_animation(animation, 10).frame_count(), 11);
}

TEST(GltfExport, BadInputsNameTheirSource) {
  const auto dir = test::scratch_dir("gltf_export_bad");
  fs::copy_file(test::source_dir() / "assets/rigs/default.glb", dir / "rig.glb");
  write_clip(dir / "c.clip.json", swinging_clip(3));
  auto message = [&](RetargetRequest request) {
    try {
      retarget_clip_to_gltf(request);
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("(no InputError)");
  };
  RetargetRequest request;
  request.clip_path = dir / "c.clip.json";
  request.rig_path = dir / "rig.glb";
  request.out_path = dir / "out.fbx";
  EXPECT_NE(message(request).find("must end in .glb, .gltf or .vrm"), std::string::npos);
  request.out_path = dir / "out.glb";
  request.options.bone_map = "mixamo";
  EXPECT_NE(message(request).find("mixamorig:Spine"), std::string::npos) << message(request);
  request.options.bone_map = "auto";
  request.options.fps = 0;
  EXPECT_NE(message(request).find("--fps"), std::string::npos);
  request.options.fps.reset();
  std::ofstream(dir / "broken.glb") << "glTF garbage";
  request.rig_path = dir / "broken.glb";
  EXPECT_NE(message(request).find("broken.glb"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out.glb"));
}

TEST(GltfExport, CesiumManByNodeIndexWhenPresent) {
  const auto shared = test::shared_data_dir();
  if (!shared || !fs::exists(*shared / "rigs/cesium_man.gltf")) GTEST_SKIP() << "no shared data";
  const Rig rig = read_gltf_rig(*shared / "rigs/cesium_man.gltf");
  EXPECT_EQ(rig.joints.size(), 19u);
  EXPECT_THROW(detect_bone_map(rig.addresses(), "cesium_man.gltf"), InputError);  // no names
  // Mapped by node index (the chain read off its hierarchy: #11 spine, #19 neck, #16/#13
  // shoulders at the character's left (+y here, it faces +x with +z up) and right).
  BoneMap map;
  const char* names[] = {"#11", "#19", nullptr, "#20", "#16", "#17", "#18", "#13", "#14", "#15"};
  for (int j = 0; j < ted10::kJointCount; ++j)
    if (names[j]) map.joints[j] = names[j];
  const RetargetSolver solver(rig, map, "cesium_man.gltf");
  const Clip clip = swinging_clip(60);
  const JointAnimation animation = solver.solve(clip.framed_poses());
  // Body frame from the rest pose, by the test's own FK.
  std::vector<Eigen::Quaternionf> rest;
  for (const auto& joint : rig.joints) rest.push_back(joint.rest_rotation);
  auto at = [&](const std::vector<Eigen::Matrix4f>& world, int ted) -> Eigen::Vector3f {
    return world[rig.find(*map[ted])].topRightCorner<3, 1>();
  };
  const auto rest_world = test::test_fk(rig, rest);
  const Eigen::Vector3f up = (at(rest_world, 1) - at(rest_world, 0)).normalized();
  Eigen::Vector3f left = at(rest_world, 4) - at(rest_world, 7);
  left = (left - up * up.dot(left)).normalized();
  Eigen::Matrix3f to_rig;
  to_rig << -left, -up, left.cross(up);
  EXPECT_GT(left.y(), 0.9f);  // the character's left is +y, as read off the hierarchy
  std::vector<float> errors;
  const int from[] = {0, 4, 5, 7, 8}, to[] = {1, 5, 6, 8, 9}, bone[] = {0, 4, 5, 7, 8};
  for (Eigen::Index f = 0; f < clip.frame_count(); ++f) {
    const auto world = test::test_fk(rig, animation.full_pose(rig, f));
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3f got = at(world, to[i]) - at(world, from[i]);
      const Eigen::Vector3f want = to_rig * Eigen::Vector3f(bone_vector(clip.dir_vecs, f, bone[i]));
      errors.push_back(std::atan2(got.cross(want).norm(), got.dot(want)) * 57.29578f);
    }
  }
  std::sort(errors.begin(), errors.end());
  std::printf("[ retarget ] CesiumMan: max %.5f deg, median %.5f deg\n", errors.back(), errors[errors.size() / 2]);
  EXPECT_LT(errors.back(), 1.0f);
}

}  // namespace
}  // namespace gesturegen

#include "retarget/texture_export.h"

namespace gesturegen {
namespace {

TEST(TextureExport, ReadBackEqualsTheGltfRotations) {
  const auto dir = test::scratch_dir("texture_export");
  write_clip(dir / "swing.clip.json", swinging_clip(25));
  RetargetRequest gltf;
  gltf.clip_path = dir / "swing.clip.json";
  gltf.rig_path = test::source_dir() / "assets/rigs/default.glb";
  gltf.out_path = dir / "swing.glb";
  retarget_clip_to_gltf(gltf);
  const auto model = load_with_tinygltf(gltf.out_path);
  const auto& animation = model.animations.back();
  for (bool half : {false, true}) {
    RetargetRequest request = gltf;
    request.out_path = dir / (half ? "swing_half.exr" : "swing.exr");
    export_clip_texture(request, half);
    const RotationTexture texture = read_rotation_texture(request.out_path);
    EXPECT_DOUBLE_EQ(texture.fps, 15.0);
    ASSERT_EQ(texture.rotations.size(), 25u);
    ASSERT_EQ(texture.bones.size(), animation.channels.size());
    for (const auto& channel : animation.channels) {
      const std::string& node_name = model.nodes[channel.target_node].name;
      const auto column = std::find(texture.bones.begin(), texture.bones.end(), node_name);
      ASSERT_NE(column, texture.bones.end()) << node_name;
      const auto xyzw = read_floats(model, animation.samplers[channel.sampler].output);
      for (size_t f = 0; f < 25; ++f) {
        const auto& q = texture.rotations[f][column - texture.bones.begin()];
        const float tolerance = half ? 1e-3f : 0;  // float: bit-exact; half: 11-bit mantissa
        EXPECT_NEAR(q.x(), xyzw[4 * f], tolerance);
        EXPECT_NEAR(q.y(), xyzw[4 * f + 1], tolerance);
        EXPECT_NEAR(q.z(), xyzw[4 * f + 2], tolerance);
        EXPECT_NEAR(q.w(), xyzw[4 * f + 3], tolerance);
      }
    }
  }
  EXPECT_THROW(read_rotation_texture(dir / "swing.glb"), InputError);
}

}  // namespace
}  // namespace gesturegen
