#include "parallel/core_share.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

namespace shearbox
{
namespace
{
std::atomic<unsigned> concurrent_runs{1};
} // namespace

unsigned automatic_thread_count()
{
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1u, hardware / std::max(1u, concurrent_runs.load()));
}

ConcurrentRuns::ConcurrentRuns(unsigned runs) : previous_(concurrent_runs.exchange(std::max(1u, runs))) {}

ConcurrentRuns::~ConcurrentRuns() { concurrent_runs.store(previous_); }
} // namespace shearbox
