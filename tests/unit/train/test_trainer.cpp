// Training: the tiny model learns a handful of segments far better than the mean pose; a
// stopped-and-resumed run ends with the same weights as an uninterrupted one; the log and the
// checkpoint files are there.
#include <gtest/gtest.h>

#include <fstream>
#include <numeric>
#include <set>

#include "core/common/input_error.h"
#include "core/model_files/checkpoint.h"
#include "core/model_files/safetensors.h"
#include "core/runtime/runtime_model.h"
#include "core/train/inference_tables.h"
#include "core/train/segment_batch.h"
#include "core/train/trainer.h"
#include "test_support/test_paths.h"
#include "unit/train/in_memory_dataset.h"
#include "unit/train/generator_l1.h"
#include "unit/train/resume_check.h"

using namespace gesturegen;

namespace {
ModelConfig tiny(int ae_epochs, int gan_epochs) {
  ModelConfig c = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  c.training.pose_ae_epochs = ae_epochs;
  c.training.gan_epochs = gan_epochs;
  c.training.batch_size = 4;
  c.training.adversarial_start_epoch = 2;
  return c;
}
}  // namespace

TEST(Trainer, TinyModelOverfitsAHandfulOfSegments) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  ModelConfig c = tiny(60, 200);
  // One batch = the whole set, so BatchNorm's running statistics (used in eval) are the
  // statistics the model trained with.
  c.training.batch_size = 8;
  c.training.adversarial_start_epoch = 150;
  TrainOptions options;
  options.run_dir = test::scratch_dir("trainer_overfit");
  const TrainResult result = train_model(c, data, options);
  ASSERT_FALSE(result.stopped_early);
  // Validation here is the val split: same generator, unseen segments; training L1 on the
  // train split itself must be far lower still.
  LoadedCheckpoint loaded = load_checkpoint(result.model);
  const double train_l1 = test::generator_l1(loaded.network, data, Split::Train);
  double mean_pose_l1_train = 0;  // the mean pose is zero in the model's mean-subtracted space
  {
    std::vector<int64_t> all(8);
    std::iota(all.begin(), all.end(), 0);
    mean_pose_l1_train = make_segment_batch(data, Split::Train, all, 4).poses.abs().mean().item<double>();
  }
  std::cout << "train L1 " << train_l1 << ", val L1 " << result.validation_l1 << ", mean-pose L1 "
            << result.mean_pose_l1 << " (train " << mean_pose_l1_train << "), " << result.segments_trained / result.seconds << " segments/s\n";
  EXPECT_LT(train_l1, mean_pose_l1_train / 4);
  EXPECT_LT(result.validation_l1, result.mean_pose_l1);
  // Every batch wrote a log line with its losses.
  std::ifstream log(options.run_dir / "log.jsonl");
  int lines = 0, gan_lines = 0;
  for (std::string line; std::getline(log, line); ++lines) {
    auto j = nlohmann::json::parse(line);
    if (j.value("stage", "") == "gan" && !j.contains("event")) {
      ++gan_lines;
      EXPECT_TRUE(j.contains("triplet"));
    }
  }
  EXPECT_EQ(gan_lines, 200);
  EXPECT_TRUE(std::filesystem::exists(options.run_dir / "checkpoint.safetensors"));
}

TEST(Trainer, ResumeContinuesExactlyLikeAnUninterruptedRun) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  ModelConfig c = tiny(3, 4);
  // Stops mid GAN epoch 2 (3 AE epochs × 2 batches, then 3).
  test::expect_resume_matches_uninterrupted(c, data, "trainer_resume", 9);
}

TEST(Trainer, ResumeWithoutACheckpointIsRefused) {
  test::InMemoryDataset data(4);
  TrainOptions options;
  options.run_dir = test::scratch_dir("trainer_no_checkpoint");
  options.resume = true;
  try {
    train_model(tiny(1, 1), data, options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("checkpoint.safetensors"), std::string::npos);
  }
}

namespace {
// The in-memory set with one non-finite pose value in every train segment.
class PoisonedDataset : public test::InMemoryDataset {
 public:
  PoisonedDataset() : InMemoryDataset(4) {
    for (int64_t i = 0; i < size(Split::Train); ++i) {
      const SegmentView view = InMemoryDataset::segment(Split::Train, i);
      poisoned_.emplace_back(view.poses, view.poses + kSegmentFrames * ted10::kPoseDims);
      poisoned_.back()[5] = std::numeric_limits<float>::quiet_NaN();
    }
  }
  SegmentView segment(Split split, int64_t index) const override {
    SegmentView view = InMemoryDataset::segment(split, index);
    if (split == Split::Train) view.poses = poisoned_.at(index).data();
    return view;
  }
 private:
  std::vector<std::vector<float>> poisoned_;
};
}  // namespace

