#include "core/train/weight_average.h"

#include "core/common/input_error.h"
#include "core/model_files/checkpoint.h"

namespace gesturegen {

namespace {

namespace F = torch::nn::functional;

const std::string kSumPrefix = "training.average.sum.";
const std::string kSlotEpochs = "training.average.slot_epochs";
const std::string kSlotWriter = "training.average.slot_writer";
const std::string kKeys = "dictionary.keys", kValues = "dictionary.values", kWriter = "dictionary.slot_segment";

bool is_memory(const std::string& name) { return name == kKeys || name == kValues; }

// The tensors the average covers, by checkpoint name: floating-point parameters and buffers.
std::map<std::string, torch::Tensor> averaged_tensors(GestureNetwork& network) {
  std::map<std::string, torch::Tensor> tensors = network_tensors(network);
  for (auto it = tensors.begin(); it != tensors.end();)
    it = it->second.is_floating_point() ? std::next(it) : tensors.erase(it);
  return tensors;
}

torch::Tensor writer_of(GestureNetwork& network) {
  const auto tensors = network_tensors(network);
  const auto writer = tensors.find(kWriter);
  return writer == tensors.end() ? torch::Tensor() : writer->second;
}

}  // namespace

void WeightAverage::add(GestureNetwork& network) {
  torch::NoGradGuard no_grad;
  const torch::Tensor writer = writer_of(network);
  // A slot keeps its running mean only while the same segment holds it.
  torch::Tensor same_writer;
  if (writer.defined()) {
    same_writer = epochs_ > 0 ? writer.eq(slot_writer_) : torch::zeros_like(writer, torch::kBool);
    slot_epochs_ = epochs_ > 0 ? torch::where(same_writer, slot_epochs_ + 1, torch::ones_like(writer)) : torch::ones_like(writer);
    slot_writer_ = writer.clone();
  }
  for (const auto& [name, tensor] : averaged_tensors(network)) {
    const torch::Tensor value = tensor.detach().to(torch::kFloat64);
    auto sum = sums_.find(name);
    if (sum == sums_.end()) {
      sums_[name] = value.clone();
    } else if (is_memory(name) && same_writer.defined()) {
      sum->second = torch::where(same_writer.unsqueeze(1), sum->second + value, value);
    } else {
      sum->second += value;
    }
  }
  ++epochs_;
}

void WeightAverage::with_average(GestureNetwork& network, const std::function<void()>& use) const {
  if (epochs_ == 0) throw std::logic_error("WeightAverage::with_average before any epoch was added");
  torch::NoGradGuard no_grad;
  std::map<std::string, torch::Tensor> live;
  auto targets = averaged_tensors(network);
  for (const auto& [name, sum] : sums_) {
    torch::Tensor& target = targets.at(name);
    live[name] = target.clone();
    torch::Tensor mean = is_memory(name) && slot_epochs_.defined()
                             ? sum / slot_epochs_.unsqueeze(1).to(torch::kFloat64)
                             : sum / double(epochs_);
    if (name == kKeys) mean = F::normalize(mean, F::NormalizeFuncOptions().dim(1));
    target.copy_(mean);
  }
  auto restore = [&] {
    for (const auto& [name, tensor] : live) targets.at(name).copy_(tensor);
  };
  try {
    use();
  } catch (...) {
    restore();
    throw;
  }
  restore();
}

void WeightAverage::put(std::map<std::string, torch::Tensor>& tensors) const {
  for (const auto& [name, sum] : sums_) tensors[kSumPrefix + name] = sum;
  if (slot_epochs_.defined()) tensors[kSlotEpochs] = slot_epochs_, tensors[kSlotWriter] = slot_writer_;
}

void WeightAverage::take(GestureNetwork& network, const std::map<std::string, torch::Tensor>& tensors, int64_t epochs,
                         const std::string& source) {
  *this = WeightAverage{};
  if (epochs == 0) return;
  auto require = [&](const std::string& name, const torch::Tensor& like, torch::ScalarType dtype) {
    const auto it = tensors.find(name);
    if (it == tensors.end())
      throw InputError(source, "header." + name, "is missing: the checkpoint says it averaged " + std::to_string(epochs) + " epochs");
    if (it->second.sizes() != like.sizes() || it->second.scalar_type() != dtype)
      throw InputError(source, "header." + name, "is of another shape or dtype than the model's " + c10::str(like.sizes()));
    return it->second.to(like.device());
  };
  for (const auto& [name, tensor] : averaged_tensors(network)) sums_[name] = require(kSumPrefix + name, tensor, torch::kFloat64);
  if (const torch::Tensor writer = writer_of(network); writer.defined()) {
    slot_epochs_ = require(kSlotEpochs, writer, torch::kInt64);
    slot_writer_ = require(kSlotWriter, writer, torch::kInt64);
    if (slot_epochs_.lt(1).any().item<bool>() || slot_epochs_.gt(epochs).any().item<bool>())
      throw InputError(source, "header." + kSlotEpochs, "must lie between 1 and " + std::to_string(epochs) + " for every slot");
  }
  epochs_ = epochs;
}

}  // namespace gesturegen
