#pragma once
// The fields of every model config section, listed once: the reader and the writer of
// model_config.cpp both walk these visit functions, so a field cannot be read under one name and
// written under another, or read and never written. Only model_config.cpp includes this file.
//
// Each visit(v, section) takes the section const (the writer) or not (the reader). A visitor V
// has, per kind of field:
//   flag(key, bool)                          integer(key, int64, minimum, maximum)
//   seed(key, uint64)                        real(key, double, minimum, maximum)
//   text(key, string, WhenEmpty)             text_list(key, strings, max_count, WhenEmpty)
//   integer_list(key, ints, minimum, maximum, min_count, max_count)
//   slots(key, int64, minimum, maximum)  (a count, or "dataset" for kMemorySizedFromDataset)
//   choice(key, enum, EnumNames)             section(key, sub-section)
//   not_architecture(fields): fields that fix no tensor shape (architecture_json leaves them out).
#include <type_traits>

#include "core/common/json_fields.h"
#include "core/model/model_config.h"

namespace gesturegen::model_config_fields {

// Whether the writer writes a text or list that is empty (the reader reads it either way).
enum class WhenEmpty { Written, LeftOut };

inline const EnumNames<AudioBackbone> kBackbones{
    {{AudioBackbone::UNet, "unet"}, {AudioBackbone::AST, "ast"}, {AudioBackbone::Mixed, "mixed"}}};
inline const EnumNames<ModelFamily> kFamilies{{{ModelFamily::MemoryGan, "memory-gan"},
                                               {ModelFamily::Seq2Seq, "seq2seq"},
                                               {ModelFamily::JointEmbedding, "joint-embedding"},
                                               {ModelFamily::Trimodal, "trimodal"}}};
inline const EnumNames<DiscriminatorInput> kDiscriminatorInputs{
    {{DiscriminatorInput::Velocity, "velocity"}, {DiscriminatorInput::Motion, "motion"}}};
inline const EnumNames<TextFeatures> kTextFeatures{{{TextFeatures::Hashed, "hashed"}, {TextFeatures::MiniLM, "minilm"}}};
inline const EnumNames<AdversarialLoss> kAdversarialLosses{
    {{AdversarialLoss::Log, "log"}, {AdversarialLoss::LSGAN, "lsgan"}}};

constexpr size_t kMaxVocabularyWords = 1000000;

// visit(v, c) exists for a Section c, const or not.
template <typename C, typename Section>
using IfSection = std::enable_if_t<std::is_same_v<std::remove_const_t<C>, Section>>;

template <typename V, typename C>
IfSection<C, UNetConfig> visit(V& v, C& c) {
  v.integer("pre_channels", c.pre_channels, 1, 4096);
  v.integer("pre_layers", c.pre_layers, 1, 8);
  v.integer_list("channels", c.channels, 1, 4096, 1, 6);
}

template <typename V, typename C>
IfSection<C, TransformerConfig> visit(V& v, C& c) {
  v.integer("model_dims", c.model_dims, 1, 4096);
  v.integer("layers", c.layers, 1, 48);
  v.integer("heads", c.heads, 1, 64);
  v.integer("feedforward_dims", c.feedforward_dims, 1, 16384);
  v.real("dropout", c.dropout, 0.0, 0.9);
}

template <typename V, typename C>
IfSection<C, PoseAutoencoderConfig> visit(V& v, C& c) {
  v.integer("latent_dims", c.latent_dims, 1, 1024);
  v.integer("hidden", c.hidden, 1, 8192);
}

template <typename V, typename C>
IfSection<C, DictionaryConfig> visit(V& v, C& c) {
  v.flag("enabled", c.enabled);
  v.slots("memory_size", c.memory_size, 1, 100000000);
  v.integer("key_dims", c.key_dims, 1, 4096);
  v.integer("top_k", c.top_k, 1, 4096);
  v.real("delta", c.delta, 0.0, 1e6);
  v.real("triplet_delta", c.triplet_delta, 0.0, 1e6);
  v.real("temperature", c.temperature, 1e-3, 1e3);
  v.real("triplet_margin", c.triplet_margin, 0.0, 2.0);
  v.seed("seed", c.seed);
  v.integer("lookup_chunk", c.lookup_chunk, 1, 1000000000);
}

template <typename V, typename C>
IfSection<C, GeneratorConfig> visit(V& v, C& c) {
  v.choice("backbone", c.backbone, kBackbones);
  v.integer("audio_feature_dims", c.audio_feature_dims, 1, 4096);
  v.integer("seed_frames", c.seed_frames, 1, 16);
  v.integer("seed_feature_dims", c.seed_feature_dims, 1, 4096);
  v.integer("decoder_channels", c.decoder_channels, 1, 4096);
  v.integer("decoder_layers", c.decoder_layers, 1, 16);
  v.flag("retrieved_motion", c.retrieved_motion);
  v.real("output_smoothing", c.output_smoothing, 0.0, 16.0);
  v.integer("word_feature_dims", c.word_feature_dims, 0, 4096);
  // Word retrieval acts on the inputs only (no weights).
  v.not_architecture([&] {
    v.real("word_retrieval_similarity", c.word_retrieval_similarity, 0.0, 1.0);
    v.text_list("word_vocabulary", c.word_vocabulary, kMaxVocabularyWords, WhenEmpty::LeftOut);
  });
  v.section("unet", c.unet);
  v.section("ast", c.ast);
  v.section("mixed_unet", c.mixed_unet);
  v.section("mixed_transformer", c.mixed_transformer);
}

template <typename V, typename C>
IfSection<C, GestureMemoryConfig> visit(V& v, C& c) {
  v.flag("enabled", c.enabled);
  v.slots("entries", c.entries, 1, 100000000);
  v.flag("anchored", c.anchored);
  v.not_architecture([&] {
    v.integer("top_k", c.top_k, 1, 64);
    v.real("dropout", c.dropout, 0.0, 1.0);
    v.real("segment_dropout", c.segment_dropout, 0.0, 1.0);
    v.real("min_similarity", c.min_similarity, -1.0, 1.0);
    v.text_list("words", c.words, kMaxVocabularyWords, WhenEmpty::LeftOut);
    v.text_list("clips", c.clips, kMaxVocabularyWords, WhenEmpty::LeftOut);
  });
}

template <typename V, typename C>
IfSection<C, DiscriminatorConfig> visit(V& v, C& c) {
  v.integer("channels", c.channels, 1, 4096);
  v.choice("input", c.input, kDiscriminatorInputs);
}

template <typename V, typename C>
IfSection<C, BaselineConfig> visit(V& v, C& c) {
  // The sizes are architecture for every family (memory-gan ignores them), so one rule decides
  // what a checkpoint must match …
  v.integer("hidden", c.hidden, 1, 4096);
  v.integer("layers", c.layers, 1, 16);
  v.real("dropout", c.dropout, 0.0, 0.9);
  v.integer("word_embedding_dims", c.word_embedding_dims, 1, 4096);
  v.integer("embedding_dims", c.embedding_dims, 1, 4096);
  v.integer("text_channels", c.text_channels, 1, 4096);
  v.integer("text_levels", c.text_levels, 1, 8);
  v.integer("text_kernel", c.text_kernel, 1, 15);
  v.integer("speaker_count", c.speaker_count, 1, 1000000);
  v.integer("speaker_embedding_dims", c.speaker_embedding_dims, 1, 1024);
  // … and the loss weights are training settings, like the training section: a run may change them.
  v.not_architecture([&] {
    v.real("regression_weight", c.regression_weight, 0.0, 1e6);
    v.real("continuity_weight", c.continuity_weight, 0.0, 1e6);
    v.real("variance_weight", c.variance_weight, 0.0, 1e6);
    v.real("embedding_weight", c.embedding_weight, 0.0, 1e6);
    v.real("kl_weight", c.kl_weight, 0.0, 1e6);
  });
}

template <typename V, typename C>
IfSection<C, TrainingConfig> visit(V& v, C& c) {
  v.integer("batch_size", c.batch_size, 1, 65536);
  v.integer("pose_ae_epochs", c.pose_ae_epochs, 0, 1000000);
  v.integer("gan_epochs", c.gan_epochs, 0, 1000000);
  v.real("pose_ae_learning_rate", c.pose_ae_learning_rate, 0.0, 1.0);
  v.real("generator_learning_rate", c.generator_learning_rate, 0.0, 1.0);
  v.real("discriminator_learning_rate", c.discriminator_learning_rate, 0.0, 1.0);
  v.real("beta1", c.beta1, 0.0, 0.9999);
  v.real("beta2", c.beta2, 0.0, 0.99999);
  v.real("l1_weight", c.l1_weight, 0.0, 1e6);
  v.real("adversarial_weight", c.adversarial_weight, 0.0, 1e6);
  v.real("velocity_weight", c.velocity_weight, 0.0, 1e6);
  v.real("triplet_weight", c.triplet_weight, 0.0, 1e6);
  v.real("motion_velocity_weight", c.motion_velocity_weight, 0.0, 1e6);
  v.real("motion_acceleration_weight", c.motion_acceleration_weight, 0.0, 1e6);
  v.real("motion_direction_weight", c.motion_direction_weight, 0.0, 1e6);
  v.real("motion_speed_weight", c.motion_speed_weight, 0.0, 1e6);
  v.real("motion_spread_weight", c.motion_spread_weight, 0.0, 1e6);
  v.choice("adversarial_loss", c.adversarial_loss, kAdversarialLosses);
  v.integer("adversarial_start_epoch", c.adversarial_start_epoch, 0, 1000000);
  v.real("no_seed_probability", c.no_seed_probability, 0.0, 1.0);
  v.real("word_audio_swap", c.word_audio_swap, 0.0, 1.0);
  v.integer("average_last_epochs", c.average_last_epochs, 0, 1000000);
  v.seed("seed", c.seed);
}

// The whole document but "format" and "version" (check_format reads them; the writer adds them).
template <typename V, typename C>
IfSection<C, ModelConfig> visit(V& v, C& c) {
  v.choice("family", c.family, kFamilies);
  v.choice("text_features", c.text_features, kTextFeatures);
  v.section("pose_autoencoder", c.pose_autoencoder);
  v.section("dictionary", c.dictionary);
  v.section("generator", c.generator);
  v.section("gesture_memory", c.gesture_memory);
  v.section("discriminator", c.discriminator);
  v.section("baseline", c.baseline);
  v.not_architecture([&] {
    v.text("name", c.name, WhenEmpty::Written);
    v.text("description", c.description, WhenEmpty::LeftOut);
    v.section("training", c.training);
  });
}

}  // namespace gesturegen::model_config_fields
