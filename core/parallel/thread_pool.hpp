#pragma once
// A fork-join pool of std::threads for the per-step loops. Work is split statically into one
// contiguous range per thread, so which thread computes an item never changes a result: every
// item's value depends only on its inputs, and reductions are done in a fixed order by the caller.
// (std::thread rather than OpenMP so ThreadSanitizer sees every synchronisation.)
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

namespace shearbox
{
class ThreadPool
{
public:
  /// `threads` = total threads including the caller; 0 = this test's share of the cores
  /// (automatic_thread_count()).
  explicit ThreadPool(unsigned threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  [[nodiscard]] unsigned size() const { return unsigned(workers_.size()) + 1; }

  /// Calls fn(begin, end, thread) on a split of [0, n) into equal counts. Small n runs on the
  /// caller alone.
  template <class F>
  void parallel_for(std::size_t n, F&& fn)
  {
    std::vector<std::size_t> bounds(size() + 1);
    for (unsigned t = 0; t <= size(); ++t)
      bounds[t] = n * t / size();
    parallel_for_split(bounds, std::forward<F>(fn));
  }

  /// Calls fn(bounds[t], bounds[t + 1], t) for each thread t: the caller chooses the split (e.g.
  /// by work per item). `bounds` has size() + 1 entries, from 0 to the item count.
  template <class F>
  void parallel_for_split(const std::vector<std::size_t>& bounds, F&& fn)
  {
    const std::size_t n = bounds.back();
    if (size() == 1 || n < min_parallel || bounds.size() != size() + 1)
    {
      fn(std::size_t(0), n, 0u);
      return;
    }
    auto body = [&](unsigned t)
    {
      if (bounds[t] < bounds[t + 1])
        fn(bounds[t], bounds[t + 1], t);
    };
    run(&body, [](const void* ctx, unsigned t) { (*static_cast<const decltype(body)*>(ctx))(t); });
  }

  /// Splits [0, n) into size() ranges of about equal total weight; weight_before(i) is the summed
  /// weight of items 0 .. i-1 (a prefix sum, nondecreasing, weight_before(0) = 0).
  template <class W>
  [[nodiscard]] std::vector<std::size_t> balanced_split(std::size_t n, W&& weight_before) const
  {
    std::vector<std::size_t> bounds(size() + 1, n);
    bounds[0] = 0;
    const double total = double(weight_before(n));
    std::size_t i = 0;
    for (unsigned t = 1; t < size(); ++t)
    {
      const double target = total * t / size();
      while (i < n && double(weight_before(i)) < target)
        ++i;
      bounds[t] = i;
    }
    return bounds;
  }

  /// Tells the core a spin-wait is going on (x86 `pause`, some 10-50 ns: lets the other
  /// hyper-thread run and saves power); a no-op elsewhere.
  static void relax_cpu()
  {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
  }

  /// Below this many items the hand-off costs more than it saves. Measured (2026-12-17, 2 cores,
  /// nothing else running): the teaching demo's 1 536 grains run in 34.9 s on 2 threads against
  /// 63.4 s on 1, the x3 test's 729 in 116 s against 165 s; bit-identical curves.
  static constexpr std::size_t min_parallel = 512;

private:
  using Trampoline = void (*)(const void*, unsigned);
  /// Runs the task on every thread; rethrows the first exception any of them threw.
  void run(const void* ctx, Trampoline call);
  void wait_for_workers();
  void keep_first_failure(std::exception_ptr failure);
  void worker_loop(unsigned index);

  std::vector<std::thread> workers_;
  const void* task_ctx_ = nullptr;
  Trampoline task_call_ = nullptr;
  std::atomic<std::uint64_t> generation_{0};
  std::atomic<unsigned> pending_{0};
  std::atomic<unsigned> sleeping_{0}; ///< workers blocked in wait(): only then is a wake-up needed
  std::atomic<bool> caller_sleeping_{false}; ///< the caller blocked in wait_for_workers()
  std::atomic<bool> stopping_{false};
  std::mutex failure_mutex_;
  std::exception_ptr failure_; ///< the first exception of the current task
};
} // namespace shearbox
