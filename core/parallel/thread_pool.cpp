#include "parallel/thread_pool.hpp"

#include "parallel/core_share.hpp"

#include <utility>

namespace shearbox
{
ThreadPool::ThreadPool(unsigned threads)
{
  if (threads == 0)
    threads = automatic_thread_count();
  for (unsigned i = 1; i < threads; ++i)
    workers_.emplace_back([this, i] { worker_loop(i); });
}

ThreadPool::~ThreadPool()
{
  stopping_.store(true);
  generation_.fetch_add(1, std::memory_order_release);
  generation_.notify_all();
  for (std::thread& w : workers_)
    w.join();
}

void ThreadPool::run(const void* ctx, Trampoline call)
{
  task_ctx_ = ctx;
  task_call_ = call;
  pending_.store(unsigned(workers_.size()), std::memory_order_relaxed);
  // The release on generation_ publishes task_ctx_/task_call_ to the workers.
  generation_.fetch_add(1, std::memory_order_seq_cst);
  if (sleeping_.load(std::memory_order_seq_cst) > 0)
    generation_.notify_all();
  // An exception from any thread is rethrown here once every worker is done with the task (the
  // task lives on this thread's stack).
  try
  {
    call(ctx, 0);
  }
  catch (...)
  {
    keep_first_failure(std::current_exception());
  }
  wait_for_workers();
  if (failure_)
    std::rethrow_exception(std::exchange(failure_, nullptr));
}

void ThreadPool::keep_first_failure(std::exception_ptr failure)
{
  const std::lock_guard lock(failure_mutex_);
  if (!failure_)
    failure_ = std::move(failure);
}

void ThreadPool::wait_for_workers()
{
  // Spin for some 0.1 ms (a step's threads finish within microseconds of each other: sleeping and
  // waking costs more than that), then sleep until the last worker is done. Not longer: with more
  // threads than free cores the worker may be waiting for this very core.
  for (int spin = 0; spin < 4000; ++spin)
  {
    if (pending_.load(std::memory_order_acquire) == 0)
      return;
    relax_cpu();
  }
  caller_sleeping_.store(true, std::memory_order_seq_cst);
  for (unsigned left = pending_.load(std::memory_order_seq_cst); left != 0;
       left = pending_.load(std::memory_order_seq_cst))
    pending_.wait(left, std::memory_order_seq_cst);
  caller_sleeping_.store(false, std::memory_order_relaxed);
}

void ThreadPool::worker_loop(unsigned index)
{
  std::uint64_t seen = 0;
  for (;;)
  {
    std::uint64_t now = generation_.load(std::memory_order_acquire);
    // Spin for some 0.5 ms (the next step's loop follows within microseconds), then sleep.
    for (int spin = 0; now == seen && spin < 10000; ++spin)
    {
      relax_cpu();
      now = generation_.load(std::memory_order_acquire);
    }
    while (now == seen)
    {
      sleeping_.fetch_add(1, std::memory_order_seq_cst);
      generation_.wait(seen, std::memory_order_seq_cst);
      sleeping_.fetch_sub(1, std::memory_order_seq_cst);
      now = generation_.load(std::memory_order_acquire);
    }
    seen = now;
    if (stopping_.load())
      return;
    try
    {
      task_call_(task_ctx_, index);
    }
    catch (...)
    {
      keep_first_failure(std::current_exception());
    }
    // Waking the caller is a system call: only made when it has gone to sleep.
    if (pending_.fetch_sub(1, std::memory_order_seq_cst) == 1 &&
        caller_sleeping_.load(std::memory_order_seq_cst))
      pending_.notify_one();
  }
}
} // namespace shearbox