TEST(Trainer, NonFiniteLossStopsWithAMessageNamingWhere) {
  PoisonedDataset data;
  TrainOptions options;
  options.run_dir = test::scratch_dir("trainer_nan");
  try {
    train_model(tiny(1, 1), data, options);
    FAIL() << "expected the NaN to stop training";
  } catch (const std::runtime_error& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("training stopped: the pose autoencoder loss became nan at pose-ae epoch 0 batch 0"),
              std::string::npos) << message;
  }
  EXPECT_FALSE(std::filesystem::exists(options.run_dir / "model.safetensors"));
}

namespace {
std::vector<nlohmann::json> validation_lines(const std::filesystem::path& run) {
  std::ifstream log(run / "log.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(log, line);) {
    auto j = nlohmann::json::parse(line);
    if (j.value("event", "") == "validation" && j.value("stage", "") == "gan") lines.push_back(j);
  }
  return lines;
}
}  // namespace

TEST(Trainer, SizingRecordsTheTrainingWordsOnlyWhenWordRetrievalIsOn) {
  const test::InMemoryDataset data(12, test::InMemoryDataset::Inputs{true, 1});
  ModelConfig config = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  config.generator.word_feature_dims = 8;
  EXPECT_TRUE(sized_for(config, data).generator.word_vocabulary.empty());
  config.generator.word_retrieval_similarity = 0.5;
  // The words the training split says, found here by reading it directly.
  std::set<std::string> said;
  for (int64_t i = 0; i < data.size(Split::Train); ++i)
    for (int t = 0; t < kSegmentFrames; ++t)
      if (const int32_t id = data.segment(Split::Train, i).word_ids[t]; id > 0) said.insert(data.vocabulary().at(size_t(id)));
  ASSERT_FALSE(said.empty());
  const std::vector<std::string> recorded = sized_for(config, data).generator.word_vocabulary;
  EXPECT_EQ(std::set<std::string>(recorded.begin(), recorded.end()), said);
  EXPECT_EQ(recorded.size(), said.size());
  // A vocabulary the config already holds (a model's own) is kept.
  config.generator.word_vocabulary = {"loud"};
  EXPECT_EQ(sized_for(config, data).generator.word_vocabulary, std::vector<std::string>{"loud"});
}

TEST(Trainer, StaticMemorySizedFromTheDataHoldsEveryPairAndNoReadSeesItsOwnClip) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  ModelConfig c = tiny(1, 3);
  c.dictionary.memory_size = kMemorySizedFromDataset;
  c.dictionary.delta = 0.0;
  TrainOptions options;
  options.run_dir = test::scratch_dir("trainer_static_memory");
  const TrainResult result = train_model(c, data, options);
  // The size is recorded, so the model file loads with an 8-slot memory.
  const auto config = read_model_config(options.run_dir / "config.json");
  EXPECT_EQ(config.dictionary.memory_size, 8);
  LoadedCheckpoint loaded = load_checkpoint(result.model);
  EXPECT_EQ(loaded.network->dictionary()->keys().size(0), 8);
  EXPECT_EQ(loaded.network->dictionary()->written_slots(), 8);
  auto segments = std::get<0>(torch::sort(loaded.network->dictionary()->slot_segment()));
  EXPECT_TRUE(torch::equal(segments, torch::arange(8, torch::kInt64))) << "every training pair has its slot";
  const auto lines = validation_lines(options.run_dir);
  ASSERT_EQ(lines.size(), 3u);
  for (size_t e = 0; e < lines.size(); ++e) {
    const auto& r = lines[e]["retrieval"];
    EXPECT_EQ(r["answered_own_clip"].get<double>(), 0.0) << "epoch " << e;
    EXPECT_EQ(r["lookups"].get<int64_t>(), 8);
    EXPECT_EQ(r["written_slots"].get<int64_t>(), 8);
    if (e == 0) {
      EXPECT_EQ(r["new_slots"].get<double>(), 1.0);   // the first epoch writes every pair
      EXPECT_GT(r["answered_unwritten"].get<double>(), 0.0);
    } else {
      EXPECT_EQ(r["own_refreshes"].get<double>(), 1.0);   // later epochs refresh their own slots
      EXPECT_EQ(r["answered_unwritten"].get<double>(), 0.0);
    }
    EXPECT_TRUE(lines[e].contains("jitter_ratio"));
  }
}

