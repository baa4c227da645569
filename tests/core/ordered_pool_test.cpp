// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <ifs/core/error.hpp>
#include <ifs/core/ordered_pool.hpp>

namespace ifs {
namespace {

// Jobs that finish in the reverse of their order (the first sleeps longest) still come back
// in submission order, on any number of workers.
TEST(OrderedPool, GivesResultsInSubmissionOrderWhateverOrderTheyFinishIn) {
  for (unsigned workers : {0u, 1u, 2u, 4u}) {
    OrderedPool<int> pool(workers);
    for (int i = 0; i < 6; ++i)
      pool.submit([i] {
        std::this_thread::sleep_for(std::chrono::milliseconds(2 * (6 - i)));
        return i * i;
      });
    EXPECT_EQ(pool.in_flight(), 6u);
    std::vector<int> got;
    while (pool.in_flight() > 0) got.push_back(pool.pop());
    EXPECT_EQ(got, (std::vector<int>{0, 1, 4, 9, 16, 25})) << workers << " workers";
  }
}

TEST(OrderedPool, RunsJobsConcurrentlyOnItsWorkers) {
  OrderedPool<int> pool(2);
  std::atomic<int> running{0}, most{0};
  for (int i = 0; i < 2; ++i)
    pool.submit([&] {
      const int now = ++running;
      for (int seen = most.load(); now > seen && !most.compare_exchange_weak(seen, now);) {
      }
      // Wait (bounded) for the other job to start: on two workers both run at once.
      for (int k = 0; k < 2000 && most.load() < 2; ++k) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      --running;
      return 0;
    });
  pool.pop();
  pool.pop();
  EXPECT_EQ(most.load(), 2);
}

TEST(OrderedPool, WithoutWorkersAJobRunsInsideSubmit) {
  OrderedPool<int> pool(0);
  bool ran = false;
  pool.submit([&] {
    ran = true;
    return 1;
  });
  EXPECT_TRUE(ran);
  EXPECT_EQ(pool.pop(), 1);
}

// A job's exception reaches the caller at that job's turn: the results before it are intact,
// and the jobs after it still run.
TEST(OrderedPool, RethrowsAJobsExceptionAtItsTurn) {
  for (unsigned workers : {0u, 2u}) {
    OrderedPool<int> pool(workers);
    pool.submit([] { return 1; });
    pool.submit([]() -> int { throw InputError("frame-000001.color.jpg", "cannot decode image"); });
    pool.submit([] { return 3; });
    EXPECT_EQ(pool.pop(), 1);
    EXPECT_THROW(pool.pop(), InputError);
    EXPECT_EQ(pool.pop(), 3);
  }
}

TEST(OrderedPool, PopWithNothingInFlightIsAnError) {
  OrderedPool<int> pool(1);
  EXPECT_THROW(pool.pop(), InvalidArgument);
}

// Destroyed with jobs still queued: those not started are dropped, the running ones finish.
TEST(OrderedPool, CanBeDestroyedWithJobsInFlight) {
  std::atomic<int> ran{0};
  {
    OrderedPool<int> pool(1);
    for (int i = 0; i < 50; ++i)
      pool.submit([&] {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        return ++ran;
      });
  }
  EXPECT_LT(ran.load(), 50);
}

}  // namespace
}  // namespace ifs
