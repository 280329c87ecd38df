#include "core/model/model_config.h"

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/model/model_config_fields.h"

namespace gesturegen {

namespace {

using model_config_fields::WhenEmpty;

// Walks the fields of one section (model_config_fields.h) reading them from a JSON object; a
// field of the wrong type, out of range or unknown is an InputError naming its path.
class ConfigReader {
 public:
  explicit ConfigReader(const JsonFields& fields) : fields_(fields) {}

  void flag(const std::string& key, bool& target) { target = fields_.boolean(key, target); }
  void integer(const std::string& key, int64_t& target, int64_t minimum, int64_t maximum) {
    target = fields_.integer(key, target, minimum, maximum);
  }
  void seed(const std::string& key, uint64_t& target) { target = fields_.unsigned_integer(key, target); }
  void real(const std::string& key, double& target, double minimum, double maximum) {
    target = fields_.number(key, target, minimum, maximum);
  }
  void text(const std::string& key, std::string& target, WhenEmpty) { target = fields_.text(key, target); }
  void text_list(const std::string& key, std::vector<std::string>& target, size_t max_count, WhenEmpty) {
    target = fields_.text_list(key, target, max_count);
  }
  void integer_list(const std::string& key, std::vector<int64_t>& target, int64_t minimum, int64_t maximum,
                    size_t min_count, size_t max_count) {
    target = fields_.integer_list(key, target, minimum, maximum, min_count, max_count);
  }
  void slots(const std::string& key, int64_t& target, int64_t minimum, int64_t maximum) {
    if (fields_.holds_text(key)) {
      const std::string name = fields_.text(key, "");
      if (name != "dataset")
        throw InputError(fields_.source(), fields_.field(key),
                         "must be a number of slots or \"dataset\", not " + nlohmann::json(name).dump());
      target = kMemorySizedFromDataset;
      return;
    }
    integer(key, target, minimum, maximum);
  }
  template <typename E>
  void choice(const std::string& key, E& target, const EnumNames<E>& names) {
    target = fields_.choice(key, target, names);
  }
  template <typename Section>
  void section(const std::string& key, Section& target);
  // Every field is read, architecture or not.
  template <typename F>
  void not_architecture(F&& visit_fields) { visit_fields(); }

 private:
  // Not a copy: the keys asked for are counted in the caller's JsonFields (read_section).
  const JsonFields& fields_;
};

// The checks that span fields of one section, made once the section is read; `fields` names them.
template <typename Section>
void check(const Section&, const JsonFields&) {}

void check(const TransformerConfig& c, const JsonFields& fields) {
  if (c.model_dims % c.heads != 0)
    throw InputError(fields.source(), fields.field("heads"), "must divide model_dims (" + std::to_string(c.model_dims) + ")");
}

void check(const DictionaryConfig& c, const JsonFields& fields) {
  if (c.memory_size != kMemorySizedFromDataset && c.top_k > c.memory_size)
    throw InputError(fields.source(), fields.field("top_k"), "must not exceed memory_size (" + std::to_string(c.memory_size) + ")");
}

void check(const GeneratorConfig& c, const JsonFields& fields) {
  if (c.word_retrieval_similarity > 0 && c.word_feature_dims == 0)
    throw InputError(fields.source(), fields.field("word_retrieval_similarity"),
                     "needs word_feature_dims > 0 (it acts on the per-frame word features)");
}

void check(const BaselineConfig& c, const JsonFields& fields) {
  if (c.text_kernel % 2 == 0)
    throw InputError(fields.source(), fields.field("text_kernel"), "must be odd (the text convolutions keep the 34 frames)");
}

void check(const ModelConfig& c, const JsonFields& fields) {
  if (c.training.average_last_epochs > c.training.gan_epochs)
    throw InputError(fields.source(), "training.average_last_epochs",
                     "is " + std::to_string(c.training.average_last_epochs) + " but gan_epochs is " +
                         std::to_string(c.training.gan_epochs) + ": it cannot average more epochs than it trains");
  if (c.gesture_memory.enabled && c.family != ModelFamily::MemoryGan)
    throw InputError(fields.source(), "gesture_memory.enabled",
                     "must be false for the " + to_string(c.family) + " family: only the memory-network generator reads a gesture track");
  if (c.gesture_memory.enabled && c.generator.retrieved_motion)
    throw InputError(fields.source(), "gesture_memory.enabled",
                     "cannot be combined with generator.retrieved_motion: both are the decoder's per-frame retrieved input");
  if (c.family != ModelFamily::MemoryGan && c.dictionary.enabled)
    throw InputError(fields.source(), "dictionary.enabled",
                     "must be false for the " + to_string(c.family) +
                         " family: the baselines have no dictionary network (write \"dictionary\": {\"enabled\": false})");
}

// Reads `target` from `fields`: its fields, then the checks across them, then no unknown key.
template <typename Section>
void read_section(const JsonFields& fields, Section& target) {
  ConfigReader reader(fields);
  model_config_fields::visit(reader, target);
  check(target, fields);
  fields.refuse_unknown_keys();
}

template <typename Section>
void ConfigReader::section(const std::string& key, Section& target) {
  read_section(fields_.fields(key), target);
}

// Walks the same fields writing them; architecture_only leaves out what not_architecture holds.
class ConfigWriter {
 public:
  explicit ConfigWriter(bool architecture_only) : architecture_only_(architecture_only) {}
  nlohmann::json& json() { return json_; }

