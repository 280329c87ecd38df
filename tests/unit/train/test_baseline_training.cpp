// The baseline families through the one trainer and checkpoint: each lowers its own loss and
// its L1 on a handful of segments; save → load gives identical outputs; a checkpoint of another
// family is refused; a stopped-and-resumed Trimodal run (dropout, speaker sampling,
// discriminator) ends exactly like an uninterrupted one; the pose autoencoder comes out the
// same for every family; a dataset with more speakers than Trimodal knows is refused.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/input_error.h"
#include "core/model_files/checkpoint.h"
#include "core/train/segment_batch.h"
#include "core/train/trainer.h"
#include "test_support/baseline_configs.h"
#include "test_support/model_inputs.h"
#include "test_support/test_paths.h"
#include "unit/train/in_memory_dataset.h"
#include "unit/train/generator_l1.h"
#include "unit/train/resume_check.h"

using namespace gesturegen;

namespace {

const test::InMemoryDataset::Inputs kFullInputs{true, 2};

std::vector<nlohmann::json> batch_lines(const std::filesystem::path& run_dir) {
  std::ifstream log(run_dir / "log.jsonl");
  std::vector<nlohmann::json> lines;
  for (std::string line; std::getline(log, line);) {
    auto j = nlohmann::json::parse(line);
    if (j.value("stage", "") == "gan" && !j.contains("event")) lines.push_back(j);
  }
  return lines;
}

}  // namespace

TEST(BaselineTraining, EveryFamilyLowersItsLossAndItsL1) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8, kFullInputs);
  const std::map<ModelFamily, std::vector<std::string>> terms = {
      {ModelFamily::Seq2Seq, {"mse", "continuity", "variance"}},
      {ModelFamily::JointEmbedding, {"l1_speech", "l1_pose", "embedding_distance"}},
      {ModelFamily::Trimodal, {"huber", "kl", "adv_g", "loss_d"}}};
  for (ModelFamily family : test::kBaselineFamilies) {
    ModelConfig c = test::tiny_baseline(family);
    c.training.pose_ae_epochs = 1;
    c.training.gan_epochs = 40;
    c.training.batch_size = 8;  // one batch = the set, so eval-mode BatchNorm sees training statistics
    c.training.adversarial_start_epoch = 30;
    c.training.no_seed_probability = 0;
    TrainOptions options;
    options.run_dir = test::scratch_dir("baseline_training_" + to_string(family));
    GestureNetwork untrained(c);
    const double before = test::generator_l1(untrained, data, Split::Train);
    const TrainResult result = train_model(c, data, options);
    ASSERT_FALSE(result.stopped_early);
    LoadedCheckpoint loaded = load_checkpoint(result.model);
    EXPECT_EQ(loaded.network->config().family, family);
    const double after = test::generator_l1(loaded.network, data, Split::Train);
    const auto lines = batch_lines(options.run_dir);
    ASSERT_EQ(lines.size(), 40u);
    std::cout << to_string(family) << ": train L1 " << before << " → " << after << ", loss_g " << lines.front()["loss_g"]
              << " → " << lines[29]["loss_g"] << " (before the adversarial term)\n";
    EXPECT_LT(after, 0.6 * before) << to_string(family);
    EXPECT_LT(lines[29]["loss_g"].get<double>(), 0.5 * lines.front()["loss_g"].get<double>()) << to_string(family);
    // Each batch line names every term of the family's loss (the adversarial ones once they start).
    for (const auto& name : terms.at(family)) {
      EXPECT_TRUE(lines.back().contains(name)) << to_string(family) << " " << name;
      if (name != "adv_g" && name != "loss_d") EXPECT_TRUE(lines.front().contains(name)) << name;
    }
    EXPECT_FALSE(lines.front().contains("adv_g"));
    EXPECT_TRUE(lines.back().contains("l1"));
  }
}

TEST(BaselineTraining, SaveThenLoadGivesIdenticalOutputsForEveryFamily) {
  for (ModelFamily family : test::kBaselineFamilies) {
    GestureNetwork net(test::tiny_baseline(family));
    {
      // Non-initial BatchNorm statistics and speaker counts, so buffers are checked too.
      torch::NoGradGuard no_grad;
      for (auto& item : net->named_buffers())
        if (item.value().is_floating_point()) item.value().add_(0.25);
    }
    net->eval();
    torch::manual_seed(5);
    SegmentInputs in = test::segment_inputs(2, torch::rand({2, 128, 70}) * -80, torch::randn({2, 384}), torch::randn({2, 4, 27}));
    in.word_tokens = torch::randint(0, 100, {2, 34}, torch::kInt64);
    in.audio = torch::randn({2, int64_t(kSegmentAudioSamples)}) * 0.1;
    in.speaker = torch::tensor({1, -1}, torch::kInt64);
    const auto before = net->generate(in).poses;
    const auto path = test::scratch_dir("baseline_checkpoint") / (to_string(family) + ".safetensors");
    save_checkpoint(path, net);
    auto loaded = load_checkpoint(path).network;
    EXPECT_EQ(loaded->config().family, family);
    loaded->eval();
    EXPECT_TRUE(torch::equal(loaded->generate(in).poses, before)) << to_string(family);
    test::expect_same_tensors(net, loaded);
  }
}

