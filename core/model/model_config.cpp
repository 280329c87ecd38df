#include "core/model/model_config.h"

#include <set>

#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"

namespace gesturegen {

namespace {

// Reads fields of one JSON object, refusing unknown keys and wrong types with the field path.
class ObjectReader {
 public:
  ObjectReader(const nlohmann::json& object, std::string source, std::string path)
      : object_(object), source_(std::move(source)), path_(std::move(path)) {
    if (!object_.is_object()) throw InputError(source_, path_.empty() ? "(document)" : path_, "must be a JSON object");
  }
  ~ObjectReader() noexcept(false) {
    if (std::uncaught_exceptions() > 0) return;
    for (const auto& [key, value] : object_.items())
      if (!known_.count(key)) throw InputError(source_, field(key), "is not a known setting");
  }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const std::string& source() const { return source_; }
  // A key checked elsewhere (format and version: check_format).
  void checked_elsewhere(const std::string& key) { known_.insert(key); }

  template <typename T>
  void number(const std::string& key, T& target, double minimum, double maximum) {
    known_.insert(key);
    if (!object_.contains(key)) return;
    const auto& value = object_.at(key);
    if (!value.is_number()) throw InputError(source_, field(key), "must be a number");
    const double v = value.get<double>();
    if (std::is_integral_v<T> && !value.is_number_integer() && !value.is_number_unsigned())
      throw InputError(source_, field(key), "must be a whole number");
    if (!(v >= minimum && v <= maximum))
      throw InputError(source_, field(key), "must lie in [" + std::to_string(minimum) + ", " +
                                                std::to_string(maximum) + "], got " + value.dump());
    target = value.get<T>();
  }
  void boolean(const std::string& key, bool& target) {
    known_.insert(key);
    if (!object_.contains(key)) return;
    if (!object_.at(key).is_boolean()) throw InputError(source_, field(key), "must be true or false");
    target = object_.at(key).get<bool>();
  }
  void text(const std::string& key, std::string& target) {
    known_.insert(key);
    if (!object_.contains(key)) return;
    if (!object_.at(key).is_string()) throw InputError(source_, field(key), "must be a string");
    target = object_.at(key).get<std::string>();
  }
  void channel_list(const std::string& key, std::vector<int64_t>& target) {
    known_.insert(key);
    if (!object_.contains(key)) return;
    const auto& value = object_.at(key);
    if (!value.is_array() || value.empty() || value.size() > 6)
      throw InputError(source_, field(key), "must be a list of 1 to 6 channel counts");
    target.clear();
    for (const auto& c : value) {
      if (!c.is_number_integer() || c.get<int64_t>() < 1 || c.get<int64_t>() > 4096)
        throw InputError(source_, field(key), "channel counts must be whole numbers in [1, 4096]");
      target.push_back(c.get<int64_t>());
    }
  }
  // A list of words (strings, none empty), at most kMaxVocabularyWords of them.
  void word_list(const std::string& key, std::vector<std::string>& target) {
    constexpr size_t kMaxVocabularyWords = 1000000;
    known_.insert(key);
    if (!object_.contains(key)) return;
    const auto& value = object_.at(key);
    if (!value.is_array() || value.size() > kMaxVocabularyWords)
      throw InputError(source_, field(key), "must be a list of at most " + std::to_string(kMaxVocabularyWords) + " words");
    target.clear();
    for (const auto& word : value) {
      if (!word.is_string() || word.get<std::string>().empty())
        throw InputError(source_, field(key), "must hold non-empty strings only, got " + word.dump());
      target.push_back(word.get<std::string>());
    }
  }
  // A slot count, or "dataset" (kMemorySizedFromDataset: one slot per training segment).
  void memory_size(const std::string& key, int64_t& target) {
    if (object_.contains(key) && object_.at(key).is_string()) {
      known_.insert(key);
      if (object_.at(key).get<std::string>() != "dataset")
        throw InputError(source_, field(key), "must be a number of slots or \"dataset\", got " + object_.at(key).dump());
      target = kMemorySizedFromDataset;
      return;
    }
    number(key, target, 1, 1e8);
  }
  // Calls read(ObjectReader&) on the sub-object when present.
  template <typename F>
  void object(const std::string& key, F&& read) {
    known_.insert(key);
    if (!object_.contains(key)) return;
    ObjectReader sub(object_.at(key), source_, field(key));
    read(sub);
  }
  template <typename E>
  void choice(const std::string& key, E& target, const std::vector<std::pair<std::string, E>>& options) {
    known_.insert(key);
    if (!object_.contains(key)) return;
    const auto& value = object_.at(key);
    std::string allowed;
    for (const auto& [name, e] : options) {
      if (value.is_string() && value.get<std::string>() == name) { target = e; return; }
      allowed += (allowed.empty() ? "" : ", ") + name;
    }
    throw InputError(source_, field(key), "must be one of " + allowed + ", got " + value.dump());
  }

