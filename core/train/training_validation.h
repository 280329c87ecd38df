#pragma once
// What a training run measures at the end of every epoch on its validation split (the train split
// when there is none), for the log's "validation" line and TrainResult.
#include <nlohmann/json.hpp>

#include "core/data/dataset.h"
#include "core/model/gesture_network.h"
#include "core/train/evaluation.h"

namespace gesturegen {

// L1 of always answering the mean pose: the number every validation L1 is read against.
double mean_pose_l1_on(const Dataset& data, Split split);

// The pose autoencoder's reconstruction L1; adds it to `line` as "pose_ae_l1".
double validate_pose_autoencoder(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size,
                                 nlohmann::json& line);

// One evaluation pass (evaluation_network.h) gives the generator's L1 and the paper's numbers,
// so a run shows diversity and sync as it trains; adds l1, fgd, joint_mae, e_syn, e_absdiv, e_div
// and, when measured, jitter_ratio and semantic to `line`. Returns the L1.
// gesture_memory: the run's own (EvaluationOptions::gesture_memory).
double validate_generator(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size,
                          nlohmann::json& line, const DatasetGestureMemory* gesture_memory = nullptr);

// The epoch's summary of the dictionary's reads and writes (the validation line's "retrieval").
nlohmann::json retrieval_json(const RetrievalStats& r, DictionaryNetworkImpl& dictionary);

}  // namespace gesturegen
