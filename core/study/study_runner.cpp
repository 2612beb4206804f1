#include "study/study_runner.hpp"

#include "study/case_cost.hpp"
#include "study/case_runner.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/config.hpp"
#include "util/error.hpp"

#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

namespace shearbox
{
namespace fs = std::filesystem;

fs::path case_directory(const fs::path& out, const StudyCase& c) { return out / "cases" / c.name; }

namespace
{
/// One running case: its messages go to its log, its progress to the study's line.
class CaseObserver : public RunObserver
{
public:
  /// `stop`: the caller's request; `halt`: the study's own, when it ends on an error.
  CaseObserver(const fs::path& log, const std::atomic<bool>* stop, const std::atomic<bool>* halt)
    : log_(log, std::ios::app), stop_(stop), halt_(halt)
  {
  }
  void on_message(const std::string& text) override
  {
    std::lock_guard lock(mutex_);
    log_ << text << '\n';
    log_.flush();
  }
  void on_progress(const Progress& p) override
  {
    std::lock_guard lock(mutex_);
    latest_ = p;
  }
  bool stop_requested() override { return (stop_ != nullptr && stop_->load()) || halt_->load(); }
  RunningCase running(const std::string& name)
  {
    std::lock_guard lock(mutex_);
    RunningCase r{name, latest_.stage, 0.0};
    if (latest_.stage == "shear" && latest_.target_displacement > 0)
      r.fraction = std::clamp(latest_.shear_displacement / latest_.target_displacement, 0.0, 1.0);
    return r;
  }

private:
  std::mutex mutex_;
  std::ofstream log_;
  Progress latest_;
  const std::atomic<bool>* stop_;
  const std::atomic<bool>* halt_;
};

struct Slot // a case being run by a worker
{
  std::size_t index = 0;
  std::shared_ptr<CaseObserver> observer;
};

/// What makes two cases the same test: the resolved configuration and the outputs kept. A case
/// whose configuration cannot be resolved is like no other (it fails on its own).
std::string identity(const StudyCase& c, const ResolvedCase& resolved)
{
  if (!resolved.parameters)
    return fmt::format("case {} (invalid)", c.index);
  return to_toml(*resolved.parameters) + fmt::format("keep {} {} {}", c.keep.results, c.keep.curves, c.keep.snapshots);
}
} // namespace

std::vector<CaseOutcome> run_study(const std::vector<StudyCase>& cases, const StudyRunOptions& o)
{
  std::vector<std::size_t> todo = o.only;
  if (todo.empty())
    for (const StudyCase& c : cases)
      todo.push_back(c.index);
  std::map<std::size_t, ResolvedCase> resolved; // once for the whole call, read-only once the workers start
  for (std::size_t k : todo)
    resolved.emplace(k, resolve_case(cases.at(k)));
  std::vector<CaseOutcome> outcomes;
  std::vector<std::size_t> queue; // cases to run now
  StudyProgress progress;
  progress.total = todo.size();
  for (std::size_t k : todo)
  {
    const CaseFiles files(case_directory(o.out, cases.at(k)));
    CaseOutcome outcome{k, {}, false};
    auto record = read_case_outcome(files.record);
    bool another_configuration = false;
    // A finished case of another configuration (the study file was edited) is not this case:
    // refused, never taken for it and never overwritten.
    if (record && record->status == "complete")
    {
      if (std::string error = finished_case_mismatch(files, resolved.at(k)); !error.empty())
      {
        another_configuration = true;
        record->status = "failed";
        record->error = std::move(error);
        if (o.on_case_end)
          o.on_case_end(cases.at(k), *record);
      }
    }
    if (record && record->settled(o.retry_failed))
    {
      if (!another_configuration) // its place as the study file now gives it
        describe_case(cases.at(k), files);
      outcome.record = *record;
      progress.complete += record->status == "complete";
      progress.failed += record->status == "failed";
    }
    else
      queue.push_back(k);
    outcomes.push_back(outcome);
  }
  const auto outcome_of = [&](std::size_t k) -> CaseOutcome& {
    return *std::find_if(outcomes.begin(), outcomes.end(), [k](const CaseOutcome& x) { return x.index == k; });
  };
  // A case ended in this call (run, copied or failed with its source): its outcome, the counts, the caller.
  const auto ended_now = [&](std::size_t k, const CaseRecord& record) {
    CaseOutcome& x = outcome_of(k);
    x.record = record;
    x.ran = true;
    progress.complete += record.status == "complete";
    progress.failed += record.status == "failed";
    if (o.on_case_end)
      o.on_case_end(cases[k], record);
  };

  // A test the study holds twice runs once: the first of a configuration (or one found complete)
  // is its source, the others copy its results when it completes (from the calling thread).
  std::map<std::string, std::size_t> source_of;
  for (const CaseOutcome& x : outcomes)
    if (x.record.status == "complete")
      source_of.emplace(identity(cases.at(x.index), resolved.at(x.index)), x.index);
  std::map<std::size_t, std::vector<std::size_t>> copies; // source -> cases waiting for it
  const auto copy_from = [&](std::size_t k, std::size_t source) {
    CaseRecord record;
    try
    {
      // A copy shares its source's identity, so its configuration was resolved.
      record = copy_case(cases[k], resolved.at(k).parameters.value(), CaseFiles(case_directory(o.out, cases[source])),
                         CaseFiles(case_directory(o.out, cases[k])));
    }
    catch (const std::exception& e)
    {
      record.status = "failed";
      record.error = fmt::format("its results were to be copied from {}: {}", cases[source].name, e.what());
    }
    ended_now(k, record);
  };
  {
    std::vector<std::size_t> to_run;
    for (std::size_t k : queue)
    {
      const auto [it, first] = source_of.emplace(identity(cases[k], resolved.at(k)), k);
      if (first)
        to_run.push_back(k);
      else if (outcome_of(it->second).record.status == "complete")
        copy_from(k, it->second);
      else
        copies[it->second].push_back(k);
    }
    queue = std::move(to_run);
  }
  // On several cores the longest cases start first, so that the study does not end with one of
  // them running alone (an x2 case beside x3 ones takes five times as long).
  std::map<std::size_t, double> cost; // relative_cost of each case to run, for the order and the estimate
  for (std::size_t k : queue)
    cost[k] = resolved.at(k).parameters ? relative_cost(*resolved.at(k).parameters) : 0.0;
  if (o.jobs > 1)
    queue = costliest_first(std::move(queue), [&](std::size_t k) { return cost.at(k); });

  std::mutex mutex;
  std::atomic<bool> halt{false};
  std::condition_variable changed;
  std::size_t next = 0;
  std::vector<Slot> running;
  std::vector<std::pair<std::size_t, CaseRecord>> ended; // to report from the calling thread
  const auto started = std::chrono::steady_clock::now();
  auto worker = [&]
  {
    for (;;)
    {
      std::size_t k;
      std::shared_ptr<CaseObserver> observer;
      {
        std::lock_guard lock(mutex);
        if (next >= queue.size() || (o.stop && o.stop->load()) || halt)
          return;
        k = queue[next++];
        const CaseFiles files(case_directory(o.out, cases[k]));
        std::error_code ec;
        fs::create_directories(files.dir, ec);
        observer = std::make_shared<CaseObserver>(files.log, o.stop, &halt);
        running.push_back({k, observer});
      }
      const StudyCase& c = cases[k];
      const CaseFiles files(case_directory(o.out, c));
      CaseRecord record;
      try
      {
        const ResolvedCase& r = resolved.at(k);
        if (!r.parameters)
          throw ConfigError(r.error);
        Parameters p = *r.parameters;
        p.set("solver.threads", std::int64_t(o.threads_per_case));
        record = run_case(c, p, files, *observer);
      }
      catch (const std::exception& e) // the configuration, or a directory that is not this case's
      {
        record.status = "failed";
        record.error = e.what();
        observer->on_message("error: " + record.error);
        // Its directory may be another case's: write nothing into it.
      }
      std::lock_guard lock(mutex);
      std::erase_if(running, [k](const Slot& s) { return s.index == k; });
      ended.emplace_back(k, record);
      changed.notify_all();
    }
  };
  std::vector<std::thread> workers;
  // Whatever leaves this function (a callback that throws), the workers are stopped and joined
  // first: a running std::thread destroyed would end the program.
  struct JoinWorkers
  {
    std::vector<std::thread>& workers;
    std::atomic<bool>& halt;
    ~JoinWorkers()
    {
      halt = true; // running cases checkpoint and end, and no other starts
      for (std::thread& t : workers)
        if (t.joinable())
          t.join();
    }
  } join_workers{workers, halt};
  for (int j = 0; j < std::max(1, o.jobs) && j < static_cast<int>(queue.size()); ++j)
    workers.emplace_back(worker);

  double finished_cost = 0.0, finished_seconds = 0.0; // of the cases completed in this call
  for (;;)
  {
    std::vector<std::pair<std::size_t, CaseRecord>> to_report;
    bool done;
    double cost_left = 0.0, longest_left = 0.0; // of the cases not started and the rest of the running ones
    {
      std::unique_lock lock(mutex);
      changed.wait_for(lock, std::chrono::seconds(1));
      to_report.swap(ended);
      done = running.empty() && (next >= queue.size() || (o.stop && o.stop->load()));
      progress.running.clear();
      for (const Slot& s : running)
      {
        progress.running.push_back(s.observer->running(cases[s.index].name));
        const double rest = cost.at(s.index) * (1.0 - progress.running.back().fraction);
        cost_left += rest;
        longest_left = std::max(longest_left, rest);
      }
      for (std::size_t i = next; i < queue.size(); ++i)
      {
        cost_left += cost.at(queue[i]);
        longest_left = std::max(longest_left, cost.at(queue[i]));
      }
    }
    for (auto& [k, record] : to_report)
    {
      if (record.status == "complete")
      {
        finished_cost += cost.at(k);
        finished_seconds += record.wall_seconds;
      }
      ended_now(k, record);
      // The same test elsewhere in the study: its results, or its failure (an interrupted source
      // leaves them to the next run).
      if (const auto waiting = copies.find(k); waiting != copies.end() && record.status != "interrupted")
      {
        for (std::size_t d : waiting->second)
          if (record.status == "complete")
            copy_from(d, k);
          else
          {
            CaseRecord failed;
            failed.status = "failed";
            failed.error = fmt::format("the same configuration as {}, which failed: {}", cases[k].name, record.error);
            ended_now(d, failed);
          }
        copies.erase(waiting);
      }
    }
    progress.elapsed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    // The seconds a unit of cost took in the cases finished so far, times the cost left (copies of
    // a test the study holds twice cost nothing), shared by the jobs but no less than the longest
    // case left, which one job runs alone.
    if (finished_cost > 0.0)
      progress.eta_seconds = (finished_seconds / finished_cost) *
                             std::max(cost_left / double(std::max(1, o.jobs)), longest_left);
    if (o.on_progress)
      o.on_progress(progress);
    if (done)
      break;
  }
  return outcomes;
}
} // namespace shearbox
