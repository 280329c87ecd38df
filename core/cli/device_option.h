#pragma once
// --device of train, generate, evaluate and bench: one option, one wording.
#include <string>

#include <CLI/CLI.hpp>

namespace gesturegen::cli {

// Adds --device to `command`, stored into `device` ("cpu" unless given). The networks library
// checks the name (compute_device.h) when it runs.
inline CLI::Option* add_device_option(CLI::App* command, std::string& device) {
  return command->add_option("--device", device,
                             "Where the networks run: cpu (default), cuda or cuda:N (needs a libtorch built with CUDA)");
}

}  // namespace gesturegen::cli
