#pragma once
// Every hyper-parameter of the memory-network generator (DESIGN §5, paper §3–4.3) in one JSON
// document. The schema is assets_schema/model_config.schema.json; presets live in
// assets/configs/ (the paper's six: {unet,ast,mixed} × {dynamic δ=0.8, static δ=0}, plus
// "tiny" for tests and the demo). A config with "dictionary.enabled": false is the
// Speech2Gesture ablation: the same generator whose decoder sees no dictionary output.
// Times are in frames at 15 fps; the pose layout is ted10 dir-vecs (27 floats per frame).
// "family" picks the model: the memory-network generator (the paper's system) or one of the
// baselines of the paper's Table 2 (docs/model.md, "Baselines"); a baseline reads its sizes and
// loss weights from the "baseline" section and has no dictionary.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gesturegen {

enum class AudioBackbone { UNet, AST, Mixed };
enum class AdversarialLoss { Log, LSGAN };
// memory-gan: dictionary network + pose generation GAN (or, without dictionary, Speech2Gesture).
// The others are the TED baselines, core/model/baseline.h.
enum class ModelFamily { MemoryGan, Seq2Seq, JointEmbedding, Trimodal };
// Which text featuriser makes the 384-d feature X the dictionary's query encoder reads
// (core/text/text_featuriser.h; docs/text_features.md). A config without the field means
// Hashed: every model trained before the field existed used it.
enum class TextFeatures { Hashed, MiniLM };

// memory_size: the number of slots, or kMemorySizedFromDataset ("dataset" in the JSON): one slot
// per training segment, so every training pair can be saved (paper §4.3). The trainer resolves
// it before building the network and records the number in the run's config and checkpoint; a
// network built from an unresolved config (bench, tests) gets kUnsizedMemorySlots.
constexpr int64_t kMemorySizedFromDataset = 0;
constexpr int64_t kUnsizedMemorySlots = 8192;

struct DictionaryConfig {
  bool enabled = true;           // false: the Speech2Gesture ablation (no memory at all)
  int64_t memory_size = 8192;    // m slots (kMemorySizedFromDataset: one per training segment)
  int64_t key_dims = 128;        // d: keys and queries live on S^{d-1}
  int64_t top_k = 16;            // k nearest neighbours (cosine)
  double delta = 0.8;            // KL threshold δ_n of the update: 0.8 dynamic, 0 static
  double triplet_delta = 0.8;    // KL threshold that labels the triplet loss's neighbours
  double temperature = 0.1;      // τ: the KL compares softmax(normalise(latent) / τ)
  double triplet_margin = 0.3;   // α
  uint64_t seed = 1;             // RNG for the random-oldest-slot choice and initial memory
  int64_t lookup_chunk = 65536;  // slots scored per matmul block (bounds memory at 1 M slots)
};

struct PoseAutoencoderConfig {
  int64_t latent_dims = 32;      // the dictionary's value space and FGD's space
  int64_t hidden = 256;          // FC width between conv features and the latent
};

struct UNetConfig {
  int64_t pre_channels = 256;            // FC pre-extractor (ConvNorm stack over the 128 mels)
  int64_t pre_layers = 2;
  std::vector<int64_t> channels = {128, 256, 512};  // contracting path, last = bottleneck
};

struct TransformerConfig {
  int64_t model_dims = 384;
  int64_t layers = 3;
  int64_t heads = 6;
  int64_t feedforward_dims = 1536;
  double dropout = 0.1;
};

