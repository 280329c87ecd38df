#include "core/runtime/baseline_networks.h"

#include <stdexcept>

#include "core/runtime/joint_embedding_network.h"
#include "core/runtime/seq2seq_network.h"
#include "core/runtime/trimodal_network.h"

namespace gesturegen::runtime {

std::unique_ptr<BaselineNetwork> read_baseline_network(const ModelWeights& weights, const ModelConfig& config) {
  switch (config.family) {
    case ModelFamily::Seq2Seq: return read_seq2seq_network(weights, config.baseline);
    case ModelFamily::JointEmbedding: return read_joint_embedding_network(weights, config.baseline);
    case ModelFamily::Trimodal: return read_trimodal_network(weights, config.baseline);
    case ModelFamily::MemoryGan: break;
  }
  throw std::invalid_argument("read_baseline_network: the memory-gan family is not a baseline");
}

}  // namespace gesturegen::runtime
