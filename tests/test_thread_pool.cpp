// The thread pool's splits: a split by work gives each thread about the same weight, and the
// ranges cover every item exactly once, whatever the weights.
#include "parallel/core_share.hpp"
#include "parallel/thread_pool.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <numeric>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace shearbox;

TEST(ThreadPool, BalancedSplitEqualisesSkewedWork)
{
  ThreadPool pool(2);
  // The first quarter of the items carries three times the weight of the rest per item.
  const std::size_t n = 10000;
  std::vector<std::size_t> before(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    before[i + 1] = before[i] + (i < n / 4 ? 3 : 1);
  const auto bounds = pool.balanced_split(n, [&](std::size_t i) { return before[i]; });
  ASSERT_EQ(bounds.size(), 3u);
  EXPECT_EQ(bounds.front(), 0u);
  EXPECT_EQ(bounds.back(), n);
  const double first = double(before[bounds[1]]), second = double(before[n] - before[bounds[1]]);
  EXPECT_NEAR(first / second, 1.0, 1e-3);
  EXPECT_LT(bounds[1], n / 2); // a split by count would have put the boundary at n / 2
}

TEST(ThreadPool, SplitRangesCoverEveryItemOnce)
{
  ThreadPool pool(2);
  const std::size_t n = 5000;
  const auto bounds = pool.balanced_split(n, [](std::size_t i) { return i * i; });
  std::vector<int> visits(n, 0);
  pool.parallel_for_split(bounds,
                          [&](std::size_t begin, std::size_t end, unsigned)
                          {
                            for (std::size_t i = begin; i < end; ++i)
                              ++visits[i];
                          });
  EXPECT_EQ(std::accumulate(visits.begin(), visits.end(), 0), int(n));
  for (int v : visits)
    ASSERT_EQ(v, 1);
}

TEST(ThreadPool, AllCoresMeansThisTestsShareWhenSeveralRunAtOnce)
{
  const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
  EXPECT_EQ(ThreadPool(0).size(), hardware);
  {
    const ConcurrentRuns two(2);
    EXPECT_EQ(automatic_thread_count(), std::max(1u, hardware / 2));
    EXPECT_EQ(ThreadPool(0).size(), std::max(1u, hardware / 2));
    {
      const ConcurrentRuns many(4 * hardware);
      EXPECT_EQ(ThreadPool(0).size(), 1u); // never less than one
    }
    EXPECT_EQ(automatic_thread_count(), std::max(1u, hardware / 2));
    // Two runners of one job each, ended out of order: the count stays right.
    auto a = std::make_unique<ConcurrentRuns>(1);
    auto b = std::make_unique<ConcurrentRuns>(1);
    EXPECT_EQ(automatic_thread_count(), std::max(1u, hardware / 4));
    a.reset();
    EXPECT_EQ(automatic_thread_count(), std::max(1u, hardware / 3));
    b.reset();
  }
  EXPECT_EQ(ThreadPool(3).size(), 3u); // an explicit count is kept
  EXPECT_EQ(automatic_thread_count(), hardware);
}

TEST(ThreadPool, AnExceptionInAnyThreadReachesTheCallerAfterEveryThreadIsDone)
{
  ThreadPool pool(2);
  std::vector<int> done(4096, 0);
  for (unsigned failing : {0u, 1u})
  {
    EXPECT_THROW(pool.parallel_for(done.size(),
                                   [&](std::size_t b, std::size_t e, unsigned t)
                                   {
                                     for (std::size_t i = b; i < e; ++i)
                                       done[i] = 1;
                                     if (t == failing)
                                       throw std::runtime_error("thread failed");
                                   }),
                 std::runtime_error);
    EXPECT_EQ(std::count(done.begin(), done.end(), 1), std::ptrdiff_t(done.size()));
    std::fill(done.begin(), done.end(), 0);
  }
  // The pool goes on working.
  pool.parallel_for(done.size(), [&](std::size_t b, std::size_t e, unsigned)
                    { std::fill(done.begin() + std::ptrdiff_t(b), done.begin() + std::ptrdiff_t(e), 2); });
  EXPECT_EQ(std::count(done.begin(), done.end(), 2), std::ptrdiff_t(done.size()));
}