struct GeneratorConfig {
  AudioBackbone backbone = AudioBackbone::UNet;
  int64_t audio_feature_dims = 128;      // U: per pose frame
  int64_t seed_frames = 4;               // l_seed
  int64_t seed_feature_dims = 64;        // P
  int64_t decoder_channels = 256;
  int64_t decoder_layers = 3;
  // With a dictionary: the decoder also sees, per frame, the retrieved value decoded by the pose
  // autoencoder and moved in time to where its words are spoken (retrieval_alignment.h), with a
  // flag for the frames whose word matched (docs/model.md). false: the paper's decoder input only.
  bool retrieved_motion = false;
  // > 0: the decoder's output passes through a fixed Gaussian of this σ (frames) along time, inside
  // the network (trained through). 0: none.
  double output_smoothing = 0.0;
  // > 0: the decoder also reads, per frame, the text feature of the word spoken at that frame
  // (core/model_inputs/frame_word_features.h) through a linear map to this many channels: WHEN each
  // word is said, which the one-per-segment dictionary value cannot say (docs/model.md). 0: the
  // paper's decoder input only.
  int64_t word_feature_dims = 0;
  // > 0 (with word features): a word the model was never trained on takes, at generation and
  // evaluation, the feature of the most similar word it was trained on — when their cosine is at
  // least this — so "gigantic" is gestured like "enormous" (docs/model.md "Words the model never
  // heard"). Below it, or with 0, the word keeps its own feature. Training never changes: every
  // training word is in the vocabulary.
  double word_retrieval_similarity = 0.0;
  // The words of the training split, recorded by `gesturegen train` (sized_for) when
  // word_retrieval_similarity > 0; a config written by hand leaves it out.
  std::vector<std::string> word_vocabulary;
  UNetConfig unet;
  TransformerConfig ast;                 // the AST backbone
  UNetConfig mixed_unet{256, 1, {128, 256}};  // the "further simplified" UNet of Mixed
  TransformerConfig mixed_transformer{512, 4, 8, 1536, 0.1};  // AST at its bottleneck
};

enum class DiscriminatorInput { Velocity, Motion };

struct DiscriminatorConfig {
  int64_t channels = 128;
  // velocity: frame differences only (the TED reference); motion: poses, velocities and
  // accelerations, so jitter that real motion never has is in plain sight of D.
  DiscriminatorInput input = DiscriminatorInput::Velocity;
};

// Sizes and loss weights of the baseline families (ignored by memory-gan). Defaults are the TED
// reference's Seq2Seq; the presets assets/configs/{seq2seq,joint-embedding,trimodal}.json set
// each family's own. Which family reads what:
//   seq2seq          word_embedding_dims, hidden, layers, dropout;
//                    loss regression_weight·MSE + continuity_weight·continuity + variance_weight·variance
//   joint-embedding  hidden, layers, dropout, embedding_dims (the shared space);
//                    loss regression_weight·(both L1 reconstructions) + embedding_weight·distance
//   trimodal         word_embedding_dims, text_channels, text_levels, text_kernel, embedding_dims
//                    (audio and text features per frame), speaker_count, speaker_embedding_dims,
//                    hidden, layers, dropout;
//                    loss regression_weight·Huber + kl_weight·KL + training.adversarial_weight·adv
//                    (from training.adversarial_start_epoch)
struct BaselineConfig {
  int64_t hidden = 200;                  // GRU width
  int64_t layers = 2;                    // GRU layers
  double dropout = 0.1;
  int64_t word_embedding_dims = 300;     // learned, over kWordTokenCount hashed tokens
  int64_t embedding_dims = 32;
  int64_t text_channels = 300;           // Trimodal's text TCN
  int64_t text_levels = 4;
  int64_t text_kernel = 3;               // odd
  int64_t speaker_count = 64;            // Trimodal: speaker indices 0 … speaker_count − 1
  int64_t speaker_embedding_dims = 16;
  double regression_weight = 250.0;
  double continuity_weight = 0.1;
  double variance_weight = 25.0;
  double embedding_weight = 1.0;
  double kl_weight = 0.1;
};

struct TrainingConfig {
  int64_t batch_size = 64;
  int64_t pose_ae_epochs = 20;
  int64_t gan_epochs = 30;
  double pose_ae_learning_rate = 1e-3;
  double generator_learning_rate = 5e-4;
  double discriminator_learning_rate = 5e-4;
  double beta1 = 0.5, beta2 = 0.999;     // Adam
  double l1_weight = 100.0;              // γ_L1
  double adversarial_weight = 10.0;      // γ_adv
  double velocity_weight = 1.0;          // pose AE: L1 + this × velocity L1
  double triplet_weight = 1.0;
  // The generator's smoothness terms (docs/model.md "Smooth motion"), added to L_G:
  //   motion_velocity_weight     · mean |Δŷ − Δy|     (frame-to-frame velocity, L1)
  //   motion_acceleration_weight · mean |Δ²ŷ − Δ²y|   (second differences, L1)
  double motion_velocity_weight = 0.0;
  double motion_acceleration_weight = 0.0;
  //   motion_direction_weight    · mean relu(−cos(Δŷ_t, Δŷ_{t−1})) over bones and the frames where
  //                                the data's velocity keeps its direction (cos ≥ 0): the jitter
  //                                ratio counts reversals of any size, which the L1 terms cannot see
  double motion_direction_weight = 0.0;
  // The energy terms (docs/model.md "Energy and spread"), added to L_G; 0 in every paper preset:
  //   motion_speed_weight  · mean |mean_t ‖Δŷ‖ − mean_t ‖Δy‖| per segment and bone
  //   motion_spread_weight · mean |σ(ŷ) − σ(y)| per coordinate, σ over the batch's frames
  double motion_speed_weight = 0.0;
  double motion_spread_weight = 0.0;
  AdversarialLoss adversarial_loss = AdversarialLoss::Log;
  int64_t adversarial_start_epoch = 0;   // GAN epochs before this train on L1 (+ triplet) only
  double no_seed_probability = 0.1;      // share of training samples shown without a seed
                                         // (mask 0), so generation's first unit is in-distribution
  // Memory GAN: the probability that a spoken word of a training segment is heard with another
  // segment's sound (core/train/word_audio_swap.h), so the decoder learns a word's gesture from
  // its text; 0: every segment keeps its own audio.
  double word_audio_swap = 0.0;
  // The model file holds the mean of the weights at the ends of the last this-many GAN epochs
  // (core/train/weight_average.h); 0: the last epoch's weights. At most gan_epochs.
  int64_t average_last_epochs = 0;
  uint64_t seed = 7;
};