TEST(BaselineTraining, CheckpointOfAnotherFamilyIsRefused) {
  GestureNetwork seq2seq(test::tiny_baseline(ModelFamily::Seq2Seq));
  const auto path = test::scratch_dir("baseline_family_mismatch") / "m.safetensors";
  save_checkpoint(path, seq2seq);
  for (const ModelConfig& other : {test::tiny_baseline(ModelFamily::Trimodal), test::config_file("tiny")}) {
    GestureNetwork different(other);
    try {
      load_checkpoint_into(path, different);
      FAIL() << "expected the family mismatch to be refused";
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find("__metadata__.model_config: describes another architecture (tiny-seq2seq)"),
                std::string::npos) << error.what();
    }
  }
}

TEST(BaselineTraining, TrimodalResumeContinuesExactlyLikeAnUninterruptedRun) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8, kFullInputs);
  ModelConfig c = test::tiny_baseline(ModelFamily::Trimodal);
  c.training.pose_ae_epochs = 1;
  c.training.gan_epochs = 4;
  c.training.batch_size = 4;
  c.training.adversarial_start_epoch = 1;
  // Stops after 2 AE batches, then GAN epoch 1 batch 0.
  test::expect_resume_matches_uninterrupted(c, data, "baseline_resume", 5);
}

TEST(BaselineTraining, EveryFamilyTrainsTheSamePoseAutoencoder) {
  torch::set_num_threads(1);
  test::InMemoryDataset data(8, kFullInputs);
  std::vector<GestureNetwork> trained;
  for (ModelConfig c : {test::config_file("tiny"), test::tiny_baseline(ModelFamily::Seq2Seq),
                        test::tiny_baseline(ModelFamily::Trimodal)}) {
    c.training.pose_ae_epochs = 2;
    c.training.batch_size = 4;
    TrainOptions options;
    options.run_dir = test::scratch_dir("baseline_same_ae_" + c.name);
    options.stage = TrainingStage::PoseAutoencoder;
    train_model(c, data, options);
    trained.push_back(load_checkpoint(options.run_dir / "checkpoint.safetensors").network);
  }
  for (size_t i = 1; i < trained.size(); ++i) {
    auto other = trained[i]->pose_autoencoder()->named_parameters();
    for (const auto& item : trained[0]->pose_autoencoder()->named_parameters())
      EXPECT_TRUE(torch::equal(item.value(), other[item.key()])) << trained[i]->config().name << " " << item.key();
  }
}

TEST(BaselineTraining, TrimodalRefusesADatasetWithMoreSpeakersThanItsEmbedding) {
  test::InMemoryDataset data(6, test::InMemoryDataset::Inputs{true, 6});
  ModelConfig c = test::tiny_baseline(ModelFamily::Trimodal);  // speaker_count 4
  TrainOptions options;
  options.run_dir = test::scratch_dir("baseline_speakers");
  try {
    train_model(c, data, options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("dataset: speaker_count: is 6 but the config's baseline.speaker_count is 4"),
              std::string::npos) << error.what();
  }
  EXPECT_FALSE(std::filesystem::exists(options.run_dir / "checkpoint.safetensors"));
  // The same data trains the families without a speaker embedding.
  ModelConfig s = test::tiny_baseline(ModelFamily::Seq2Seq);
  s.training.pose_ae_epochs = 0;
  s.training.gan_epochs = 1;
  options.run_dir = test::scratch_dir("baseline_speakers_seq2seq");
  EXPECT_FALSE(train_model(s, data, options).stopped_early);
}

TEST(BaselineTraining, TrimodalRefusesSegmentsOfAnotherAudioLength) {
  test::InMemoryDataset data(4);  // 4 audio samples per segment
  TrainOptions options;
  options.run_dir = test::scratch_dir("baseline_audio_length");
  try {
    train_model(test::tiny_baseline(ModelFamily::Trimodal), data, options);
    FAIL() << "expected InputError";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("dataset: audio_samples: is 4 per segment"), std::string::npos) << error.what();
  }
}
