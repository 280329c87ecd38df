#include "core/train/gan_losses.h"

#include "core/model_inputs/frame_word_features.h"
#include "core/train/motion_losses.h"

namespace gesturegen {

GeneratorStep generator_step(GestureNetwork& network, SegmentBatch& batch, const TrainingConfig& t,
                             RetrievalStats& retrieval) {
  GeneratorStep g;
  if (const auto& baseline = network->baseline()) {
    BaselineTrainingStep step = baseline->training_step(batch.inputs, batch.poses);
    g.poses = step.poses;
    g.losses = std::move(step.losses);
    return g;
  }
  {
    torch::NoGradGuard no_grad;
    g.target_value = network->pose_autoencoder()->encode(batch.poses);
  }
  // A training read ranks the slots its own clip wrote last (dictionary_network.h): no
  // segment retrieves its own motion, nor a neighbouring segment's of the same clip.
  batch.inputs.reader_clip = batch.clip;
  attach_word_features(batch.inputs, batch.words, network->config(), "config " + network->config().name);
  auto out = network->generate(batch.inputs);
  g.poses = out.poses;
  g.lookup = out.lookup;
  g.losses.push_back({"l1", torch::l1_loss(out.poses, batch.poses), t.l1_weight});
  // Smoothness (motion_losses.h): the generated velocities and accelerations follow the data's.
  if (t.motion_velocity_weight > 0)
    g.losses.push_back({"velocity", velocity_l1(out.poses, batch.poses), t.motion_velocity_weight});
  if (t.motion_acceleration_weight > 0)
    g.losses.push_back({"acceleration", acceleration_l1(out.poses, batch.poses), t.motion_acceleration_weight});
  if (t.motion_direction_weight > 0)
    g.losses.push_back({"direction", velocity_reversal_loss(out.poses, batch.poses), t.motion_direction_weight});
  // Energy (motion_losses.h): the segment's speed and the batch's range of poses are the data's.
  if (t.motion_speed_weight > 0)
    g.losses.push_back({"speed", speed_matching_loss(out.poses, batch.poses), t.motion_speed_weight});
  if (t.motion_spread_weight > 0)
    g.losses.push_back({"spread", spread_matching_loss(out.poses, batch.poses), t.motion_spread_weight});
  if (out.lookup) {
    retrieval.add_lookup(*out.lookup);
    g.losses.push_back({"triplet", network->dictionary()->triplet_loss(*out.lookup, g.target_value, &retrieval),
                        t.triplet_weight});
  }
  return g;
}

torch::Tensor adversarial_target_loss(const torch::Tensor& logits, bool real, AdversarialLoss kind) {
  if (kind == AdversarialLoss::LSGAN) return (torch::sigmoid(logits) - (real ? 1.0 : 0.0)).pow(2).mean();
  return torch::binary_cross_entropy_with_logits(logits, real ? torch::ones_like(logits) : torch::zeros_like(logits));
}

}  // namespace gesturegen
