#include "core/train/segment_batch.h"

#include <cstring>

#include "core/model/compute_device.h"
#include "core/skeleton/normalisation.h"
#include "core/text/text_featuriser.h"
#include "core/text/word_token.h"

namespace gesturegen {

SegmentBatch make_segment_batch(const Dataset& data, Split split, const std::vector<int64_t>& indices,
                                int64_t seed_frames) {
  const int64_t b = int64_t(indices.size());
  const int samples = data.audio_samples();
  const auto& vocabulary = data.vocabulary();
  SegmentBatch batch;
  SegmentInputs& in = batch.inputs;
  batch.poses = torch::empty({b, kSegmentFrames, ted10::kPoseDims});
  in.log_mel = torch::empty({b, kMels, kSegmentMelFrames});
  in.text_feature = torch::empty({b, kTextFeatureDims});
  in.word_tokens = torch::empty({b, kSegmentFrames}, torch::kInt64);
  in.audio = torch::empty({b, samples});
  in.speaker = torch::empty({b}, torch::kInt64);
  auto tokens = in.word_tokens.accessor<int64_t, 2>();
  auto speakers = in.speaker.accessor<int64_t, 1>();
  batch.segment = torch::tensor(indices, torch::kInt64);
  batch.clip = torch::empty({b}, torch::kInt64);
  auto clips = batch.clip.accessor<int64_t, 1>();
  batch.words.assign(size_t(b), std::vector<std::string>(kSegmentFrames));
  for (int64_t i = 0; i < b; ++i) {
    const SegmentView view = data.segment(split, indices[i]);
    const PoseSequence poses = subtract_mean_pose(
        Eigen::Map<const PoseSequence>(view.poses, kSegmentFrames, ted10::kPoseDims));
    std::memcpy(batch.poses[i].data_ptr<float>(), poses.data(), sizeof(float) * poses.size());
    std::memcpy(in.log_mel[i].data_ptr<float>(), view.log_mel, sizeof(float) * kMels * kSegmentMelFrames);
    std::memcpy(in.text_feature[i].data_ptr<float>(), view.text_feature, sizeof(float) * kTextFeatureDims);
    std::memcpy(in.audio[i].data_ptr<float>(), view.audio, sizeof(float) * size_t(samples));
    for (int f = 0; f < kSegmentFrames; ++f) {
      const int32_t id = view.word_ids[f];
      const bool spoken = id > 0 && size_t(id) < vocabulary.size();
      tokens[i][f] = spoken ? word_token(vocabulary[size_t(id)]) : 0;
      if (spoken) batch.words[size_t(i)][size_t(f)] = vocabulary[size_t(id)];
    }
    speakers[i] = view.speaker;
    clips[i] = view.clip;
  }
  in.seed = batch.poses.narrow(1, 0, seed_frames);
  in.seed_mask = torch::ones({b});
  return batch;
}

void for_each_batch(const Dataset& data, Split split, int64_t batch_size, int64_t seed_frames,
                    const std::function<void(const SegmentBatch&, int64_t)>& fn) {
  const int64_t size = data.size(split);
  for (int64_t start = 0; start < size; start += batch_size) {
    std::vector<int64_t> indices;
    for (int64_t i = start; i < std::min(size, start + batch_size); ++i) indices.push_back(i);
    fn(make_segment_batch(data, split, indices, seed_frames), start);
  }
}

double mean_abs_error_on(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size,
                         const std::function<torch::Tensor(const SegmentBatch&)>& predict) {
  torch::NoGradGuard no_grad;
  network->eval();
  const torch::Device device = device_of(*network);
  double sum = 0;
  int64_t count = 0;
  for_each_batch(data, split, batch_size, network->config().generator.seed_frames,
                 [&](const SegmentBatch& cpu_batch, int64_t) {
                   const SegmentBatch batch = on_device(cpu_batch, device);
                   sum += (predict(batch) - batch.poses).abs().sum().item<double>();
                   count += batch.poses.numel();
                 });
  return count ? sum / double(count) : -1;
}

namespace {

// The batch with `change` applied to each of its defined tensors.
SegmentBatch with_each_tensor(SegmentBatch batch, const std::function<torch::Tensor(const torch::Tensor&)>& change) {
  for (torch::Tensor* tensor : {&batch.poses, &batch.segment, &batch.clip})
    if (tensor->defined()) *tensor = change(*tensor);
  batch.inputs = gesturegen::with_each_tensor(batch.inputs, change);
  return batch;
}

}  // namespace

SegmentBatch rows_of(const SegmentBatch& batch, int64_t begin, int64_t count) {
  SegmentBatch shard = with_each_tensor(batch, [&](const torch::Tensor& t) { return t.narrow(0, begin, count); });
  shard.words.assign(batch.words.begin() + begin, batch.words.begin() + begin + count);
  return shard;
}

SegmentBatch on_device(SegmentBatch batch, torch::Device device) {
  return with_each_tensor(std::move(batch), [&](const torch::Tensor& t) { return t.to(device); });
}

}  // namespace gesturegen
