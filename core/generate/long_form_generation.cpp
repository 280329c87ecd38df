#include "core/generate/long_form_generation.h"

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/audio/audio_io.h"
#include "core/audio/log_mel.h"
#include "core/common/input_error.h"
#include "core/data/dataset.h"
#include "core/generate/gesture_memory_generation.h"
#include "core/model/compute_device.h"
#include "core/model_inputs/frame_word_features.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/skeleton/normalisation.h"
#include "core/text/frame_alignment.h"
#include "core/text/word_token.h"

namespace gesturegen {

const TextFeaturiser& text_featuriser_for(const GestureNetwork& network) {
  const ModelConfig& config = network->config();
  // The featurisers are shared and kept for the whole process (text_featuriser_choice.h).
  return *text_featuriser_for(reads_text_features(config) ? config.text_features : TextFeatures::Hashed,
                              "model " + config.name);
}

namespace {

// Every unit's network inputs as one batch (a row per unit): the front end, which no seed touches.
// Seeds are zeros with mask 0 (unit 0 has none; the others' come from the unit before).
SegmentInputs all_unit_inputs(const std::vector<float>& samples, const LogMelSpectrogram& clip_mel,
                              const std::vector<std::vector<std::string>>& unit_words,
                              const std::vector<TextFeature>& text_features, int covered_frames, int64_t seed_frames) {
  const int64_t units = int64_t(unit_words.size());
  SegmentInputs in;
  in.log_mel = torch::empty({units, kMels, kSegmentMelFrames});
  in.text_feature = torch::empty({units, kTextFeatureDims});
  in.word_tokens = torch::empty({units, kSegmentFrames}, torch::kInt64);
  in.audio = torch::empty({units, int64_t(kSegmentAudioSamples)});
  in.speaker = torch::full({units}, int64_t(-1), torch::kInt64);
  in.seed = torch::zeros({units, seed_frames, ted10::kPoseDims});
  in.seed_mask = torch::zeros({units});
  for (int u = 0; u < int(units); ++u) {
    const int first = u * kGenerationStride;
    const LogMelSpectrogram mel = log_mel_frames_for_segment(clip_mel, first, covered_frames, kSegmentFrames, 15.0);
    std::memcpy(in.log_mel[u].data_ptr<float>(), mel.values.data(), sizeof(float) * kMels * kSegmentMelFrames);
    std::memcpy(in.text_feature[u].data_ptr<float>(), text_features[size_t(u)].data(), sizeof(float) * kTextFeatureDims);
    int64_t* tokens = in.word_tokens[u].data_ptr<int64_t>();
    for (int f = 0; f < kSegmentFrames; ++f) tokens[f] = word_token(unit_words[size_t(u)][size_t(f)]);
    // The same window of raw speech the dataset builder stores with a segment.
    const size_t audio_start = size_t(std::llround(first * double(kModelSampleRate) / 15.0));
    std::memcpy(in.audio[u].data_ptr<float>(), samples.data() + audio_start, sizeof(float) * kSegmentAudioSamples);
  }
  return in;
}

UnitPlan plan_units(const GenerationInput& input) { return plan_units(input.samples.size(), input.words); }

// Gives `in` the memory ablation's rows when `input` has them (a row per unit, checked).
void attach_memory_override(SegmentInputs& in, const GenerationInput& input, int64_t units) {
  if (!input.value_override.defined()) return;
  if (input.value_override.size(0) != units ||
      (input.value_words_override.defined() && input.value_words_override.size(0) != units))
    throw std::invalid_argument("generate_gestures: the memory override has " + std::to_string(input.value_override.size(0)) +
                                " rows for " + std::to_string(units) + " units");
  in.value_override = input.value_override;
  in.value_words_override = input.value_words_override;
}

// Unit u's row of every input, copied into tensors of its own (batch 1, as a lone unit's are).
SegmentInputs unit_row(const SegmentInputs& all, int u) {
  SegmentInputs in;
  in.log_mel = all.log_mel.narrow(0, u, 1).clone();
  in.text_feature = all.text_feature.narrow(0, u, 1).clone();
  in.word_tokens = all.word_tokens.narrow(0, u, 1).clone();
  in.audio = all.audio.narrow(0, u, 1).clone();
  in.speaker = all.speaker.narrow(0, u, 1).clone();
  in.seed = all.seed.narrow(0, u, 1).clone();
  in.seed_mask = all.seed_mask.narrow(0, u, 1).clone();
  if (all.word_features.defined()) in.word_features = all.word_features.narrow(0, u, 1).clone();
  if (all.gesture_track.defined()) in.gesture_track = all.gesture_track.narrow(0, u, 1).clone();
  if (all.value_override.defined()) in.value_override = all.value_override.narrow(0, u, 1).clone();
  if (all.value_words_override.defined()) in.value_words_override = all.value_words_override.narrow(0, u, 1).clone();
  return in;
}

// Seeds unit u > 0 with the last seed_frames frames of the unit before (mask 1).
void chain_seed(SegmentInputs& in, const torch::Tensor& previous, int64_t seed_frames) {
  if (!previous.defined()) return;
  in.seed = previous.narrow(1, kSegmentFrames - seed_frames, seed_frames);
  in.seed_mask = torch::ones({1});
}

PoseSequence to_pose_sequence(const torch::Tensor& poses /* 1 × 34 × 27, contiguous */) {
  PoseSequence unit(kSegmentFrames, ted10::kPoseDims);
  std::memcpy(unit.data(), poses.data_ptr<float>(), sizeof(float) * unit.size());
  return unit;
}

}  // namespace

DictionaryLookup read_unit_memory(GestureNetwork& network, const GenerationInput& input,
                                  const TextFeaturiser& featuriser) {
  if (!network->dictionary()) throw std::invalid_argument("read_unit_memory: the network has no dictionary");
  const UnitPlan plan = plan_units(input);
  const std::vector<TextFeature> features = unit_text_features(network->config(), featuriser, plan, true);
  torch::Tensor x = torch::empty({plan.units, kTextFeatureDims});
  for (int u = 0; u < plan.units; ++u)
    std::memcpy(x[u].data_ptr<float>(), features[size_t(u)].data(), sizeof(float) * kTextFeatureDims);
  torch::NoGradGuard no_grad;
  network->eval();
  return network->dictionary()->lookup(x.to(device_of(*network)));
}

PoseSequence generate_gestures(GestureNetwork& network, const GenerationInput& input, const TextFeaturiser& featuriser,
                               UnitSchedule schedule) {
  const UnitPlan plan = plan_units(input);
  const int frames = plan.frames, units = plan.units, covered_frames = plan.covered_frames;
  // Pad the audio with silence to cover the last unit's window, so every unit's mel slice is
  // real spectrogram (the dataset builder pads past a clip's end by mirroring; silence is the
  // honest answer for speech that has ended).
  const std::vector<float> samples = samples_covering(input.samples, plan);
  const LogMelSpectrogram clip_mel = log_mel(samples);
  const std::vector<std::vector<std::string>>& unit_words = plan.words;

  const ModelConfig& config = network->config();
  // The text side: batched, every unit's text feature and per-frame word features at once (they
  // do not depend on the seeds chained below); sequential, unit by unit at batch 1.
  const bool batched = schedule == UnitSchedule::Batched;
  const std::vector<TextFeature> text_features = unit_text_features(config, featuriser, plan, batched);

  torch::NoGradGuard no_grad;
  network->eval();
  const int64_t seed_frames = config.generator.seed_frames;
  SegmentInputs all = all_unit_inputs(samples, clip_mel, unit_words, text_features, covered_frames, seed_frames);
  attach_memory_override(all, input, units);
  if (config.generator.word_feature_dims > 0) {
    const WordRetrieval retrieval = word_retrieval_of(config);
    if (batched) {
      all.word_features = frame_word_features(featuriser, unit_words, retrieval);
    } else {
      std::vector<torch::Tensor> rows;
      for (const auto& unit : unit_words) rows.push_back(frame_word_features(featuriser, {unit}, retrieval));
      all.word_features = torch::cat(rows);
    }
  }
  if (network->gesture_memory()) {
    // The track over every frame the units cover, each unit its 34 rows.
    const torch::Tensor track = generation_gesture_track(network, input, featuriser, covered_frames);
    std::vector<torch::Tensor> rows;
    for (int u = 0; u < units; ++u) rows.push_back(track.narrow(0, int64_t(u) * kGenerationStride, kSegmentFrames));
    all.gesture_track = torch::stack(rows);
  }
  std::vector<PoseSequence> outputs;
  torch::Tensor previous;
  if (batched && network->generator()) {
    // Everything but the seed, for every unit at once: the dictionary read, the audio encoder and
    // the decoder's unseeded input channels.
    PoseGenerator& generator = network->generator();
    all = with_each_tensor(all, [&](const torch::Tensor& t) { return t.to(device_of(*network)); });
    const MemoryRead read = network->read_memory(all);
    const torch::Tensor unseeded =
        generator->unseeded_input(generator->encode_audio(all.log_mel), read.value, read.retrieved, all.word_features);
    // The chain: unit u's seed is the last seed_frames frames of unit u − 1, and the decoder
    // gives those from the unit's last decoder_reach(seed_frames) frames alone, so only that
    // window runs unit by unit.
    const int64_t window = std::min<int64_t>(generator->decoder_reach(seed_frames), kSegmentFrames);
    const torch::Tensor tails = unseeded.narrow(2, kSegmentFrames - window, window);
    torch::Tensor seeds = all.seed.clone(), masks = all.seed_mask.clone();
    for (int u = 1; u < units; ++u) {
      const torch::Tensor previous_tail =
          generator->decode_input(tails.narrow(0, u - 1, 1),
                                  generator->seed_features(seeds.narrow(0, u - 1, 1), masks.narrow(0, u - 1, 1)));
      seeds[u].copy_(previous_tail[0].narrow(0, window - seed_frames, seed_frames));
      masks[u] = 1.0f;
    }
    // Then every unit whole, with its seed, in one batch.
    const torch::Tensor poses = generator->decode_input(unseeded, generator->seed_features(seeds, masks)).cpu().contiguous();
    for (int u = 0; u < units; ++u) outputs.push_back(to_pose_sequence(poses.narrow(0, u, 1)));
  } else {
    for (int u = 0; u < units; ++u) {
      SegmentInputs in = unit_row(all, u);
      chain_seed(in, previous, seed_frames);
      previous = network->generate(in).poses.contiguous();
      outputs.push_back(to_pose_sequence(previous));
    }
  }
  return add_mean_pose(blend_units(outputs, frames));
}

}  // namespace gesturegen