TEST(Trainer, ACopiedPoseAutoencoderTrainsTheGanStageLikeTheRunThatMadeIt) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  const ModelConfig c = tiny(3, 2);
  TrainOptions full;
  full.run_dir = test::scratch_dir("trainer_ae_full");
  const TrainResult made = train_model(c, data, full);
  TrainOptions reuse;
  reuse.run_dir = test::scratch_dir("trainer_ae_reuse");
  reuse.init_pose_autoencoder = made.model;
  const TrainResult reused = train_model(c, data, reuse);
  EXPECT_EQ(reused.segments_trained, made.segments_trained - 3 * 8) << "the pose-ae stage was skipped";
  auto a = load_checkpoint(made.model).network;
  auto b = load_checkpoint(reused.model).network;
  test::expect_same_tensors(a, b);
}

namespace {
// The model file of a run with the given GAN epochs and averaging window (pose AE from `ae_run`'s
// model, so every run trains the same GAN epochs 1, 2, … bit for bit).
GestureNetwork gan_run(int gan_epochs, int average_last_epochs, const std::filesystem::path& ae_model,
                       const std::string& name, const Dataset& data) {
  ModelConfig c = tiny(2, gan_epochs);
  c.training.average_last_epochs = average_last_epochs;
  TrainOptions options;
  options.run_dir = test::scratch_dir(name);
  options.init_pose_autoencoder = ae_model;
  return load_checkpoint(train_model(c, data, options).model).network;
}
}  // namespace

TEST(Trainer, AveragedWeightsAreTheMeanOfTheLastEpochsWithEachSlotAveragedWhileOneSegmentHoldsIt) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  TrainOptions ae;
  ae.run_dir = test::scratch_dir("trainer_average_ae");
  const auto ae_model = train_model(tiny(2, 1), data, ae).model;
  auto epoch2 = gan_run(2, 0, ae_model, "trainer_average_e2", data);
  auto epoch3 = gan_run(3, 0, ae_model, "trainer_average_e3", data);
  auto averaged = gan_run(3, 2, ae_model, "trainer_average_avg", data);

  auto p2 = epoch2->named_parameters(), p3 = epoch3->named_parameters();
  int64_t compared = 0;
  for (const auto& item : averaged->named_parameters()) {
    const auto mean = (p2[item.key()].to(torch::kFloat64) + p3[item.key()].to(torch::kFloat64)) / 2;
    EXPECT_TRUE(torch::allclose(item.value().to(torch::kFloat64), mean, 1e-6, 1e-7)) << item.key();
    compared += !torch::equal(p2[item.key()], p3[item.key()]);
  }
  EXPECT_GT(compared, 10) << "epochs 2 and 3 should differ, or the mean tells nothing";
  auto b2 = epoch2->named_buffers(), b3 = epoch3->named_buffers();
  for (const auto& item : averaged->named_buffers()) {
    const std::string& name = item.key();
    if (!item.value().is_floating_point()) {
      EXPECT_TRUE(torch::equal(item.value(), b3[name])) << name << " is the last epoch's";
    } else if (name != "dictionary.keys" && name != "dictionary.values") {
      const auto mean = (b2[name].to(torch::kFloat64) + b3[name].to(torch::kFloat64)) / 2;
      EXPECT_TRUE(torch::allclose(item.value().to(torch::kFloat64), mean, 1e-6, 1e-7)) << name;
    }
  }
  // The memory: a slot held by one segment in both epochs gets the mean (keys normalised again);
  // a slot another segment took over in epoch 3 keeps epoch 3's entry.
  const auto same = b2["dictionary.slot_segment"].eq(b3["dictionary.slot_segment"]);
  const auto written = b3["dictionary.slot_segment"].ge(0);
  ASSERT_GT(same.logical_and(written).sum().item<int64_t>(), 0);
  for (const char* name : {"dictionary.keys", "dictionary.values"}) {
    auto mean = (b2[name].to(torch::kFloat64) + b3[name].to(torch::kFloat64)) / 2;
    if (std::string(name) == "dictionary.keys") mean = torch::nn::functional::normalize(mean, torch::nn::functional::NormalizeFuncOptions().dim(1));
    const auto expected = torch::where(same.unsqueeze(1), mean, b3[name].to(torch::kFloat64));
    EXPECT_TRUE(torch::allclose(averaged->named_buffers()[name].to(torch::kFloat64), expected, 1e-5, 1e-6)) << name;
  }
}

TEST(Trainer, AResumedRunAveragesLikeAnUninterruptedOne) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  ModelConfig c = tiny(3, 4);
  c.training.average_last_epochs = 2;
  // 3 AE epochs and 3 GAN epochs of 2 batches, then one batch into GAN epoch 4: the checkpoint
  // holds the sums of one averaged epoch.
  test::expect_resume_matches_uninterrupted(c, data, "trainer_average_resume", 13);
}

