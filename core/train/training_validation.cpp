#include "core/train/training_validation.h"

#include "core/skeleton/normalisation.h"
#include "core/train/evaluation_network.h"
#include "core/train/segment_batch.h"

namespace gesturegen {

double mean_pose_l1_on(const Dataset& data, Split split) {
  // The mean-pose baseline answers zeros in the model's mean-subtracted space.
  double sum = 0;
  int64_t count = 0;
  for (int64_t i = 0; i < data.size(split); ++i) {
    PoseSequence poses = Eigen::Map<const PoseSequence>(data.segment(split, i).poses, kSegmentFrames, ted10::kPoseDims);
    sum += subtract_mean_pose(poses).cwiseAbs().sum();
    count += poses.size();
  }
  return count ? sum / double(count) : 0.0;
}

double validate_pose_autoencoder(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size,
                                 nlohmann::json& line) {
  const double l1 = mean_abs_error_on(network, data, split, batch_size, [&](const SegmentBatch& batch) {
    return network->pose_autoencoder()->forward(batch.poses);
  });
  line["pose_ae_l1"] = l1;
  return l1;
}

double validate_generator(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size,
                          nlohmann::json& line, const DatasetGestureMemory* gesture_memory) {
  EvaluationOptions evaluation;
  evaluation.gesture_memory = gesture_memory;
  evaluation.splits = {split};
  evaluation.batch_size = batch_size;
  const nlohmann::json metrics = to_json(evaluate_network(network, data, "dataset", evaluation));
  for (const char* key : {"l1", "fgd", "joint_mae"}) line[key] = metrics[key];
  for (const char* key : {"e_syn", "e_absdiv", "e_div"}) line[key] = metrics["generated"][key];
  for (const char* key : {"jitter_ratio", "semantic"})
    if (metrics.contains(key)) line[key] = metrics[key];
  return metrics["l1"].get<double>();
}

nlohmann::json retrieval_json(const RetrievalStats& r, DictionaryNetworkImpl& dictionary) {
  auto share = [](int64_t part, int64_t whole) { return whole > 0 ? double(part) / double(whole) : 0.0; };
  return {{"lookups", r.lookups},
          {"answered_unwritten", share(r.answered_unwritten, r.lookups)},
          {"answered_own_clip", share(r.answered_own_clip, r.lookups)},
          {"updates", r.updates},
          {"merges", share(r.merges, r.updates)},
          {"own_refreshes", share(r.own_refreshes, r.updates)},
          {"new_slots", share(r.new_slots, r.updates)},
          {"triplet_candidates", share(r.triplet_candidates, r.lookups)},
          {"triplet_fired", share(r.triplet_fired, r.lookups)},
          {"written_slots", dictionary.written_slots()},
          {"memory_size", dictionary.keys().size(0)}};
}

}  // namespace gesturegen
