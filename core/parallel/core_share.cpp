#include "parallel/core_share.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

namespace shearbox
{
namespace
{
std::atomic<unsigned> declared_runs{0};
} // namespace

unsigned automatic_thread_count()
{
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  return std::max(1u, hardware / std::max(1u, declared_runs.load()));
}

ConcurrentRuns::ConcurrentRuns(unsigned runs) : runs_(std::max(1u, runs)) { declared_runs += runs_; }

ConcurrentRuns::~ConcurrentRuns() { declared_runs -= runs_; }
} // namespace shearbox
