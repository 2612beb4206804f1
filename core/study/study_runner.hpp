#pragma once
// Runs the cases of a study over worker threads, each case into DIR/cases/<name>/ (case_runner),
// skipping the complete ones, continuing the half-done ones from their checkpoints, and going on
// when one fails.
#include "study/case_record.hpp"
#include "study/study_cases.hpp"

#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace shearbox
{
struct RunningCase
{
  std::string name;
  std::string stage;
  double fraction = 0.0; ///< of its shear displacement, 0 before the shear stage
};

struct StudyProgress
{
  std::size_t total = 0;    ///< cases this call is responsible for
  std::size_t complete = 0; ///< of them, found complete or completed now
  std::size_t failed = 0;
  std::vector<RunningCase> running;
  double elapsed_seconds = 0.0;
  double eta_seconds = -1.0; ///< < 0 until one case has finished in this call
};

struct StudyRunOptions
{
  std::filesystem::path out;
  int jobs = 1;             ///< cases at once
  int threads_per_case = 1; ///< solver.threads of each case (results do not depend on it)
  bool retry_failed = false;
  std::vector<std::size_t> only;       ///< these case indices (empty: all)
  const std::atomic<bool>* stop = nullptr; ///< set (e.g. by Ctrl-C): running cases save a checkpoint and end
  std::function<void(const StudyProgress&)> on_progress; ///< about once a second, from the calling thread
  std::function<void(const StudyCase&, const CaseRecord&)> on_case_end; ///< from the calling thread
};

struct CaseOutcome
{
  std::size_t index = 0;
  CaseRecord record;
  bool ran = false; ///< false: found complete (or failed) and left alone
};

/// The directory of case `c` under `out`.
std::filesystem::path case_directory(const std::filesystem::path& out, const StudyCase& c);

/// Runs the cases `options.only` (or all) and returns one outcome each, in index order. Cases
/// whose directory holds another configuration end as failed with that reason.
std::vector<CaseOutcome> run_study(const std::vector<StudyCase>& cases, const StudyRunOptions& options);
} // namespace shearbox
