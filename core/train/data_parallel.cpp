#include "core/train/data_parallel.h"

#ifndef USE_C10D_GLOO
#define USE_C10D_GLOO 1  // Debian's TorchConfig defines it; a libtorch of its own may not
#endif
#include <torch/csrc/distributed/c10d/ProcessGroupGloo.hpp>
#include <torch/csrc/distributed/c10d/TCPStore.hpp>

#include <cstdlib>

#include "core/text/fnv1a_hash.h"

namespace gesturegen {

struct DataParallelGroup::Backend {
  c10::intrusive_ptr<c10d::Store> store;
  c10::intrusive_ptr<c10d::ProcessGroupGloo> group;
};

namespace {

using Clock = std::chrono::steady_clock;

std::string who(const RankLayout& layout) {
  return "rank " + std::to_string(layout.rank) + " of " + std::to_string(layout.world);
}

// The network interface Gloo binds: GLOO_SOCKET_IFNAME as in PyTorch, the loopback device
// for a run on one machine, else the interface this host's name resolves to.
std::shared_ptr<::gloo::transport::Device> gloo_device(const RankLayout& layout) {
  if (const char* interface = std::getenv("GLOO_SOCKET_IFNAME"); interface && *interface)
    return c10d::ProcessGroupGloo::createDeviceForInterface(interface);
  if (layout.master_address == "localhost" || layout.master_address.rfind("127.", 0) == 0)
    return c10d::ProcessGroupGloo::createDeviceForHostname("127.0.0.1");
  return c10d::ProcessGroupGloo::createDefaultDevice();
}

}  // namespace

DataParallelGroup::DataParallelGroup(const RankLayout& layout, std::chrono::seconds timeout)
    : layout_(layout), backend_(std::make_unique<Backend>()) {
  const std::string where = layout.master_address + ":" + std::to_string(layout.master_port);
  try {
    c10d::TCPStoreOptions store_options;
    store_options.port = static_cast<uint16_t>(layout.master_port);
    store_options.isServer = layout.rank == 0;
    store_options.numWorkers = static_cast<size_t>(layout.world);
    store_options.waitWorkers = true;
    store_options.timeout = timeout;
    backend_->store = c10::make_intrusive<c10d::TCPStore>(layout.master_address, store_options);
    auto options = c10d::ProcessGroupGloo::Options::create(timeout);
    options->devices.push_back(gloo_device(layout));
    options->threads = 1;
    backend_->group = c10::make_intrusive<c10d::ProcessGroupGloo>(backend_->store, layout.rank, layout.world, options);
  } catch (const std::exception& error) {
    throw RankLost(who(layout) + ": the rendezvous at " + where + " (" + layout.source + ") failed within " +
                   std::to_string(timeout.count()) + " s: " + error.what() +
                   (layout.rank == 0 ? " (is another run using that port? set MASTER_PORT)"
                                     : " (has rank 0 started, and is MASTER_ADDR its address?)"));
  }
}

DataParallelGroup::~DataParallelGroup() = default;

namespace {

void wait_for(const c10::intrusive_ptr<c10d::Work>& work, const RankLayout& layout, const char* what,
              double& seconds) {
  const auto start = Clock::now();
  try {
    work->wait();
  } catch (const std::exception& error) {
    throw RankLost(who(layout) + ": lost the other ranks during " + what + ": " + error.what() +
                   ". Another rank stopped (its own output says why) or the network failed; the run folder's "
                   "checkpoint.safetensors holds the last finished epoch, continue with --resume.");
  }
  seconds += std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

void DataParallelGroup::sum_in_place(torch::Tensor& tensor) {
  std::vector<at::Tensor> tensors{tensor};
  wait_for(backend_->group->allreduce(tensors), layout_, "a batch-norm all-reduce", collective_seconds_["batch_norm"]);
}

std::vector<double> DataParallelGroup::mean_over_ranks(const std::vector<double>& values) {
  if (values.empty()) return values;
  std::vector<at::Tensor> tensors{torch::tensor(values, torch::kFloat64)};
  wait_for(backend_->group->allreduce(tensors), layout_, "the all-reduce of the batch's losses",
           collective_seconds_["losses"]);
  const torch::Tensor mean = tensors[0] / double(layout_.world);
  return std::vector<double>(mean.data_ptr<double>(), mean.data_ptr<double>() + mean.numel());
}

void DataParallelGroup::average_gradients(const std::vector<torch::Tensor>& parameters) {
  if (parameters.empty()) return;
  // One all-reduce: every gradient (zeros where this rank has none), then one 0/1 flag per
  // parameter saying whether this rank had one.
  std::vector<torch::Tensor> pieces;
  for (const auto& parameter : parameters)
    pieces.push_back(parameter.grad().defined() ? parameter.grad().reshape({-1}) : torch::zeros({parameter.numel()}, parameter.options()));
  std::vector<float> given;
  for (const auto& parameter : parameters) given.push_back(parameter.grad().defined() ? 1.0f : 0.0f);
  pieces.push_back(torch::tensor(given, parameters[0].options()));
  std::vector<at::Tensor> flat{torch::cat(pieces)};
  wait_for(backend_->group->allreduce(flat), layout_, "the gradient all-reduce", collective_seconds_["gradients"]);
  const torch::Tensor flags =
      flat[0].narrow(0, flat[0].numel() - int64_t(parameters.size()), int64_t(parameters.size())).to(torch::kCPU, torch::kFloat32);
  const auto any_rank_had = flags.accessor<float, 1>();
  flat[0].div_(double(layout_.world));
  int64_t offset = 0;
  for (size_t i = 0; i < parameters.size(); ++i) {
    torch::Tensor parameter = parameters[i];
    const int64_t size = parameter.numel();
    if (any_rank_had[int64_t(i)] > 0) {
      if (!parameter.grad().defined()) parameter.mutable_grad() = torch::zeros_like(parameter);
      parameter.mutable_grad().copy_(flat[0].narrow(0, offset, size).view_as(parameter));
    }
    offset += size;
  }
}

torch::Tensor DataParallelGroup::gather_rows(const torch::Tensor& local) {
  std::vector<at::Tensor> input{local.contiguous()};
  std::vector<std::vector<at::Tensor>> output(1);
  for (int r = 0; r < layout_.world; ++r) output[0].push_back(torch::empty_like(input[0]));
  wait_for(backend_->group->allgather(output, input), layout_, "an all-gather (the dictionary's updates, or a check)",
           collective_seconds_["gathers"]);
  return torch::cat(output[0], 0);
}

std::vector<int64_t> DataParallelGroup::gather_values(int64_t value) {
  const torch::Tensor all = gather_rows(torch::tensor({value}, torch::kInt64));
  return std::vector<int64_t>(all.data_ptr<int64_t>(), all.data_ptr<int64_t>() + all.numel());
}

void DataParallelGroup::wait_for_every_rank(const char* what, std::chrono::seconds timeout) {
  c10d::BarrierOptions options;
  options.timeout = timeout;
  wait_for(backend_->group->barrier(options), layout_, what, collective_seconds_["waiting"]);
}

std::map<std::string, double> DataParallelGroup::take_collective_seconds() {
  std::map<std::string, double> seconds;
  seconds.swap(collective_seconds_);
  return seconds;
}

uint64_t bytes_fingerprint(const std::vector<torch::Tensor>& tensors) {
  uint64_t hash = kFnv1a64OffsetBasis;
  for (const auto& tensor : tensors) {
    const torch::Tensor bytes = tensor.detach().to(torch::kCPU).contiguous();
    hash = fnv1a_64({static_cast<const char*>(bytes.data_ptr()), size_t(bytes.numel()) * bytes.element_size()}, hash);
  }
  return hash;
}

}  // namespace gesturegen
