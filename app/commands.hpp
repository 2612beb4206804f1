#pragma once
// One function per subcommand; each registers its options on the CLI11 app and returns the
// callback's exit code through `exit_code`.
#include <CLI/CLI.hpp>

namespace shearbox::app
{
/// Exit codes shared by the subcommands.
enum ExitCode
{
  ok = 0,
  config_error = 1,
  simulation_error = 2,
  file_error = 3,
  internal_error = 4, // a fault of shearbox itself, never of its input
  interrupted = 130
};

void add_run_command(CLI::App& app, int& exit_code);
void add_info_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_params_command(CLI::App& app, int& exit_code);
void add_study_command(CLI::App& app, int& exit_code);
void add_gap_command(CLI::App& app, int& exit_code);
#ifdef SHEARBOX_HAVE_UI
void add_figure_command(CLI::App& app, int& exit_code);
void add_export_command(CLI::App& app, int& exit_code);
void add_report_command(CLI::App& app, int& exit_code);
void add_gui_command(CLI::App& app, int& exit_code, const char* argv0);
#endif
} // namespace shearbox::app