  void flag(const std::string& key, bool value) { json_[key] = value; }
  void integer(const std::string& key, int64_t value, int64_t, int64_t) { json_[key] = value; }
  void seed(const std::string& key, uint64_t value) { json_[key] = value; }
  void real(const std::string& key, double value, double, double) { json_[key] = value; }
  void text(const std::string& key, const std::string& value, WhenEmpty when_empty) {
    if (!value.empty() || when_empty == WhenEmpty::Written) json_[key] = value;
  }
  void text_list(const std::string& key, const std::vector<std::string>& value, size_t, WhenEmpty when_empty) {
    if (!value.empty() || when_empty == WhenEmpty::Written) json_[key] = value;
  }
  void integer_list(const std::string& key, const std::vector<int64_t>& value, int64_t, int64_t, size_t, size_t) {
    json_[key] = value;
  }
  void slots(const std::string& key, int64_t value, int64_t, int64_t) {
    json_[key] = value == kMemorySizedFromDataset ? nlohmann::json("dataset") : nlohmann::json(value);
  }
  template <typename E>
  void choice(const std::string& key, E value, const EnumNames<E>& names) { json_[key] = names.name(value); }
  template <typename Section>
  void section(const std::string& key, const Section& value) {
    ConfigWriter writer(architecture_only_);
    model_config_fields::visit(writer, value);
    json_[key] = std::move(writer.json_);
  }
  template <typename F>
  void not_architecture(F&& visit_fields) {
    if (!architecture_only_) visit_fields();
  }

 private:
  bool architecture_only_;
  nlohmann::json json_ = nlohmann::json::object();
};

nlohmann::json write_config(const ModelConfig& c, bool architecture_only) {
  ConfigWriter writer(architecture_only);
  model_config_fields::visit(writer, c);
  nlohmann::json written = std::move(writer.json());
  // A config without the gesture memory writes no section for it, so every config and model file
  // made before it existed is written, and describes its architecture, exactly as it was.
  if (!c.gesture_memory.enabled) written.erase("gesture_memory");
  return written;
}

}  // namespace

std::string to_string(AudioBackbone backbone) { return model_config_fields::kBackbones.name(backbone); }
std::string to_string(ModelFamily family) { return model_config_fields::kFamilies.name(family); }
std::string to_string(TextFeatures features) { return model_config_fields::kTextFeatures.name(features); }

bool reads_text_features(const ModelConfig& config) {
  return config.family == ModelFamily::MemoryGan &&
         (config.dictionary.enabled || config.generator.word_feature_dims > 0 || config.gesture_memory.enabled);
}

ModelConfig parse_model_config(const nlohmann::json& document, const std::string& source) {
  const JsonFields fields(document, source, "");
  // Configs are written by hand: one that leaves out format and version is this build's.
  check_format(fields, "gesturegen-model-config", 1, {"version", true});
  ModelConfig c;
  read_section(fields, c);
  return c;
}

ModelConfig read_model_config(const std::filesystem::path& path) {
  return parse_model_config(read_json_file(path), path.string());
}

nlohmann::json architecture_json(const ModelConfig& c) { return write_config(c, true); }

nlohmann::json model_config_to_json(const ModelConfig& c) {
  nlohmann::json j = write_config(c, false);
  j["format"] = "gesturegen-model-config";
  j["version"] = 1;
  return j;
}

}  // namespace gesturegen
