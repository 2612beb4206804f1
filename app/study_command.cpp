// shearbox study FILE --out DIR: the cases of a study file over the cores (--jobs), over the ranks
// of an MPI job (mpirun -np N shearbox study ...), or one case per batch-array task (--case K);
// resumable, a failed case reported and the others run on. See docs/studies.md.
#include "commands.hpp"
#include "whole_number_check.hpp"
#include "error_exit_code.hpp"
#include "folder_lock.hpp"
#include "study_progress_line.hpp"

#include "study/case_record.hpp"
#include "study/case_runner.hpp"
#include "study/study_cases.hpp"
#include "study/study_index.hpp"
#include "study/study_runner.hpp"
#include "util/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <mutex>
#include <optional>
#include <thread>

#include <unistd.h>

#ifdef SHEARBOX_HAVE_MPI
#include <mpi.h>
#endif

namespace shearbox::app
{
namespace
{
namespace fs = std::filesystem;
std::atomic<bool> stop_study{false};
extern "C" void on_study_interrupt(int) { stop_study.store(true); }

struct StudyOptions
{
  std::string file;
  std::string out;
  int jobs = 0;
  int threads = 0;
  std::vector<std::size_t> only;
  bool list = false;
  bool retry_failed = false;
  bool quiet = false;
};

/// Rank and size of the MPI job this process belongs to, {0, 1} outside one. MPI is initialised
/// only when a launcher started us (its environment says so), so a plain `shearbox study` never
/// waits for an MPI runtime.
struct Ranks
{
  int rank = 0, size = 1;
  bool mpi = false;
  Ranks()
  {
#ifdef SHEARBOX_HAVE_MPI
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE"})
      if (std::getenv(v) != nullptr)
        mpi = true;
    if (mpi)
    {
      MPI_Init(nullptr, nullptr);
      MPI_Comm_rank(MPI_COMM_WORLD, &rank);
      MPI_Comm_size(MPI_COMM_WORLD, &size);
    }
#endif
  }
  void barrier() const
  {
#ifdef SHEARBOX_HAVE_MPI
    if (mpi)
      MPI_Barrier(MPI_COMM_WORLD);
#endif
  }
  /// The worst exit code of all ranks.
  int worst(int code) const
  {
#ifdef SHEARBOX_HAVE_MPI
    if (mpi)
    {
      int all = code;
      MPI_Allreduce(&code, &all, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
      return all;
    }
#endif
    return code;
  }
  ~Ranks()
  {
#ifdef SHEARBOX_HAVE_MPI
    if (mpi)
      MPI_Finalize();
#endif
  }
  Ranks(const Ranks&) = delete;
  Ranks& operator=(const Ranks&) = delete;
};

int run_study_command(const StudyOptions& o)
{
  StudySpec spec;
  std::vector<StudyCase> cases;
  // A suspicious value (a unit slip, a cap too slow for the shear) and the cases that have it.
  std::vector<std::pair<std::string, std::vector<std::size_t>>> warnings;
  try
  {
    spec = load_study(o.file);
    cases = expand_cases(spec);
    for (const StudyCase& c : cases) // every case's configuration is checked before any runs
      for (const std::string& w : case_parameters(c).unit_warnings())
      {
        if (!o.only.empty() && std::find(o.only.begin(), o.only.end(), c.index) == o.only.end())
          continue; // a batch task warns of its own cases
        auto it = std::find_if(warnings.begin(), warnings.end(), [&](const auto& x) { return x.first == w; });
        if (it == warnings.end())
          it = warnings.insert(warnings.end(), {w, {}});
        it->second.push_back(c.index);
      }
  }
  catch (...)
  {
    return error_exit_code();
  }
  for (std::size_t k : o.only)
    if (k >= cases.size())
    {
      fmt::print(stderr, "error: --case {}: the study has cases 0 to {} (see --list)\n", k, cases.size() - 1);
      return config_error;
    }
  const fs::path out = o.out.empty() ? fs::path("results") / spec.name : fs::path(o.out);

  if (o.list)
  {
    for (const StudyCase& c : cases)
    {
      const CaseFiles files(out / "cases" / c.name);
      const auto record = read_case_outcome(files.record);
      std::string status = record ? record->status : "pending";
      if (record && record->status == "complete") // as a run would judge it
        if (!finished_case_mismatch(files, resolve_case(c)).empty())
          status = "complete for another configuration (a run refuses it)";
      fmt::print("{:4d}  {:<60} {}\n", c.index, c.name, status);
    }
    return ok;
  }

  const Ranks ranks;
  if (ranks.rank == 0)
    for (const auto& [w, which] : warnings)
      fmt::print(stderr, "warning: {} ({})\n", w,
                 which.size() == cases.size() ? std::string("every case")
                 : which.size() == 1          ? fmt::format("case {} {}", which.front(), cases[which.front()].name)
                                              : fmt::format("cases {}", fmt::join(which, ", ")));
  std::vector<std::size_t> mine;
  for (const StudyCase& c : cases)
    if (c.index % std::size_t(ranks.size) == std::size_t(ranks.rank) &&
        (o.only.empty() || std::find(o.only.begin(), o.only.end(), c.index) != o.only.end()))
      mine.push_back(c.index);
  const int cores = std::max(1, int(std::thread::hardware_concurrency()));
  StudyRunOptions run;
  run.out = out;
  run.jobs = o.jobs > 0 ? o.jobs : std::max(1, ranks.mpi ? 1 : cores);
  // No more jobs than cases left to run, so that a resumed study gives them the cores.
  std::size_t left = 0;
  for (std::size_t k : mine)
  {
    const auto record = read_case_outcome(out / "cases" / cases.at(k).name / "status.toml");
    left += !record || !record->settled(o.retry_failed);
  }
  run.jobs = std::min(run.jobs, static_cast<int>(std::max<std::size_t>(1, left)));
  run.threads_per_case = o.threads > 0 ? o.threads : std::max(1, (ranks.mpi ? 1 : cores) / run.jobs);
  run.retry_failed = o.retry_failed;
  run.only = mine;
  run.stop = &stop_study;
  const std::string who = ranks.mpi ? fmt::format("[rank {}] ", ranks.rank) : std::string();
  std::mutex index_mutex;
  StudyIndex index(out, fs::absolute(o.file).string(), cases);
  const bool terminal = isatty(STDERR_FILENO) != 0 && !ranks.mpi;
  auto last_line = std::chrono::steady_clock::now() - std::chrono::hours(1);
  bool line_open = false;
  const auto end_line = [&]
  {
    if (line_open)
      fmt::print(stderr, "\n");
    line_open = false;
  };
  run.on_progress = [&](const StudyProgress& p)
  {
    const auto now = std::chrono::steady_clock::now();
    if (o.quiet || (!terminal && now - last_line < std::chrono::seconds(30)))
      return;
    last_line = now;
    if (terminal)
    {
      fmt::print(stderr, "\r\033[K[study] {}", progress_line(p));
      line_open = true;
    }
    else
      fmt::print(stderr, "{}[study] {}\n", who, progress_line(p));
  };
  run.on_case_end = [&](const StudyCase& c, const CaseRecord& r)
  {
    end_line();
    if (r.status == "complete")
      fmt::print(stderr, "{}case {} {}: complete{} in {}, peak tau/sigma_n {:.3f} at {:.2f} mm, residual {:.3f}\n", who,
                 c.index, c.name, r.warnings.empty() ? "" : " (warned: see its log.txt)", duration(r.wall_seconds),
                 r.summary.peak_stress_ratio, 1e3 * r.summary.peak_displacement, r.summary.residual_stress_ratio);
    else if (r.status == "failed")
      fmt::print(stderr, "{}case {} {}: FAILED: {}\n", who, c.index, c.name, r.error);
    else
      fmt::print(stderr, "{}case {} {}: {} (continues from its checkpoint next time)\n", who, c.index, c.name, r.status);
    if (!ranks.mpi) // under MPI, rank 0 writes the index once every rank is done
    {
      const std::lock_guard lock(index_mutex);
      try
      {
        index.write();
      }
      catch (const ResultsFileError& e)
      {
        fmt::print(stderr, "warning: {}\n", e.what());
      }
      catch (const std::filesystem::filesystem_error& e) // the index is rewritten at the next case's end
      {
        fmt::print(stderr, "warning: the study index could not be written: {}\n", e.what());
      }
    }
  };

  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
  {
    fmt::print(stderr, "error: cannot create output directory {}: {}\n", out.string(), ec.message());
    return file_error;
  }
  // One study at a time into a folder: two would refuse or pool each other's cases. The tasks of
  // a batch array (--case) share the folder, as MPI ranks do (rank 0 holds the lock for them); a
  // file system without locks (some cluster mounts) runs unlocked, with a warning.
  int locked = ok;
  std::optional<FolderLock> lock;
  if (ranks.rank == 0)
  {
    lock.emplace(out / "study.lock", !o.only.empty());
    if (lock->refuses(out, "study"))
      locked = file_error;
  }
  if (ranks.worst(locked) != ok) // every rank stops, not only rank 0
    return file_error;
  if (ranks.rank == 0) // the index of the study as it is now, before a case ends (a report may read it)
    try
    {
      index.write();
    }
    catch (const std::exception& e)
    {
      fmt::print(stderr, "warning: the study index could not be written: {}\n", e.what());
    }
  std::signal(SIGINT, on_study_interrupt);
  std::signal(SIGTERM, on_study_interrupt);
  std::signal(SIGHUP, on_study_interrupt);
  if (!o.quiet && ranks.rank == 0)
    fmt::print(stderr, "study {}: {} cases{}, {} at a time, {} thread(s) each, into {}\n", spec.name, cases.size(),
               ranks.mpi ? fmt::format(" over {} ranks", ranks.size) : std::string(), run.jobs,
               run.threads_per_case, out.string());
  // A rank with no case of its own (more ranks than cases) runs none: an empty `only` means all.
  const std::vector<CaseOutcome> outcomes = mine.empty() ? std::vector<CaseOutcome>{} : run_study(cases, run);
  end_line();
  int code = ok;
  std::size_t failed = 0, unfinished = 0;
  for (const CaseOutcome& c : outcomes)
  {
    failed += c.record.status == "failed";
    unfinished += c.record.status != "complete" && c.record.status != "failed";
  }
  if (failed > 0)
    code = simulation_error;
  if (unfinished > 0 || stop_study.load())
    code = interrupted;
  ranks.barrier();
  code = ranks.worst(code);
  if (ranks.rank == 0)
  {
    try
    {
      index.write();
    }
    catch (...)
    {
      return error_exit_code();
    }
    if (!o.quiet)
      fmt::print(stderr, "{}: index in {} and {}\n",
                 code == ok ? (o.only.empty() ? "every case is complete" : "the cases asked for are complete")
                 : code == interrupted ? "stopped; run the same command again to continue"
                                       : "some cases failed (see above and study.csv); the others are complete",
                 (out / "study.json").string(), (out / "study.csv").string());
  }
  return code;
}
} // namespace

void add_study_command(CLI::App& app, int& exit_code)
{
  auto o = std::make_shared<StudyOptions>();
  CLI::App* cmd = app.add_subcommand("study", "Run the cases of a study file (a grid, named cases, seeds) over the cores, resumable");
  cmd->add_option("FILE", o->file, "Study file (see resources/studies/ and docs/studies.md)")->required();
  cmd->add_option("-o,--out", o->out, "Output directory: cases/<name>/ for each case, study.json and study.csv (default results/<study name>)");
  cmd->add_option("-j,--jobs", o->jobs, "Cases run at once (default: the number of cores; 1 per rank under MPI)")
    ->check(CLI::Range(1, 1024));
  cmd->add_option("-t,--threads", o->threads, "Solver threads of each case (default: cores / jobs; results do not depend on it)")
    ->check(CLI::Range(1, 1024));
  cmd->add_option("--case", o->only, "Run only case K (repeatable): one case per batch-array task, e.g. --case $SLURM_ARRAY_TASK_ID")
    ->delimiter(',')
    ->check(whole_number_check());
  cmd->add_flag("--list", o->list, "Print the cases (index, name, status in --out) and exit");
  cmd->add_flag("--retry-failed", o->retry_failed, "Run failed cases again (normally they are reported and left alone)");
  cmd->add_flag("-q,--quiet", o->quiet, "Only the line of each case that ends");
  cmd->footer("A study stopped by Ctrl-C, kill or a power cut continues where it stopped when run again with the same "
              "--out: complete cases are kept, half-done ones continue from their checkpoints.\n"
              "Under MPI (mpirun -np N shearbox study FILE --out DIR) rank r runs the cases K with K mod N = r and "
              "rank 0 writes the index.\n"
              "Exit status: 0 every case complete, 1 bad study file, 2 a case failed, 3 file problem, 130 interrupted.");
  cmd->callback([o, &exit_code] { exit_code = run_study_command(*o); });
}
} // namespace shearbox::app
