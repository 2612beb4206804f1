#pragma once
// How many threads "all cores" (solver.threads = 0) means when several tests run at once in one
// process (a study runner, a gap diagnosis): each gets its share of the cores, not all of them.
namespace shearbox
{
/// Threads for a pool asked for "all cores": the hardware threads divided by the tests declared
/// to run at once (at least 1).
unsigned automatic_thread_count();

/// While alive, declares `runs` tests running at once (a study runner with N jobs holds one
/// guard of N). Declarations add up, whatever order guards are made and destroyed in; with none,
/// a test has all the cores.
class ConcurrentRuns
{
public:
  explicit ConcurrentRuns(unsigned runs);
  ~ConcurrentRuns();
  ConcurrentRuns(const ConcurrentRuns&) = delete;
  ConcurrentRuns& operator=(const ConcurrentRuns&) = delete;

private:
  unsigned runs_;
};
} // namespace shearbox
