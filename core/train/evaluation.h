#pragma once
// The evaluation harness (DESIGN §6, paper §4.1 and Tables 2–3): a model generates every
// segment of a dataset split with the segment's first l_seed ground-truth frames as its seed (as
// in training and the paper), and the generated segments are scored against the ground truth:
//   e_syn, e_absdiv, e_div   at each threshold, e_syn and e_absdiv averaged over segments and
//                            e_div their ratio (diversity_metrics.h); the same metrics of the
//                            ground truth against itself (e_syn = 0, its own e_absdiv);
//   fgd                      Fréchet distance between the pose-feature latents (the pose
//                            autoencoder's 32-d encoding) of generated and ground-truth segments;
//   joint_mae                mean |ŷ − y| over the dir-vec components of the frames after the
//                            seed (frames l_seed … 33);
//   l1                       the training loss's L1: mean |output − y| in the model's own
//                            mean-subtracted space, before add_mean_pose (the trainer's
//                            validation L1 is this number);
//   jitter_ratio             e_absdiv at 90° of the generated segments over the ground truth's
//                            (1 = as many sharp reversals of bone velocity as the data has);
//   semantic                 the semantic error (semantic_error.h) over the lexicon gestures'
//                            hold windows inside each segment's frames after the seed, with the
//                            same error of the corpus's mean pose held still and their ratio —
//                            when the dataset's clips carry gesture provenance (the source
//                            folder's NAME.clip.json "gestures", e.g. the synthetic corpus);
//   memory                   how the dictionary's answers reached the generator: "normal",
//                            "shuffled" (each segment gets the value — and the words — retrieved
//                            for a segment of another clip: a seeded permutation over the whole
//                            split) or "zeroed" (a zero latent whose words match nothing) — if
//                            the numbers do not move, the generator does not use the memory;
//   motion                   how human the motion is (motion_comparison.h; docs/evaluation.md):
//                            arm speed, upper-arm raise, rest and jitter over the segments pooled
//                            (34 frames each, seed frames included), the ground truth's as the
//                            reference — the long-form report (corpus_evaluation.h) has the same
//                            figures over whole clips, which is how a user sees the motion;
//   seconds, segments_per_s  wall time of generation and scoring for the split.
// Scores are taken on what a user gets: the model's output with the mean pose added back and
// every bone rescaled to unit length (add_mean_pose), exactly what --save-clips writes, so the
// numbers can be recomputed from the saved clips.
// This header is torch-free so the CLI can include it (evaluation_network.h takes a network).
#include <filesystem>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/data/dataset.h"
#include "core/metrics/diversity_metrics.h"
#include "core/metrics/motion_comparison.h"
#include "core/metrics/semantic_error.h"
#include "core/train/memory_readout.h"

namespace gesturegen {

class DatasetGestureMemory;  // dataset_gesture_memory.h

struct EvaluationOptions {
  std::vector<Split> splits = {Split::Test};         // several: their segments pooled ("all")
  std::vector<double> thresholds_deg = {90.0, 120.0};
  int64_t batch_size = 64;
  std::filesystem::path save_clips;    // non-empty: one generated and one reference clip per segment
  std::filesystem::path feature_model; // non-empty: FGD in THIS model's pose-AE latent (so systems
                                       // compare in one space); empty: the evaluated model's own
  MemoryReadout memory = MemoryReadout::Normal;
  std::filesystem::path provenance_folder;  // where NAME.clip.json (gesture provenance) lives;
                                            // empty: the dataset manifest's source folder
  std::string device = "cpu";               // evaluate_model_file: compute_device.h
  // A gesture-memory model's tracks for the dataset's segments (a training run passes its own,
  // built from its training entries); null: built from the model file's entries.
  const DatasetGestureMemory* gesture_memory = nullptr;
};

struct EvaluationReport {
  DiversityReport generated;     // generated against ground truth
  DiversityReport ground_truth;  // ground truth against itself
  std::optional<double> fgd;     // nullopt with fewer than 2 segments
  double joint_mae = 0;
  double l1 = 0;
  std::optional<double> jitter_ratio;               // nullopt when the ground truth has no reversal
  std::optional<SemanticErrorReport> semantic;      // nullopt without gesture provenance
  MotionComparison motion;                          // generated segments against the ground truth's
  MemoryReadout memory = MemoryReadout::Normal;
  int64_t segments = 0;
  double seconds = 0;
};

// {"segments", "seconds", "segments_per_s", "generated": {e_syn, e_absdiv, e_div},
//  "ground_truth": {…}, "fgd", "joint_mae", "l1", "jitter_ratio", "memory",
//  "semantic": {error_deg, mean_pose_error_deg, ratio, windows, frames, classes} (when known),
//  "motion": {generated, reference, ratios, pose_frechet_distance}}
nlohmann::json to_json(const EvaluationReport& report);

// Loads the model file (and the feature model) and evaluates it. Throws InputError for a
// missing/bad model and for splits that hold no segment.
EvaluationReport evaluate_model_file(const std::filesystem::path& model, const Dataset& data,
                                     const std::filesystem::path& data_folder, const EvaluationOptions& options);

}  // namespace gesturegen
