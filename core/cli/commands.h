#pragma once
// Each gesturegen subcommand is one file in core/cli that adds itself to the app. The CLI only
// parses arguments and reports; the work is done by the libraries.
#include <CLI/CLI.hpp>

namespace gesturegen::cli {

void add_metrics_command(CLI::App& app);
void add_motion_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_generate_command(CLI::App& app);
void add_import_bvh_command(CLI::App& app);
void add_corpus_command(CLI::App& app);
void add_dataset_command(CLI::App& app);
void add_retarget_command(CLI::App& app);
void add_rig_command(CLI::App& app);
void add_export_bvh_command(CLI::App& app);
void add_export_texture_command(CLI::App& app);
void add_export_fbx_command(CLI::App& app);
void add_figure_command(CLI::App& app);
void add_study_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_transcribe_command(CLI::App& app);
void add_dictionary_command(CLI::App& app);

}  // namespace gesturegen::cli