// Our memory design, beside the paper's dictionary (docs/model.md "The gesture memory"): one entry
// per spoken word of the training split, keyed by the word's MiniLM feature in its phrase and
// valued by the motion around it (core/gesture_memory/gesture_window.h). At generation each
// spoken word's nearest entry is laid on a frame-aligned track at the word's onset
// (gesture_track.h) and the decoder reads the track per frame, so the memory says WHEN as well
// as what. Training retrieves from other clips only (leave-one-out) and drops entries at random.
struct GestureMemoryConfig {
  bool enabled = false;
  // Entries held (kMemorySizedFromDataset, "dataset" in the JSON: `train` counts the training
  // split's words and records the count, so the file loads with the right shapes).
  int64_t entries = kMemorySizedFromDataset;
  // The track as a residual anchor: its motion (times its confidence) is added to the decoder's
  // output, so following the retrieved gesture is what the decoder does unless it learns
  // otherwise (pose_generator.h). false: the track is only one more decoder input.
  bool anchored = true;
  // Each spoken word follows its top_k nearest entries (in training, of other clips), mixed on the
  // track by their weights: the mean of several speakers' versions of a gesture is nearer what
  // the word calls for than any one of them.
  int64_t top_k = 4;
  double dropout = 0.2;          // training: share of spoken words given no entry
  double segment_dropout = 0.1;  // training: share of segments given no track at all (audio only)
  // Generation: a word whose nearest entry is less similar than this (cosine) gets none.
  double min_similarity = 0.0;
  // Recorded by `train`: the entries' words and the training clips' names (provenance of what
  // generation followed).
  std::vector<std::string> words, clips;
};

struct ModelConfig {
  std::string name = "unet-dynamic";
  std::string description;  // free text for people
  ModelFamily family = ModelFamily::MemoryGan;
  TextFeatures text_features = TextFeatures::Hashed;
  PoseAutoencoderConfig pose_autoencoder;
  DictionaryConfig dictionary;
  GeneratorConfig generator;
  GestureMemoryConfig gesture_memory;
  DiscriminatorConfig discriminator;
  BaselineConfig baseline;
  TrainingConfig training;
};

// Parses and validates (every field optional, defaults above; unknown fields are refused so a
// typo never silently falls back to a default). `source` names the document in errors. A
// baseline family with dictionary.enabled true is refused (baselines have no memory).
ModelConfig parse_model_config(const nlohmann::json& document, const std::string& source);
ModelConfig read_model_config(const std::filesystem::path& path);
nlohmann::json model_config_to_json(const ModelConfig& config);

std::string to_string(AudioBackbone backbone);
std::string to_string(ModelFamily family);  // "memory-gan", "seq2seq", "joint-embedding", "trimodal"
std::string to_string(TextFeatures features);  // "hashed", "minilm"

// Whether the network reads the text feature at all: only the memory-network generator with its
// dictionary does (Speech2Gesture and the baselines do not), so only then does the featuriser
// matter.
bool reads_text_features(const ModelConfig& config);

// The part of the config that fixes tensor shapes and what they mean (everything but training,
// text_features included): two configs with equal architecture_json load each other's weights.
nlohmann::json architecture_json(const ModelConfig& config);

}  // namespace gesturegen
