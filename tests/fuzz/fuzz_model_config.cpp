// Model config JSON; what the reader accepts, the writer writes and the reader reads again.
#include <optional>

#include "core/common/json_file.h"
#include "core/model/model_config.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::optional<gesturegen::ModelConfig> config;
  gesturegen::fuzz::read_or_refuse([&] {
    config = gesturegen::parse_model_config(
        gesturegen::parse_json_text(gesturegen::fuzz::as_text(data, size), "fuzz.config.json"), "fuzz.config.json");
  });
  if (config) {
    const gesturegen::ModelConfig again =
        gesturegen::parse_model_config(gesturegen::model_config_to_json(*config), "round trip");
    if (gesturegen::architecture_json(again) != gesturegen::architecture_json(*config)) __builtin_trap();
  }
  return 0;
}
