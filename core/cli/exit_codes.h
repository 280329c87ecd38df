#pragma once
#include <stdexcept>
#include <string>

namespace gesturegen::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;   // something went wrong that is not the input's fault
constexpr int kExitBadInput = 2;  // an InputError: the message names the file, field, problem
constexpr int kExitNotBuilt = 3;  // a subcommand this build lacks (the generator without libtorch)

struct PendingCommand : std::runtime_error {
  PendingCommand(std::string name, const std::string& message)
      : std::runtime_error(message), command(std::move(name)) {}
  std::string command;
};

// A command that has already said what went wrong (train --nproc: a rank's own messages) and
// only needs the program to exit with `code`.
struct ExitStatus {
  int code;
};

}  // namespace gesturegen::cli
