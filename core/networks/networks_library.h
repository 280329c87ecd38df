#pragma once
// The training half of gesturegen — everything that runs libtorch (core/model, train, evaluate,
// bench) — is a shared library, libgesturegen_networks.so, that the CLI opens on first use.
// Generation needs none of it: it runs on the torch-free runtime (core/runtime) in gesture_core,
// so generate, demo, study plan, the Python module and the add-on never load libtorch (≈0.7 s of
// start-up, 131 MB and its libraries). Only train, evaluate and bench open this table.
//
// The library is looked for beside the binary that calls networks() (the add-on zip carries it
// next to the Python module) and in ../lib from there (the build tree: bin/gesturegen and
// python/gesturegen*.so beside lib/). Only the torch-free headers below cross the boundary, so
// no caller ever sees a tensor.
#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/bench/benchmarks.h"
#include "core/evaluate/corpus_evaluation.h"
#include "core/model/model_config.h"
#include "core/train/evaluation.h"
#include "core/train/trainer.h"

namespace gesturegen {

// Bumped whenever the table or a type that crosses it changes, so a stale library is refused.
constexpr int kNetworksAbiVersion = 8;
constexpr const char* kNetworksLibraryName = "libgesturegen_networks.so";

// One entry per function of the torch-free headers that the CLI and the Python module call.
struct NetworksLibrary {
  int abi_version = 0;
  const char* gesturegen_version = nullptr;
  ModelConfig (*read_model_config)(const std::filesystem::path&) = nullptr;
  TrainResult (*train_model)(const ModelConfig&, const Dataset&, const TrainOptions&) = nullptr;
  EvaluationReport (*evaluate_model_file)(const std::filesystem::path&, const Dataset&, const std::filesystem::path&,
                                          const EvaluationOptions&) = nullptr;
  nlohmann::json (*evaluation_to_json)(const EvaluationReport&) = nullptr;
  CorpusEvaluationReport (*evaluate_corpus)(const std::filesystem::path&, const std::filesystem::path&,
                                            const CorpusEvaluationOptions&) = nullptr;
  nlohmann::json (*corpus_evaluation_to_json)(const CorpusEvaluationReport&) = nullptr;
  nlohmann::json (*run_benchmarks)(const BenchOptions&) = nullptr;
};

// This build has no networks library (GESTUREGEN_WITH_TORCH=OFF), or it cannot be opened. The
// CLI exits 3 on it, as for any subcommand the build lacks.
class NetworksUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Opens the library on the first call (thread-safe; later calls return the same table).
// Throws NetworksUnavailable naming the paths tried and dlopen's reason.
const NetworksLibrary& networks();

// Whether networks() has opened the library in this process.
bool networks_loaded();

// Seconds the first networks() call of this process spent opening the library (libtorch's
// load and initialisation); 0 before it.
double networks_load_seconds();

}  // namespace gesturegen

// The library's one exported symbol: the table above (the ABI check is the caller's).
extern "C" const gesturegen::NetworksLibrary* gesturegen_networks_library();
