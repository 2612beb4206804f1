// shearbox run CONFIG: one direct shear test, written to DIR/results.h5 and DIR/curves.csv, with a
// checkpoint in DIR/checkpoint.h5 every output.checkpoint_interval seconds to continue it from
// (--resume) after Ctrl-C, kill -9 or a power cut.
#include "commands.hpp"
#include "error_exit_code.hpp"
#include "folder_lock.hpp"
#include "terminal_progress.hpp"

#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "io/results_file.hpp"
#include "measure/curve_summary.hpp"
#include "protocol/direct_shear_protocol.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <memory>

namespace shearbox::app
{
namespace
{
namespace fs = std::filesystem;
std::atomic<bool> interrupt_requested{false};

extern "C" void on_interrupt(int) { interrupt_requested.store(true); }

struct RunOptions
{
  std::string config;
  std::string out;
  std::vector<std::string> overrides;
  bool overwrite = false;
  bool resume = false;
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

/// The files of one run's output directory.
struct RunFiles
{
  fs::path results, curves, checkpoint;
  explicit RunFiles(const fs::path& dir)
    : results(dir / "results.h5"), curves(dir / "curves.csv"), checkpoint(dir / "checkpoint.h5")
  {
  }
};

/// Why the existing files in the output directory stop this run, or "".
std::string refuse_existing(const RunFiles& files, const RunOptions& o)
{
  if (o.overwrite)
    return {};
  if (o.resume)
  {
    // Resuming replaces what the interrupted run wrote, never a finished result.
    if (fs::exists(files.results))
    {
      try
      {
        if (read_results(files.results).info.status == "complete")
          return fmt::format("{} holds a complete run; pass --overwrite to replace it",
                             files.results.string());
      }
      catch (const ResultsFileError&)
      {
        // An unreadable result of the interrupted run: the resumed one replaces it.
      }
    }
    return {};
  }
  for (const fs::path& f : {files.results, files.curves})
    if (fs::exists(f))
      return fmt::format("{} already exists; pass --overwrite to replace it or --out to choose "
                         "another directory",
                         f.string());
  if (fs::exists(files.checkpoint))
    return fmt::format("{} holds a checkpoint of an unfinished run: continue it with --resume, or "
                       "pass --overwrite to start afresh",
                       files.checkpoint.string());
  return {};
}

/// Reads the checkpoint to continue and checks it belongs to this configuration.
RunCheckpoint checkpoint_to_resume(const RunFiles& files, const Parameters& requested)
{
  if (!fs::exists(files.checkpoint))
    throw ResultsFileError(fmt::format(
      "no checkpoint to resume in {} (the run finished, or stopped before its first checkpoint: "
      "one is written every output.checkpoint_interval seconds and at Ctrl-C, none when it is 0)",
      files.checkpoint.parent_path().string()));
  RunCheckpoint c = read_checkpoint(files.checkpoint);
  const std::vector<std::string> differ = differing_parameters(c.parameters, requested);
  if (!differ.empty())
    throw ConfigError(fmt::format("the checkpoint in {} is of another configuration ({}); resume "
                                  "with the configuration and --set options that started it",
                                  files.checkpoint.string(), fmt::join(differ, "; ")));
  // These change no result, so the continued run may take the new values.
  c.parameters.set("solver.threads", requested.value("solver.threads"));
  c.parameters.set("output.checkpoint_interval", requested.value("output.checkpoint_interval"));
  return c;
}

int run_test(const RunOptions& o)
{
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
  catch (...)
  {
    return error_exit_code();
  }

  const fs::path dir = o.out.empty() ? fs::path("results") / fs::path(o.config).stem() : fs::path(o.out);
  const RunFiles files(dir);
  if (const std::string why = refuse_existing(files, o); !why.empty())
  {
    fmt::print(stderr, "error: {}\n", why);
    return file_error;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec)
  {
    fmt::print(stderr, "error: cannot create output directory {}: {}\n", dir.string(), ec.message());
    return file_error;
  }
  // One run at a time into a folder, and a folder it can write into, both known before the run:
  // two runs started at once would both pass the check above and one result would be lost.
  FolderLock lock(dir / "run.lock", false);
  lock.remove_at_end(); // the folder keeps only the results
  if (lock.refuses(dir, "run"))
    return file_error;
  if (const std::string why = refuse_existing(files, o); !why.empty()) // again: one may have ended meanwhile
  {
    fmt::print(stderr, "error: {}\n", why);
    return file_error;
  }

  std::signal(SIGINT, on_interrupt);
  std::signal(SIGTERM, on_interrupt);
  std::signal(SIGHUP, on_interrupt); // a closed terminal or a dropped connection: a checkpoint too
  RunResult result;
  {
    TerminalProgress progress(o.quiet, &interrupt_requested);
    std::unique_ptr<DirectShearProtocol> test;
    try
    {
      if (o.resume)
      {
        RunCheckpoint c = checkpoint_to_resume(files, parameters);
        parameters = c.parameters;
        progress.on_message(fmt::format("continuing from {}: step {}, {} stage", files.checkpoint.string(),
                                        c.state.step, stage_name(c.progress.stage)));
        try
        {
          test = std::make_unique<DirectShearProtocol>(std::move(c), &progress);
        }
        catch (const ResultsFileError& e) // the content does not fit: name the file
        {
          throw ResultsFileError(fmt::format("{}: {}", files.checkpoint.string(), e.what()));
        }
      }
      else
      {
        test = std::make_unique<DirectShearProtocol>(parameters, &progress);
        // A new run replaces an unfinished one's checkpoint only when asked (refuse_existing
        // above), and only once it is sure to start: a run refused here leaves it as it was.
        if (o.overwrite)
          fs::remove(files.checkpoint);
      }
    }
    catch (...)
    {
      return error_exit_code();
    }
    const double interval = parameters.real("output.checkpoint_interval");
    auto save_checkpoint = [&](const DirectShearProtocol& t)
    {
      try
      {
        write_checkpoint(files.checkpoint, t.checkpoint());
      }
      catch (const ResultsFileError& e)
      {
        progress.on_message(fmt::format("warning: {} (the run goes on)", e.what()));
      }
    };
    auto last_checkpoint = std::chrono::steady_clock::now();
    if (interval > 0)
      test->set_chunk_callback(
        [&](const DirectShearProtocol& t)
        {
          const auto now = std::chrono::steady_clock::now();
          if (std::chrono::duration<double>(now - last_checkpoint).count() < interval)
            return;
          save_checkpoint(t);
          last_checkpoint = std::chrono::steady_clock::now();
        });
    try
    {
      result = test->run();
    }
    catch (const SimulationError& e)
    {
      fmt::print(stderr, "\nerror: {}\nNo results were written.\n", e.what());
      return simulation_error;
    }
    catch (const std::exception& e) // out of memory, or a fault of shearbox's own
    {
      fmt::print(stderr, "\nerror: the run stopped: {}\nNo results were written.\n", e.what());
      return simulation_error;
    }
    // An interrupted run can be continued from where it stopped.
    if (result.info.status != "complete" && interval > 0)
      save_checkpoint(*test);
  }
  try
  {
    write_results(files.results, result, true);
    write_curves_csv(files.curves, result.curve, true);
    if (result.info.status == "complete")
      fs::remove(files.checkpoint, ec);
  }
  catch (...)
  {
    return error_exit_code();
  }
  const CurveSummary s = summarize_curve(result.curve);
  fmt::print("{}: {} particles, {} steps in {:.1f} s ({})\n", files.results.string(),
             result.info.particle_count, result.info.steps, result.info.wall_seconds, result.info.status);
  if (s.has_shear)
    fmt::print("peak tau {:.2f} kPa at {:.2f} mm (tau/sigma_n {:.3f}), residual {:.2f} kPa, "
               "max contraction {:.3f} mm, max dilation {:.3f} mm\n",
               s.peak_shear_stress / 1e3, s.peak_displacement * 1e3, s.peak_stress_ratio,
               s.residual_shear_stress / 1e3, s.max_contraction * 1e3, s.max_dilation * 1e3);
  if (result.info.status != "complete" && fs::exists(files.checkpoint))
    fmt::print("continue it with: shearbox run {} --out {} --resume\n", o.config, dir.string());
  return result.info.status == "complete" ? ok : interrupted;
}
} // namespace

void add_run_command(CLI::App& app, int& exit_code)
{
  auto o = std::make_shared<RunOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a direct shear test: generation, consolidation, shear");
  cmd->add_option("CONFIG", o->config, "TOML configuration (see resources/configs/)")->required();
  cmd->add_option("-o,--out", o->out, "Output directory for results.h5, curves.csv and checkpoint.h5 (default results/<config name>)");
  cmd->add_option("-s,--set", o->overrides, "Override a parameter, key=value (repeatable), e.g. --set material.friction=0.5; a number may carry a unit of its dimension (--set test.normal_stress=80kPa); a bare number is SI");
  cmd->add_flag("--overwrite", o->overwrite, "Replace existing results (and any checkpoint) in the output directory");
  cmd->add_flag("--resume", o->resume, "Continue the run from DIR/checkpoint.h5 (same configuration and --set options); the result is bit-identical to an uninterrupted run");
  cmd->add_option("-j,--threads", o->threads, "Worker threads (0 = all cores); same as --set solver.threads=N");
  cmd->add_flag("-q,--quiet", o->quiet, "No progress line");
  cmd->footer(parameter_help() +
              "\nExit status: 0 complete, 1 bad configuration, 2 simulation diverged, 3 file problem, 130 interrupted (Ctrl-C: the results so far are saved, and a checkpoint unless output.checkpoint_interval = 0).");
  cmd->callback([o, &exit_code] { exit_code = run_test(*o); });
}
} // namespace shearbox::app
