// The one symbol libgesturegen_networks.so exports (networks_library.map hides the rest, so its
// private copy of gesture_core never clashes with the caller's).
#include "core/networks/networks_library.h"

extern "C" __attribute__((visibility("default"))) const gesturegen::NetworksLibrary* gesturegen_networks_library() {
  using namespace gesturegen;
  static const NetworksLibrary library = [] {
    NetworksLibrary table;
    table.abi_version = kNetworksAbiVersion;
    table.gesturegen_version = GESTUREGEN_VERSION;
    table.read_model_config = &read_model_config;
    table.train_model = &train_model;
    table.evaluate_model_file = &evaluate_model_file;
    table.evaluation_to_json = static_cast<nlohmann::json (*)(const EvaluationReport&)>(&to_json);
    table.evaluate_corpus = &evaluate_corpus;
    table.corpus_evaluation_to_json = static_cast<nlohmann::json (*)(const CorpusEvaluationReport&)>(&to_json);
    table.run_benchmarks = &run_benchmarks;
    return table;
  }();
  return &library;
}
