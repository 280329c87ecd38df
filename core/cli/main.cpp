// gesturegen: co-speech gestures from speech audio and word-timed text.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/exit_codes.h"
#include "core/common/input_error.h"
#include "core/networks/networks_library.h"

int main(int argc, char** argv) {
  using namespace gesturegen;
  CLI::App app{"gesturegen: co-speech gestures from speech audio and word-timed text"};
  app.set_version_flag("--version", GESTUREGEN_VERSION);
  app.require_subcommand(1);

  cli::add_metrics_command(app);
  cli::add_motion_command(app);
  cli::add_train_command(app);
  cli::add_generate_command(app);
  cli::add_import_bvh_command(app);
  cli::add_corpus_command(app);
  cli::add_dataset_command(app);
  cli::add_retarget_command(app);
  cli::add_rig_command(app);
  cli::add_export_bvh_command(app);
  cli::add_export_texture_command(app);
  cli::add_export_fbx_command(app);
  cli::add_figure_command(app);
  cli::add_study_command(app);
  cli::add_demo_command(app);
  cli::add_evaluate_command(app);
  cli::add_bench_command(app);
  cli::add_transcribe_command(app);
  cli::add_dictionary_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const cli::ExitStatus& status) {
    return status.code;
  } catch (const cli::PendingCommand& pending) {
    fmt::print(stderr, "gesturegen {}: {}\n", pending.command, pending.what());
    return cli::kExitNotBuilt;
  } catch (const NetworksUnavailable& error) {
    const auto chosen = app.get_subcommands();
    fmt::print(stderr, "gesturegen {}: {}\n", chosen.empty() ? "" : chosen.front()->get_name(), error.what());
    return cli::kExitNotBuilt;
  } catch (const InputError& error) {
    // An error in a file named on the command line also names the option that named it:
    // "--audio talk.wav: no such file".
    std::string option;
    for (const CLI::App* sub = &app; sub && option.empty();) {
      for (const CLI::Option* candidate : sub->get_options())
        for (const std::string& value : candidate->results())
          if (option.empty() && !candidate->get_lnames().empty() && value == error.source())
            option = "--" + candidate->get_lnames().front() + " ";
      const auto chosen = sub->get_subcommands();
      sub = chosen.empty() ? nullptr : chosen.front();
    }
    fmt::print(stderr, "gesturegen: error: {}{}\n", option, error.what());
    return cli::kExitBadInput;
  } catch (const std::exception& error) {
    fmt::print(stderr, "gesturegen: failed: {}\n", error.what());
    return cli::kExitFailure;
  }
  return cli::kExitOk;
}
