#include "core/train/adam_state.h"

#include <sstream>
#include <type_traits>

namespace gesturegen {

namespace {

// Where an optimiser keeps a parameter's state: libtorch 1.13 keys it by the address of the
// parameter's TensorImpl printed as a string, libtorch 2.x by the address itself.
template <typename StateMap>
typename StateMap::key_type state_key(const StateMap&, const torch::Tensor& parameter) {
  using Key = typename StateMap::key_type;
  if constexpr (std::is_same_v<Key, std::string>) {
    std::ostringstream address;
    address << parameter.unsafeGetTensorImpl();
    return address.str();
  } else {
    return static_cast<Key>(parameter.unsafeGetTensorImpl());
  }
}

}  // namespace

void put_adam(std::map<std::string, torch::Tensor>& out, torch::optim::Adam& adam, const std::string& prefix) {
  const auto& params = adam.param_groups().at(0).params();
  for (size_t i = 0; i < params.size(); ++i) {
    auto it = adam.state().find(state_key(adam.state(), params[i]));
    if (it == adam.state().end()) continue;
    auto& state = static_cast<torch::optim::AdamParamState&>(*it->second);
    const std::string name = prefix + std::to_string(i);
    out[name + ".exp_avg"] = state.exp_avg();
    out[name + ".exp_avg_sq"] = state.exp_avg_sq();
    out[name + ".step"] = torch::tensor({static_cast<int64_t>(state.step())}, torch::kInt64);
  }
}

void take_adam(const std::map<std::string, torch::Tensor>& in, torch::optim::Adam& adam, const std::string& prefix) {
  const auto& params = adam.param_groups().at(0).params();
  for (size_t i = 0; i < params.size(); ++i) {
    const std::string name = prefix + std::to_string(i);
    auto avg = in.find(name + ".exp_avg");
    if (avg == in.end()) continue;
    auto state = std::make_unique<torch::optim::AdamParamState>();
    state->step(in.at(name + ".step").item<int64_t>());
    state->exp_avg(avg->second.clone().to(params[i].device()));
    state->exp_avg_sq(in.at(name + ".exp_avg_sq").clone().to(params[i].device()));
    adam.state()[state_key(adam.state(), params[i])] = std::move(state);
  }
}

}  // namespace gesturegen
