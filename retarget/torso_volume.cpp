#include "retarget/torso_volume.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "retarget/rotation_math.h"

namespace gesturegen {

using Eigen::Vector3f;

namespace {

constexpr int kMostSlices = 24, kFewestSlices = 6;
constexpr size_t kVerticesPerSlice = 25;  // a low-poly torso gets fewer, thicker slices
constexpr size_t kMinTorsoVertices = 200;   // fewer: the mesh hardly covers a torso, use the bones
constexpr size_t kMinSliceVertices = 12;
// Proportions of the bone-length fallback, in shoulder widths (joint to joint): the default
// character's mesh fit (tests/unit/retarget/test_torso_volume.cpp prints them).
constexpr float kFallbackHalfWidth = 0.42f, kFallbackHalfDepth = 0.28f, kFallbackForward = 0.0f;
constexpr float kFallbackBelowSpine = 0.45f;  // bottom of the torso below the spine joint, × spine→neck

constexpr float kTwoPi = 2 * static_cast<float>(kPi);

// An ellipse's radius towards `angle` (from the first semi-axis).
float ellipse_radius(float half_width, float half_depth, float angle) {
  const float c = std::cos(angle) / half_width, s = std::sin(angle) / half_depth;
  return 1.0f / std::sqrt(c * c + s * s);
}

float percentile(std::vector<float> values, float q) {
  const size_t k = std::min(values.size() - 1, static_cast<size_t>(q * static_cast<float>(values.size() - 1) + 0.5f));
  std::nth_element(values.begin(), values.begin() + static_cast<long>(k), values.end());
  return values[k];
}

// Rig world → the body frame of the retargeting (left, up, forward) about the spine joint, rest pose.
struct BodyFrame {
  Eigen::Matrix3f axes;  // columns left, up, forward
  Vector3f origin;
  Vector3f operator()(const Vector3f& p) const { return axes.transpose() * (p - origin); }
};

// A mesh vertex skinned mostly to a torso joint: where it is (body frame) and that joint.
struct TorsoSample {
  Vector3f q;
  int joint;
};

std::vector<TorsoSample> torso_samples(const SkinnedMesh& mesh, const RetargetSolver& solver, const BodyFrame& body) {
  std::vector<bool> is_torso(solver.rig().joints.size(), false);
  for (int j : TorsoVolume::torso_joints(solver)) is_torso[j] = true;
  std::vector<TorsoSample> samples;
  for (size_t v = 0; v < mesh.vertex_count(); ++v) {
    const int j = mesh.dominant_joint(v);
    if (j >= 0 && is_torso[j]) samples.push_back({body(mesh.rest_positions[v]), j});
  }
  return samples;
}

// The torso's height range from its vertices, up to the neck at most.
std::pair<float, float> mesh_height_range(const std::vector<TorsoSample>& samples, float neck_height) {
  float low = samples[0].q.y(), high = low;
  for (const TorsoSample& s : samples) {
    low = std::min(low, s.q.y());
    high = std::max(high, s.q.y());
  }
  return {low, std::min(high, neck_height)};
}

// The (left, forward) points of slice k's vertices, and per torso joint how many it carries.
struct SliceVertices {
  std::vector<Eigen::Vector2f> points;
  std::map<int, int> votes;
};

SliceVertices slice_vertices(const std::vector<TorsoSample>& samples, int k, int slice_count, float low, float spacing) {
  SliceVertices out;
  for (const TorsoSample& s : samples) {
    const int bin = std::clamp(static_cast<int>((s.q.y() - low) / spacing), 0, slice_count - 1);
    if (bin != k) continue;
    out.points.emplace_back(s.q.x(), s.q.z());
    ++out.votes[s.joint];
  }
  return out;
}

// Each sector's farthest point from `centre`; -1 where a sector has none.
std::array<float, TorsoSlice::kSectors> farthest_per_sector(const std::vector<Eigen::Vector2f>& points,
                                                            const Eigen::Vector2f& centre) {
  std::array<float, TorsoSlice::kSectors> radius;
  radius.fill(-1);
  for (const auto& p : points) {
    const Eigen::Vector2f d = p - centre;
    float angle = std::atan2(d.y(), d.x());
    if (angle < 0) angle += kTwoPi;
    const int sector = static_cast<int>(std::lround(angle / kTwoPi * TorsoSlice::kSectors)) % TorsoSlice::kSectors;
    radius[sector] = std::max(radius[sector], d.norm());
  }
  return radius;
}

// Sectors without a vertex (radius ≤ 0), interpolated by angle between their nearest known
// neighbours on each side. Needs at least one known sector.
std::array<float, TorsoSlice::kSectors> fill_empty_sectors(const std::array<float, TorsoSlice::kSectors>& radius) {
  constexpr int n = TorsoSlice::kSectors;
  std::array<float, n> filled{};
  for (int i = 0; i < n; ++i) {
    if (radius[i] > 0) {
      filled[i] = radius[i];
      continue;
    }
    int before = 1, after = 1;  // distances to the nearest known sectors on each side
    while (radius[(i - before + n) % n] <= 0) ++before;
    while (radius[(i + after) % n] <= 0) ++after;
    const float a = radius[(i - before + n) % n];
    const float b = radius[(i + after) % n];
    filled[i] = a + (b - a) * static_cast<float>(before) / static_cast<float>(before + after);
  }
  return filled;
}

// One pass of a circular [1 2 1] / 4 filter, never below a sector's own farthest vertex:
// vertex-to-vertex noise would make the outline's slope, and so the push direction, jump
// from sector to sector.
std::array<float, TorsoSlice::kSectors> smooth_outline(const std::array<float, TorsoSlice::kSectors>& raw) {
  constexpr int n = TorsoSlice::kSectors;
  std::array<float, n> smooth{};
  for (int i = 0; i < n; ++i)
    smooth[i] = std::max(raw[i], 0.25f * raw[(i + n - 1) % n] + 0.5f * raw[i] + 0.25f * raw[(i + 1) % n]);
  return smooth;
}

// Shapes `slice` around its vertices; false when they are too few (or cover under 3 sectors)
// to give an outline.
bool shape_slice_from_vertices(const SliceVertices& vertices, TorsoSlice& slice) {
  const std::vector<Eigen::Vector2f>& points = vertices.points;
  if (points.size() < kMinSliceVertices) return false;
  std::vector<float> left, forward;
  for (const auto& p : points) {
    left.push_back(p.x());
    forward.push_back(p.y());
  }
  slice.centre_left = 0.5f * (percentile(left, 0.03f) + percentile(left, 0.97f));
  slice.centre_forward = 0.5f * (percentile(forward, 0.03f) + percentile(forward, 0.97f));
  const std::array<float, TorsoSlice::kSectors> farthest =
      farthest_per_sector(points, Eigen::Vector2f(slice.centre_left, slice.centre_forward));
  int known = 0;
  for (float r : farthest) known += r > 0 ? 1 : 0;
  if (known < 3) return false;
  slice.radius = smooth_outline(fill_empty_sectors(farthest));
  slice.joint = std::max_element(vertices.votes.begin(), vertices.votes.end(),
                                 [](auto& a, auto& b) { return a.second < b.second; })->first;
  return true;
}

// Every slice from the vertices at its height; one with too few takes its nearest shaped
// neighbour's outline (and joint), keeping its own height.
void shape_slices_from_mesh(std::vector<TorsoSlice>& slices, const std::vector<TorsoSample>& samples, float low,
                            float spacing) {
  const int n = static_cast<int>(slices.size());
  std::vector<bool> shaped(n, false);
  for (int k = 0; k < n; ++k) shaped[k] = shape_slice_from_vertices(slice_vertices(samples, k, n, low, spacing), slices[k]);
  for (int k = 0; k < n; ++k) {
    if (shaped[k]) continue;
    for (int d = 1; d < n; ++d) {
      const int pick = k - d >= 0 && shaped[k - d] ? k - d : (k + d < n && shaped[k + d] ? k + d : -1);
      if (pick < 0) continue;
      const float height = slices[k].height;
      slices[k] = slices[pick];
      slices[k].height = height;
      break;
    }
  }
}

// Without a mesh: elliptic slices of the fallback proportions, each moving with the chain joint
// whose segment holds its height (the hips below the spine joint).
void shape_slices_from_bones(std::vector<TorsoSlice>& slices, const RetargetSolver& solver, const BodyFrame& body,
                             const std::vector<Eigen::Affine3f>& rest_world, float shoulder_width) {
  const Rig& rig = solver.rig();
  const int spine = solver.joint_of(ted10::kSpine), neck = solver.joint_of(ted10::kNeck);
  std::vector<int> chain;
  for (int j = rig.joints[neck].parent; j >= 0; j = rig.joints[j].parent) {
    chain.push_back(j);
    if (j == spine) break;
  }
  const int hips = rig.joints[spine].parent;
  for (TorsoSlice& slice : slices) {
    for (int i = 0; i < TorsoSlice::kSectors; ++i)
      slice.radius[i] = ellipse_radius(kFallbackHalfWidth * shoulder_width, kFallbackHalfDepth * shoulder_width,
                                       kTwoPi * static_cast<float>(i) / TorsoSlice::kSectors);
    slice.centre_forward = kFallbackForward * shoulder_width;
    slice.joint = slice.height < 0 && hips >= 0 ? hips : spine;
    float best = -std::numeric_limits<float>::infinity();
    for (int j : chain) {
      const float h = body(rest_world[j].translation()).y();
      if (h <= slice.height && h > best) {
        best = h;
        slice.joint = j;
      }
    }
  }
}

}  // namespace

float TorsoSlice::radius_towards(float angle) const {
  float sector = angle / kTwoPi * kSectors;
  sector -= std::floor(sector / kSectors) * kSectors;  // [0, kSectors)
  const int k = static_cast<int>(sector) % kSectors;
  const float t = sector - std::floor(sector);
  return radius[k] + t * (radius[(k + 1) % kSectors] - radius[k]);
}

std::vector<int> TorsoVolume::torso_joints(const RetargetSolver& solver) {
  const Rig& rig = solver.rig();
  const int spine = solver.joint_of(ted10::kSpine), neck = solver.joint_of(ted10::kNeck);
  const int shoulders[2] = {solver.joint_of(ted10::kLeftShoulder), solver.joint_of(ted10::kRightShoulder)};
  std::vector<bool> chain(rig.joints.size(), false);
  for (int j = rig.joints[neck].parent; j >= 0; j = rig.joints[j].parent) {
    chain[j] = true;
    if (j == spine) break;
  }
  // Leads to the neck or an arm: never torso (its vertices are the neck's, the clavicle's, …).
  auto leads_away = [&](int j) {
    return rig.is_ancestor(j, neck) || rig.is_ancestor(j, shoulders[0]) || rig.is_ancestor(j, shoulders[1]);
  };
  std::vector<int> out;
  for (int j = 0; j < static_cast<int>(rig.joints.size()); ++j) {
    if (chain[j] || j == rig.joints[spine].parent) {
      out.push_back(j);
      continue;
    }
    // A side bone of the chain (breast, pelvis bone): its first chain ancestor reached without
    // passing anything that leads to the neck or an arm.
    bool torso = false;
    for (int a = j; a >= 0; a = rig.joints[a].parent) {
      if (chain[a]) {
        torso = a != j;
        break;
      }
      if (leads_away(a)) break;
    }
    if (torso) out.push_back(j);
  }
  return out;
}

TorsoVolume TorsoVolume::fit(const RetargetSolver& solver, const SkinnedMesh* mesh) {
  const Rig& rig = solver.rig();
  TorsoVolume volume;
  volume.rest_world_ = world_transforms(rig);
  volume.body_axes_ = solver.body_axes();
  const auto position = [&](int j) -> Vector3f { return volume.rest_world_[j].translation(); };
  volume.origin_ = position(solver.joint_of(ted10::kSpine));
  volume.shoulder_width_ =
      (position(solver.joint_of(ted10::kLeftShoulder)) - position(solver.joint_of(ted10::kRightShoulder))).norm();
  const BodyFrame body{volume.body_axes_, volume.origin_};
  const float neck_height = body(position(solver.joint_of(ted10::kNeck))).y();
  const std::vector<TorsoSample> samples = mesh ? torso_samples(*mesh, solver, body) : std::vector<TorsoSample>();
  volume.from_mesh_ = samples.size() >= kMinTorsoVertices;

  const auto [low, high] = volume.from_mesh_ ? mesh_height_range(samples, neck_height)
                                             : std::pair<float, float>(-kFallbackBelowSpine * neck_height, neck_height);
  const int slice_count = volume.from_mesh_ ? std::clamp(static_cast<int>(samples.size() / kVerticesPerSlice),
                                                         kFewestSlices, kMostSlices)
                                            : kMostSlices;
  volume.spacing_ = (high - low) / static_cast<float>(slice_count);
  volume.slices_.resize(slice_count);
  for (int k = 0; k < slice_count; ++k)
    volume.slices_[k].height = low + (static_cast<float>(k) + 0.5f) * volume.spacing_;

  if (volume.from_mesh_)
    shape_slices_from_mesh(volume.slices_, samples, low, volume.spacing_);
  else
    shape_slices_from_bones(volume.slices_, solver, body, volume.rest_world_, volume.shoulder_width_);
  return volume;
}

TorsoVolume::Posed TorsoVolume::posed(const std::vector<Eigen::Affine3f>& world) const {
  Posed posed;
  posed.volume_ = this;
  for (const TorsoSlice& slice : slices_)
    posed.to_rest_.push_back(rest_world_[slice.joint] * world[slice.joint].inverse());
  return posed;
}

TorsoClearance TorsoVolume::Posed::clearance(const Vector3f& point) const {
  const TorsoVolume& v = *volume_;
  const auto& slices = v.slices_;
  const int n = static_cast<int>(slices.size());
  const float low = slices.front().height - 0.5f * v.spacing_;
  TorsoClearance best;
  for (int k = 0; k < n; ++k) {
    // The point as the slice's joint sees it in the rest pose, in body coordinates.
    const Vector3f rest_point = to_rest_[k] * point;
    const Vector3f q = v.body_axes_.transpose() * (rest_point - v.origin_);
    const float bin = (q.y() - low) / v.spacing_;
    if (bin < static_cast<float>(k) || bin >= static_cast<float>(k + 1)) continue;
    // The outline interpolated between this slice's centre height and its neighbour's.
    const float offset = bin - static_cast<float>(k) - 0.5f;
    const TorsoSlice& a = slices[k];
    const TorsoSlice& b = slices[std::clamp(k + (offset < 0 ? -1 : 1), 0, n - 1)];
    const float t = std::abs(offset);
    const float cl = a.centre_left + t * (b.centre_left - a.centre_left);
    const float cf = a.centre_forward + t * (b.centre_forward - a.centre_forward);
    // Distance along the ray from the outline's centre through the point (radial, so every point
    // of a hand deep inside is pushed the same way, out from the torso's axis).
    const Eigen::Vector2f offset2(q.x() - cl, q.z() - cf);
    const float r = offset2.norm();
    const Eigen::Vector2f direction = r > 1e-6f ? Eigen::Vector2f(offset2 / r) : Eigen::Vector2f(0, 1);
    const float angle = std::atan2(direction.y(), direction.x());
    auto outline = [&](float at) { return a.radius_towards(at) + t * (b.radius_towards(at) - a.radius_towards(at)); };
    const float radius = outline(angle);
    TorsoClearance here;
    here.distance = r - radius;
    // The gradient of r − R(θ): radial, less R'(θ) / r along the tangent (θ increasing).
    const float step = 1e-3f;
    const float slope = (outline(angle + step) - outline(angle - step)) / (2 * step);
    const Eigen::Vector2f tangent(-direction.y(), direction.x());
    const Eigen::Vector2f gradient = direction - (r > 1e-6f ? slope / r : 0.0f) * tangent;
    const Vector3f normal_body(gradient.x(), 0, gradient.y());
    if (here.distance < best.distance) {
      // Rest body axes → posed world: undo to_rest's rotation.
      here.outward = to_rest_[k].linear().inverse() * (v.body_axes_ * normal_body);
      best = here;
    }
  }
  return best;
}

}  // namespace gesturegen
