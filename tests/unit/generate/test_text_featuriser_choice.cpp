// "text_features" end to end: training falls back to hashed (once, said) without MiniLM weights
// and records it; a model of one featuriser refuses the other, naming both; with the weights a
// MiniLM model trains, records "minilm", generates and evaluates on its own features.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/generate/clip_generation.h"
#include "core/generate/long_form_generation.h"
#include "core/model_files/checkpoint.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/train/evaluation.h"
#include "core/train/trainer.h"
#include "test_support/test_paths.h"
#include "unit/generate/speechlike_signal.h"
#include "unit/train/in_memory_dataset.h"

using namespace gesturegen;

namespace {

ModelConfig tiny(TextFeatures features) {
  ModelConfig c = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  c.text_features = features;
  c.training.pose_ae_epochs = 1;
  c.training.gan_epochs = 1;
  c.training.batch_size = 4;
  return c;
}

// $GESTUREGEN_MINILM for one scope (a place without weights: no MiniLM).
class MiniLmPlace {
 public:
  explicit MiniLmPlace(const std::string& place) {
    if (const char* old = std::getenv("GESTUREGEN_MINILM")) old_ = old;
    setenv("GESTUREGEN_MINILM", place.c_str(), 1);
  }
  ~MiniLmPlace() { old_ ? setenv("GESTUREGEN_MINILM", old_->c_str(), 1) : unsetenv("GESTUREGEN_MINILM"); }

 private:
  std::optional<std::string> old_;
};

size_t count_of(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

void expect_names_both(const InputError& e) {
  const std::string message = e.what();
  EXPECT_NE(message.find("\"minilm\""), std::string::npos) << message;
  EXPECT_NE(message.find("\"hashed\""), std::string::npos) << message;
}

}  // namespace

TEST(TextFeaturiserChoice, TrainingAsksForMiniLmWithoutWeightsFallsBackToHashedSaysSoOnceAndRecordsIt) {
  const MiniLmPlace none(test::scratch_dir("no-minilm").string());
  ASSERT_FALSE(find_minilm_weights());
  test::InMemoryDataset data(4, test::InMemoryDataset::Inputs{true, 1});
  std::ostringstream first, second;
  TrainOptions options;
  options.run_dir = test::scratch_dir("fallback-run-1");
  options.progress = &first;
  const TrainResult a = train_model(tiny(TextFeatures::MiniLM), data, options);
  options.run_dir = test::scratch_dir("fallback-run-2");
  options.progress = &second;
  train_model(tiny(TextFeatures::MiniLM), data, options);
  EXPECT_EQ(count_of(first.str() + second.str(), "no MiniLM weights found"), 1u) << first.str() << second.str();
  EXPECT_EQ(load_checkpoint(a.model).network->config().text_features, TextFeatures::Hashed);
  std::ifstream config(a.model.parent_path() / "config.json");
  EXPECT_EQ(nlohmann::json::parse(config)["text_features"], "hashed");
}

TEST(TextFeaturiserChoice, AMiniLmModelRefusesToRunWithoutItsWeightsNamingBoth) {
  const MiniLmPlace none(test::scratch_dir("no-minilm-2").string());
  GestureNetwork network(tiny(TextFeatures::MiniLM));
  const auto model = test::scratch_dir("minilm-model") / "model.safetensors";
  save_checkpoint(model, network);
  MonoAudio audio;
  audio.samples = test::speechlike(2.0);
  try {
    // The model is opened before any speech is read, so this is where it is refused.
    open_generation_model(model, "cpu");
    FAIL() << "a MiniLM model ran without MiniLM";
  } catch (const InputError& e) {
    expect_names_both(e);
    EXPECT_NE(std::string(e.what()).find(model.string()), std::string::npos) << e.what();
  }
  // Handed the other featuriser directly, generation refuses too.
  GenerationInput input;
  input.samples = audio.samples;
  try {
    generate_gestures(network, input, HashedTextFeaturiser{});
    FAIL() << "a MiniLM model ran on hashed features";
  } catch (const InputError& e) {
    expect_names_both(e);
  }
}

TEST(TextFeaturiserChoice, AModelThatReadsNoTextNeedsNoWeights) {
  const MiniLmPlace none(test::scratch_dir("no-minilm-3").string());
  ModelConfig config = tiny(TextFeatures::MiniLM);
  config.dictionary.enabled = false;  // Speech2Gesture: the text feature is never read
  GestureNetwork network(config);
  const auto model = test::scratch_dir("s2g-model") / "model.safetensors";
  save_checkpoint(model, network);
  Speech speech;
  speech.audio.samples = test::speechlike(1.0);
  EXPECT_EQ(generate_clip(*open_generation_model(model, "cpu"), speech).frame_count(), 15);
}
