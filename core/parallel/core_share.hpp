#pragma once
// How many threads "all cores" (solver.threads = 0) means when several tests run at once in one
// process (a study runner, a gap diagnosis): each gets its share of the cores, not all of them.
namespace shearbox
{
/// Threads for a pool asked for "all cores": the hardware threads divided by the tests running at
/// once (at least 1).
unsigned automatic_thread_count();

/// While alive, `runs` tests share the cores: automatic_thread_count() is the hardware threads /
/// runs. Nestable; the previous share returns at the end.
class ConcurrentRuns
{
public:
  explicit ConcurrentRuns(unsigned runs);
  ~ConcurrentRuns();
  ConcurrentRuns(const ConcurrentRuns&) = delete;
  ConcurrentRuns& operator=(const ConcurrentRuns&) = delete;

private:
  unsigned previous_;
};
} // namespace shearbox
