// shearbox run CONFIG: one direct shear test, written to DIR/results.h5 and DIR/curves.csv.
#include "commands.hpp"
#include "terminal_progress.hpp"

#include "io/config.hpp"
#include "io/results_file.hpp"
#include "measure/curve_summary.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <filesystem>

namespace shearbox::app
{
namespace
{
std::atomic<bool> interrupt_requested{false};

extern "C" void on_interrupt(int) { interrupt_requested.store(true); }

struct RunOptions
{
  std::string config;
  std::string out;
  std::vector<std::string> overrides;
  bool overwrite = false;
  int threads = -1;
  bool quiet = false;
};

std::string parameter_help()
{
  std::string text = "\nParameters (TOML keys, also for --set; SI units):\n";
  for (const ParameterSpec& s : parameter_table())
    text += fmt::format("  {:<32} [{}] {} (default {})\n", s.key, s.unit, s.doc, format_value(s.default_value));
  return text;
}

int run_test(const RunOptions& o)
{
  namespace fs = std::filesystem;
  Parameters parameters;
  try
  {
    parameters = load_config(o.config);
    apply_overrides(parameters, o.overrides);
    if (o.threads >= 0)
      parameters.set("solver.threads", std::int64_t(o.threads));
    for (const std::string& w : parameters.unit_warnings())
      fmt::print(stderr, "warning: {}\n", w);
    parameters.validate();
  }
  catch (const ConfigError& e)
  {
    fmt::print(stderr, "error: {}\n", e.what());
    return config_error;
  }

  const fs::path dir = o.out.empty() ? fs::path("results") / fs::path(o.config).stem() : fs::path(o.out);
  const fs::path h5 = dir / "results.h5", csv = dir / "curves.csv";
  for (const fs::path& f : {h5, csv})
    if (fs::exists(f) && !o.overwrite)
    {
      fmt::print(stderr, "error: {} already exists; pass --overwrite to replace it or --out to choose another directory\n", f.string());
      return file_error;
    }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
  {
    fmt::print(stderr, "error: cannot create output directory {}: {}\n", dir.string(), ec.message());
    return file_error;
  }

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  RunResult result;
  {
    TerminalProgress progress(o.quiet, &interrupt_requested);
    try
    {
      DirectShearProtocol test(parameters, &progress);
      result = test.run();
    }
    catch (const ConfigError& e)
    {
      fmt::print(stderr, "error: {}\n", e.what());
      return config_error;
    }
    catch (const SimulationError& e)
    {
      fmt::print(stderr, "\nerror: {}\nNo results were written.\n", e.what());
      return simulation_error;
    }
  }
  try
  {
    write_results(h5, result, o.overwrite);
    write_curves_csv(csv, result.curve, o.overwrite);
  }
  catch (const ResultsFileError& e)
  {
    fmt::print(stderr, "error: {}\n", e.what());
    return file_error;
  }
  const CurveSummary s = summarize_curve(result.curve);
  fmt::print("{}: {} particles, {} steps in {:.1f} s ({})\n", h5.string(), result.info.particle_count,
             result.info.steps, result.info.wall_seconds, result.info.status);
  if (s.has_shear)
    fmt::print("peak tau {:.2f} kPa at {:.2f} mm (tau/sigma_n {:.3f}), residual {:.2f} kPa, "
               "max contraction {:.3f} mm, max dilation {:.3f} mm\n",
               s.peak_shear_stress / 1e3, s.peak_displacement * 1e3, s.peak_stress_ratio,
               s.residual_shear_stress / 1e3, s.max_contraction * 1e3, s.max_dilation * 1e3);
  return result.info.status == "complete" ? ok : interrupted;
}
} // namespace

void add_run_command(CLI::App& app, int& exit_code)
{
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a direct shear test: generation, consolidation, shear");
  cmd->add_option("CONFIG", o->config, "TOML configuration (see resources/configs/)")->required();
  cmd->add_option("-o,--out", o->out, "Output directory for results.h5 and curves.csv (default results/<config name>)");
  cmd->add_option("-s,--set", o->overrides, "Override a parameter, key=value (repeatable), e.g. --set material.friction=0.5");
  cmd->add_flag("--overwrite", o->overwrite, "Replace existing results in the output directory");
  cmd->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores); same as --set solver.threads=N");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress line");
  cmd->footer(parameter_help() +
              "\nExit status: 0 complete, 1 bad configuration, 2 simulation diverged, 3 file problem, 130 interrupted (Ctrl-C: results so far are saved).");
  cmd->callback([o, &exit_code] { exit_code = run_test(*o); });
}
} // namespace shearbox::app