 private:
  const nlohmann::json& object_;
  std::string source_, path_;
  std::set<std::string> known_;
};

const std::vector<std::pair<std::string, AudioBackbone>> kBackbones = {
    {"unet", AudioBackbone::UNet}, {"ast", AudioBackbone::AST}, {"mixed", AudioBackbone::Mixed}};
const std::vector<std::pair<std::string, ModelFamily>> kFamilies = {
    {"memory-gan", ModelFamily::MemoryGan}, {"seq2seq", ModelFamily::Seq2Seq},
    {"joint-embedding", ModelFamily::JointEmbedding}, {"trimodal", ModelFamily::Trimodal}};
const std::vector<std::pair<std::string, DiscriminatorInput>> kDiscriminatorInputs = {
    {"velocity", DiscriminatorInput::Velocity}, {"motion", DiscriminatorInput::Motion}};
const std::vector<std::pair<std::string, TextFeatures>> kTextFeatures = {
    {"hashed", TextFeatures::Hashed}, {"minilm", TextFeatures::MiniLM}};
const std::vector<std::pair<std::string, AdversarialLoss>> kAdversarialLosses = {
    {"log", AdversarialLoss::Log}, {"lsgan", AdversarialLoss::LSGAN}};

void read_unet(ObjectReader& r, UNetConfig& c) {
  r.number("pre_channels", c.pre_channels, 1, 4096);
  r.number("pre_layers", c.pre_layers, 1, 8);
  r.channel_list("channels", c.channels);
}

void read_transformer(ObjectReader& r, TransformerConfig& c) {
  r.number("model_dims", c.model_dims, 1, 4096);
  r.number("layers", c.layers, 1, 48);
  r.number("heads", c.heads, 1, 64);
  r.number("feedforward_dims", c.feedforward_dims, 1, 16384);
  r.number("dropout", c.dropout, 0.0, 0.9);
  if (c.model_dims % c.heads != 0)
    throw InputError(r.source(), r.field("heads"), "must divide model_dims (" + std::to_string(c.model_dims) + ")");
}

void read_baseline(ObjectReader& r, BaselineConfig& c) {
  r.number("hidden", c.hidden, 1, 4096);
  r.number("layers", c.layers, 1, 16);
  r.number("dropout", c.dropout, 0.0, 0.9);
  r.number("word_embedding_dims", c.word_embedding_dims, 1, 4096);
  r.number("embedding_dims", c.embedding_dims, 1, 4096);
  r.number("text_channels", c.text_channels, 1, 4096);
  r.number("text_levels", c.text_levels, 1, 8);
  r.number("text_kernel", c.text_kernel, 1, 15);
  r.number("speaker_count", c.speaker_count, 1, 1e6);
  r.number("speaker_embedding_dims", c.speaker_embedding_dims, 1, 1024);
  r.number("regression_weight", c.regression_weight, 0.0, 1e6);
  r.number("continuity_weight", c.continuity_weight, 0.0, 1e6);
  r.number("variance_weight", c.variance_weight, 0.0, 1e6);
  r.number("embedding_weight", c.embedding_weight, 0.0, 1e6);
  r.number("kl_weight", c.kl_weight, 0.0, 1e6);
  if (c.text_kernel % 2 == 0)
    throw InputError(r.source(), r.field("text_kernel"), "must be odd (the text convolutions keep the 34 frames)");
}

// The sizes (what the architecture is made of) …
nlohmann::json baseline_sizes_json(const BaselineConfig& c) {
  return {{"hidden", c.hidden}, {"layers", c.layers}, {"dropout", c.dropout},
          {"word_embedding_dims", c.word_embedding_dims}, {"embedding_dims", c.embedding_dims},
          {"text_channels", c.text_channels}, {"text_levels", c.text_levels}, {"text_kernel", c.text_kernel},
          {"speaker_count", c.speaker_count}, {"speaker_embedding_dims", c.speaker_embedding_dims}};
}
// … and the loss weights (training only, like the training section: a run may change them).
nlohmann::json baseline_loss_weights_json(const BaselineConfig& c) {
  return {{"regression_weight", c.regression_weight}, {"continuity_weight", c.continuity_weight},
          {"variance_weight", c.variance_weight}, {"embedding_weight", c.embedding_weight},
          {"kl_weight", c.kl_weight}};
}

nlohmann::json unet_json(const UNetConfig& c) {
  return {{"pre_channels", c.pre_channels}, {"pre_layers", c.pre_layers}, {"channels", c.channels}};
}
nlohmann::json transformer_json(const TransformerConfig& c) {
  return {{"model_dims", c.model_dims}, {"layers", c.layers}, {"heads", c.heads},
          {"feedforward_dims", c.feedforward_dims}, {"dropout", c.dropout}};
}

}  // namespace

std::string to_string(AudioBackbone backbone) {
  for (const auto& [name, b] : kBackbones)
    if (b == backbone) return name;
  return "?";
}

std::string to_string(ModelFamily family) {
  for (const auto& [name, f] : kFamilies)
    if (f == family) return name;
  return "?";
}

std::string to_string(TextFeatures features) {
  for (const auto& [name, f] : kTextFeatures)
    if (f == features) return name;
  return "?";
}

bool reads_text_features(const ModelConfig& config) {
  return config.family == ModelFamily::MemoryGan && (config.dictionary.enabled || config.generator.word_feature_dims > 0);
}

ModelConfig parse_model_config(const nlohmann::json& document, const std::string& source) {
  ModelConfig c;
  ObjectReader r(document, source, "");
  // Configs are written by hand: one that leaves out format and version is this build's.
  check_format(JsonFields(document, source, ""), "gesturegen-model-config", 1, {"version", true});
  r.checked_elsewhere("format");
  r.checked_elsewhere("version");
  r.text("name", c.name);
  r.text("description", c.description);
  r.choice("family", c.family, kFamilies);
  r.choice("text_features", c.text_features, kTextFeatures);
  r.object("pose_autoencoder", [&](ObjectReader& s) {
    s.number("latent_dims", c.pose_autoencoder.latent_dims, 1, 1024);
    s.number("hidden", c.pose_autoencoder.hidden, 1, 8192);
  });
  r.object("dictionary", [&](ObjectReader& s) {
    auto& d = c.dictionary;
    s.boolean("enabled", d.enabled);
    s.memory_size("memory_size", d.memory_size);
    s.number("key_dims", d.key_dims, 1, 4096);
    s.number("top_k", d.top_k, 1, 4096);
    s.number("delta", d.delta, 0.0, 1e6);
    s.number("triplet_delta", d.triplet_delta, 0.0, 1e6);
    s.number("temperature", d.temperature, 1e-3, 1e3);
    s.number("triplet_margin", d.triplet_margin, 0.0, 2.0);
    s.number("seed", d.seed, 0, 1.8e19);
    s.number("lookup_chunk", d.lookup_chunk, 1, 1e9);
    if (d.memory_size != kMemorySizedFromDataset && d.top_k > d.memory_size)
      throw InputError(source, s.field("top_k"), "must not exceed memory_size (" + std::to_string(d.memory_size) + ")");
  });
  r.object("generator", [&](ObjectReader& s) {
    auto& g = c.generator;
    s.choice("backbone", g.backbone, kBackbones);
    s.number("audio_feature_dims", g.audio_feature_dims, 1, 4096);
    s.number("seed_frames", g.seed_frames, 1, 16);
    s.number("seed_feature_dims", g.seed_feature_dims, 1, 4096);
    s.number("decoder_channels", g.decoder_channels, 1, 4096);
    s.number("decoder_layers", g.decoder_layers, 1, 16);
    s.boolean("retrieved_motion", g.retrieved_motion);
    s.number("output_smoothing", g.output_smoothing, 0.0, 16.0);
    s.number("word_feature_dims", g.word_feature_dims, 0, 4096);
    s.number("word_retrieval_similarity", g.word_retrieval_similarity, 0.0, 1.0);
    s.word_list("word_vocabulary", g.word_vocabulary);
    s.object("unet", [&](ObjectReader& u) { read_unet(u, g.unet); });
    s.object("ast", [&](ObjectReader& u) { read_transformer(u, g.ast); });
    s.object("mixed_unet", [&](ObjectReader& u) { read_unet(u, g.mixed_unet); });
    s.object("mixed_transformer", [&](ObjectReader& u) { read_transformer(u, g.mixed_transformer); });
    if (g.word_retrieval_similarity > 0 && g.word_feature_dims == 0)
      throw InputError(source, s.field("word_retrieval_similarity"), "needs word_feature_dims > 0 (it acts on the per-frame word features)");
  });
  r.object("discriminator", [&](ObjectReader& s) {
    s.number("channels", c.discriminator.channels, 1, 4096);
    s.choice("input", c.discriminator.input, kDiscriminatorInputs);
  });
  r.object("baseline", [&](ObjectReader& s) { read_baseline(s, c.baseline); });
  r.object("training", [&](ObjectReader& s) {
    auto& t = c.training;
    s.number("batch_size", t.batch_size, 1, 65536);
    s.number("pose_ae_epochs", t.pose_ae_epochs, 0, 1e6);
    s.number("gan_epochs", t.gan_epochs, 0, 1e6);
    s.number("pose_ae_learning_rate", t.pose_ae_learning_rate, 0.0, 1.0);
    s.number("generator_learning_rate", t.generator_learning_rate, 0.0, 1.0);
    s.number("discriminator_learning_rate", t.discriminator_learning_rate, 0.0, 1.0);
    s.number("beta1", t.beta1, 0.0, 0.9999);
    s.number("beta2", t.beta2, 0.0, 0.99999);
    s.number("l1_weight", t.l1_weight, 0.0, 1e6);
    s.number("adversarial_weight", t.adversarial_weight, 0.0, 1e6);
    s.number("velocity_weight", t.velocity_weight, 0.0, 1e6);
    s.number("triplet_weight", t.triplet_weight, 0.0, 1e6);
    s.number("motion_velocity_weight", t.motion_velocity_weight, 0.0, 1e6);
    s.number("motion_acceleration_weight", t.motion_acceleration_weight, 0.0, 1e6);
    s.number("motion_direction_weight", t.motion_direction_weight, 0.0, 1e6);
    s.choice("adversarial_loss", t.adversarial_loss, kAdversarialLosses);
    s.number("adversarial_start_epoch", t.adversarial_start_epoch, 0, 1e6);
    s.number("no_seed_probability", t.no_seed_probability, 0.0, 1.0);
    s.number("word_audio_swap", t.word_audio_swap, 0.0, 1.0);
    s.number("average_last_epochs", t.average_last_epochs, 0, 1e6);
    s.number("seed", t.seed, 0, 1.8e19);
  });
  if (c.training.average_last_epochs > c.training.gan_epochs)
    throw InputError(source, "training.average_last_epochs",
                     "is " + std::to_string(c.training.average_last_epochs) + " but gan_epochs is " +
                         std::to_string(c.training.gan_epochs) + ": it cannot average more epochs than it trains");
  if (c.family != ModelFamily::MemoryGan && c.dictionary.enabled)
    throw InputError(source, "dictionary.enabled",
                     "must be false for the " + to_string(c.family) +
                         " family: the baselines have no dictionary network (write \"dictionary\": {\"enabled\": false})");
  return c;
}

ModelConfig read_model_config(const std::filesystem::path& path) {
  return parse_model_config(read_json_file(path), path.string());
}

nlohmann::json architecture_json(const ModelConfig& c) {
  const auto& g = c.generator;
  // The baseline's sizes are included for every family (memory-gan ignores them), so one rule
  // decides what a checkpoint must match; its loss weights are training settings.
  return {
      {"family", to_string(c.family)},
      {"text_features", to_string(c.text_features)},
      {"baseline", baseline_sizes_json(c.baseline)},
      {"pose_autoencoder", {{"latent_dims", c.pose_autoencoder.latent_dims}, {"hidden", c.pose_autoencoder.hidden}}},
      {"dictionary", {{"enabled", c.dictionary.enabled},
                      {"memory_size", c.dictionary.memory_size == kMemorySizedFromDataset
                                          ? nlohmann::json("dataset") : nlohmann::json(c.dictionary.memory_size)},
                      {"key_dims", c.dictionary.key_dims}, {"top_k", c.dictionary.top_k},
                      {"delta", c.dictionary.delta}, {"triplet_delta", c.dictionary.triplet_delta},
                      {"temperature", c.dictionary.temperature}, {"triplet_margin", c.dictionary.triplet_margin},
                      {"seed", c.dictionary.seed}, {"lookup_chunk", c.dictionary.lookup_chunk}}},
      {"generator", {{"backbone", to_string(g.backbone)}, {"audio_feature_dims", g.audio_feature_dims},
                     {"seed_frames", g.seed_frames}, {"seed_feature_dims", g.seed_feature_dims},
                     {"decoder_channels", g.decoder_channels}, {"decoder_layers", g.decoder_layers},
                     {"retrieved_motion", g.retrieved_motion}, {"output_smoothing", g.output_smoothing},
                     {"word_feature_dims", g.word_feature_dims},
                     {"unet", unet_json(g.unet)}, {"ast", transformer_json(g.ast)},
                     {"mixed_unet", unet_json(g.mixed_unet)},
                     {"mixed_transformer", transformer_json(g.mixed_transformer)}}},
      {"discriminator", {{"channels", c.discriminator.channels},
                         {"input", c.discriminator.input == DiscriminatorInput::Motion ? "motion" : "velocity"}}},
  };
}

nlohmann::json model_config_to_json(const ModelConfig& c) {
  nlohmann::json j = architecture_json(c);
  j["format"] = "gesturegen-model-config";
  j["version"] = 1;
  j["name"] = c.name;
  j["baseline"].update(baseline_loss_weights_json(c.baseline));
  if (!c.description.empty()) j["description"] = c.description;
  // Word retrieval acts on the inputs only (no weights), so it is not architecture.
  j["generator"]["word_retrieval_similarity"] = c.generator.word_retrieval_similarity;
  if (!c.generator.word_vocabulary.empty()) j["generator"]["word_vocabulary"] = c.generator.word_vocabulary;
  const auto& t = c.training;
  j["training"] = {{"batch_size", t.batch_size}, {"pose_ae_epochs", t.pose_ae_epochs},
                   {"gan_epochs", t.gan_epochs}, {"pose_ae_learning_rate", t.pose_ae_learning_rate},
                   {"generator_learning_rate", t.generator_learning_rate},
                   {"discriminator_learning_rate", t.discriminator_learning_rate},
                   {"beta1", t.beta1}, {"beta2", t.beta2}, {"l1_weight", t.l1_weight},
                   {"adversarial_weight", t.adversarial_weight}, {"velocity_weight", t.velocity_weight},
                   {"triplet_weight", t.triplet_weight}, {"motion_velocity_weight", t.motion_velocity_weight},
                   {"motion_acceleration_weight", t.motion_acceleration_weight},
                   {"motion_direction_weight", t.motion_direction_weight},
                   {"adversarial_loss", t.adversarial_loss == AdversarialLoss::Log ? "log" : "lsgan"},
                   {"adversarial_start_epoch", t.adversarial_start_epoch},
                   {"no_seed_probability", t.no_seed_probability},
                   {"word_audio_swap", t.word_audio_swap}, {"average_last_epochs", t.average_last_epochs},
                   {"seed", t.seed}};
  return j;
}

}  // namespace gesturegen
