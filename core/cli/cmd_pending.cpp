#include <string>
#include <vector>

#include "core/cli/commands.h"
#include "core/cli/exit_codes.h"

namespace gesturegen::cli {

namespace {
struct Pending {
  const char* name;
  const char* description;
  const char* issue;
};
}  // namespace

void add_pending_commands(CLI::App& app) {
  // Remove a line here when its subcommand lands in its own cmd_*.cpp.
  static const std::vector<Pending> pending = {
      {"evaluate", "Evaluate a model on a dataset split", "the baselines issue"},
      {"bench", "Benchmarks of the generator and the dictionary", "the generator issue"},
  };
  for (const Pending& command : pending) {
    CLI::App* sub = app.add_subcommand(command.name, std::string(command.description) + " (not built yet)");
    sub->allow_extras();
    const std::string name = command.name;
    const std::string message = std::string("not built yet: it arrives with ") + command.issue +
                                "; nothing was done";
    sub->callback([name, message] { throw PendingCommand(name, message); });
  }
}

}  // namespace gesturegen::cli
