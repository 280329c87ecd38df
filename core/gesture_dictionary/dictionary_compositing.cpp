#include "core/gesture_dictionary/dictionary_compositing.h"

#include <algorithm>

#include "core/metrics/semantic_error.h"

namespace gesturegen {

float blend_in_weight(int distance) {
  if (distance <= 0) return 1.f;
  if (distance > kDictionaryBlendFrames) return 0.f;
  const float x = 1.f - float(distance) / float(kDictionaryBlendFrames + 1);
  return x * x * (3.f - 2.f * x);  // smoothstep: the arms ease in and out, no kink at either end
}

std::vector<int> driven_bones(GestureHand arms) {
  std::vector<int> bones;
  // Bones 3 and 6 are the clavicles (neck → shoulder).
  if (arms == GestureHand::Both || arms == GestureHand::Left) bones.insert(bones.end(), {3, ted10::kLeftUpperArm, ted10::kLeftForearm});
  if (arms == GestureHand::Both || arms == GestureHand::Right) bones.insert(bones.end(), {6, ted10::kRightUpperArm, ted10::kRightForearm});
  return bones;
}

PoseSequence played_motion(const DictionaryEntry& entry, bool mirror) {
  if (!mirror) return entry.dir_vecs;
  PoseSequence out(entry.dir_vecs.rows(), ted10::kPoseDims);
  for (Eigen::Index f = 0; f < entry.dir_vecs.rows(); ++f) out.row(f) = mirrored(PoseFrame(entry.dir_vecs.row(f)));
  return out;
}

void play_entries(PoseSequence& generated, const GestureDictionary& dictionary, const DictionarySchedule& schedule) {
  const Eigen::Index frames = generated.rows();
  PoseSequence target = PoseSequence::Zero(frames, ted10::kPoseDims);
  Eigen::MatrixXf weight = Eigen::MatrixXf::Zero(frames, ted10::kBoneCount);
  for (const PlayedEntry& p : schedule.played) {
    const DictionaryEntry& entry = dictionary.entries[p.match.entry];
    const PoseSequence motion = played_motion(entry, p.mirrored);
    const std::vector<int> bones = driven_bones(p.arms);
    const int from = std::max(0, p.start - kDictionaryBlendFrames);
    const int to = std::min(int(frames), p.end + kDictionaryBlendFrames);
    for (int t = from; t < to; ++t) {
      const int distance = t < p.start ? p.start - t : t >= p.end ? t - p.end + 1 : 0;
      const float w = entry.strength * blend_in_weight(distance);
      if (w <= 0) continue;
      const int k = p.motion_start + std::clamp(t, p.start, p.end - 1) - p.start;
      for (const int b : bones) {
        bone_vector(target, t, b) += w * bone_vector(motion, k, b);
        weight(t, b) = std::max(weight(t, b), w);
      }
    }
  }
  for (Eigen::Index t = 0; t < frames; ++t)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const float w = weight(t, b);
      if (w <= 0) continue;
      Eigen::Vector3f wanted = bone_vector(target, t, b);
      if (wanted.norm() <= 1e-6f) continue;  // two entries pulling exactly apart: keep the generator's
      wanted.normalize();
      Eigen::Vector3f blended = (1.f - w) * bone_vector(generated, t, b) + w * wanted;
      bone_vector(generated, t, b) = blended.norm() > 1e-6f ? Eigen::Vector3f(blended.normalized()) : wanted;
    }
}

}  // namespace gesturegen
