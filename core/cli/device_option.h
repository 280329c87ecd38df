#pragma once
// --device of train, evaluate and bench: one option, one wording (and generate's, below).
#include <string>

#include <CLI/CLI.hpp>

namespace gesturegen::cli {

// Adds --device to `command`, stored into `device` ("cpu" unless given). The networks library
// checks the name (compute_device.h) when it runs.
inline CLI::Option* add_device_option(CLI::App* command, std::string& device) {
  return command->add_option("--device", device,
                             "Where the networks run: cpu (default), cuda or cuda:N (needs a libtorch built with CUDA)");
}

// generate's --device: generation runs on the CPU (the torch-free runtime), and "cpu" is kept so
// a command line that names it still works; clip_generation.h refuses any other name.
inline CLI::Option* add_generation_device_option(CLI::App* command, std::string& device) {
  return command->add_option("--device", device, "Where generation runs: cpu, the only choice (it needs no libtorch)");
}

}  // namespace gesturegen::cli