TEST(Trainer, ACheckpointMissingOneOfItsAverageSumsIsRefused) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8);
  ModelConfig c = tiny(1, 3);
  c.training.average_last_epochs = 2;
  TrainOptions options;
  options.run_dir = test::scratch_dir("trainer_average_damaged");
  int batches = 0;
  options.should_stop = [&] { return ++batches == 7; };  // in GAN epoch 3, one epoch averaged
  ASSERT_TRUE(train_model(c, data, options).stopped_early);
  const auto checkpoint = options.run_dir / "checkpoint.safetensors";
  SafetensorsFile file = read_safetensors(checkpoint);
  const auto sum = file.tensors.lower_bound("training.average.sum.");
  ASSERT_TRUE(sum != file.tensors.end() && sum->first.rfind("training.average.sum.", 0) == 0);
  file.tensors.erase(sum);
  write_safetensors(checkpoint, file);
  options.should_stop = nullptr;
  options.resume = true;
  try {
    train_model(c, data, options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("checkpoint.safetensors"), std::string::npos) << message;
    EXPECT_NE(message.find("training.average."), std::string::npos) << message;
  }
}

namespace {
// A one-epoch tiny model with per-frame word features and word retrieval, trained on the loudness
// words ("soft", "loud") with the hashed featuriser, in RUN = scratch folder `name`.
TrainResult train_with_word_retrieval(const std::string& name) {
  torch::set_num_threads(1);
  const test::InMemoryDataset data(8, test::InMemoryDataset::Inputs{true, 1});
  ModelConfig c = tiny(1, 1);
  c.generator.word_feature_dims = 8;
  c.generator.word_retrieval_similarity = 0.5;
  EXPECT_EQ(c.text_features, TextFeatures::Hashed);
  TrainOptions options;
  options.run_dir = test::scratch_dir(name);
  return train_model(c, data, options);
}
}  // namespace

TEST(Trainer, TheModelFileRecordsTheWordVocabularysFeaturesForGeneration) {
  // Generation retrieves a word outside the vocabulary by comparing it with every vocabulary
  // word's feature; the trainer records those features in model.safetensors
  // (inference.word_vocabulary_features), so generation does not featurise the vocabulary.
  const TrainResult result = train_with_word_retrieval("trainer_inference_tables");

  const auto model = runtime::RuntimeModel::read(result.model);
  const WordRetrieval& retrieval = model->word_retrieval();
  ASSERT_EQ(std::set<std::string>(retrieval.vocabulary.begin(), retrieval.vocabulary.end()),
            (std::set<std::string>{"loud", "soft"}));
  ASSERT_TRUE(retrieval.vocabulary_features);
  ASSERT_EQ(retrieval.vocabulary_features->size(), 2u);
  const HashedTextFeaturiser hashed;
  for (size_t w = 0; w < 2; ++w)
    EXPECT_EQ((*retrieval.vocabulary_features)[w], hashed.featurise({retrieval.vocabulary[w]})) << retrieval.vocabulary[w];
  // libtorch's loader keeps the table aside (the network holds no such tensor), and the resume
  // checkpoint, which generation never reads, does not carry it.
  const LoadedCheckpoint loaded = load_checkpoint(result.model);
  EXPECT_EQ(loaded.extras.inference_tensors.count("inference.word_vocabulary_features"), 1u);
  EXPECT_EQ(read_safetensors(result.model.parent_path() / "checkpoint.safetensors").tensors.count("inference.word_vocabulary_features"), 0u);
  // Without word retrieval there is nothing to record.
  ModelConfig config = loaded.network->config();
  config.generator.word_retrieval_similarity = 0;
  EXPECT_TRUE(inference_tables(config).empty());
}

TEST(Trainer, AModelFileWhoseVocabularyTableHasTheWrongShapeIsRefusedByName) {
  const TrainResult result = train_with_word_retrieval("trainer_inference_tables_shape");
  SafetensorsFile file = read_safetensors(result.model);
  file.tensors["inference.word_vocabulary_features"] = torch::zeros({3, kTextFeatureDims});
  const auto bad = result.model.parent_path() / "bad.safetensors";
  write_safetensors(bad, file);
  try {
    runtime::RuntimeModel::read(bad);
    FAIL() << "a 3-row table for a 2-word vocabulary was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("inference.word_vocabulary_features"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[3, 384]"), std::string::npos) << e.what();
  }
}
