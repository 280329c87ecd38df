#include "core/model/segment_inputs.h"

#include <optional>

namespace gesturegen {

namespace {

template <typename Inputs, typename Visit>
void for_each_field(Inputs& in, Visit&& visit) {
  for (auto* tensor : {&in.log_mel, &in.text_feature, &in.word_tokens, &in.audio, &in.speaker, &in.seed, &in.seed_mask,
                       &in.word_features, &in.gesture_track, &in.reader_clip, &in.value_override, &in.value_words_override})
    visit(*tensor);
}

}  // namespace

SegmentInputs with_each_tensor(const SegmentInputs& inputs, const std::function<torch::Tensor(const torch::Tensor&)>& change) {
  SegmentInputs out = inputs;
  for_each_field(out, [&](torch::Tensor& tensor) {
    if (tensor.defined()) tensor = change(tensor);
  });
  return out;
}

torch::Device device_of(const SegmentInputs& inputs) {
  std::optional<torch::Device> device;
  for_each_field(inputs, [&](const torch::Tensor& tensor) {
    if (!device && tensor.defined()) device = tensor.device();
  });
  return device.value_or(torch::Device(torch::kCPU));
}

}  // namespace gesturegen
