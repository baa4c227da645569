// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// OrderedPool: jobs run on worker threads, their results taken back in the order they were
// submitted (a frame stream's decoding and feature extraction, ahead of the selector).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include <ifs/core/error.hpp>

namespace ifs {

/// Runs submitted jobs on `threads` workers and gives their results back in submission order.
/// With 0 workers a job runs inside submit(), so results are the same whatever the thread
/// count; a job's exception is rethrown by the pop() that reaches it. The caller bounds the jobs
/// in flight (in_flight()). Not itself thread-safe: one thread submits and pops.
template <class Result>
class OrderedPool {
 public:
  explicit OrderedPool(unsigned threads) {
    for (unsigned i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  OrderedPool(const OrderedPool&) = delete;
  OrderedPool& operator=(const OrderedPool&) = delete;
  ~OrderedPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      closed_ = true;
      queue_.clear();  // jobs not started are dropped; started ones finish
    }
    ready_.notify_all();
    for (auto& t : workers_) t.join();
  }

  void submit(std::function<Result()> job) {
    auto slot = std::make_shared<Slot>();
    if (workers_.empty()) {
      run(*slot, job);
      slot->done = true;
      order_.push_back(std::move(slot));
      return;
    }
    std::lock_guard<std::mutex> lock(m_);
    order_.push_back(slot);
    queue_.push_back({std::move(slot), std::move(job)});
    ready_.notify_one();
  }

  /// Jobs submitted and not popped yet.
  std::size_t in_flight() const noexcept { return order_.size(); }

  /// The oldest job's result (waits for it); throws what the job threw. InvalidArgument when
  /// nothing is in flight.
  Result pop() {
    if (order_.empty()) throw InvalidArgument("OrderedPool::pop: no job in flight");
    std::shared_ptr<Slot> s = std::move(order_.front());
    order_.pop_front();
    if (!workers_.empty()) {
      std::unique_lock<std::mutex> lock(m_);
      done_.wait(lock, [&] { return s->done; });
    }
    if (s->error) std::rethrow_exception(s->error);
    return std::move(*s->result);
  }

 private:
  struct Slot {
    std::optional<Result> result;
    std::exception_ptr error;
    bool done = false;  // guarded by m_ when there are workers
  };
  struct Queued {
    std::shared_ptr<Slot> slot;
    std::function<Result()> job;
  };

  static void run(Slot& s, const std::function<Result()>& job) {
    try {
      s.result.emplace(job());
    } catch (...) {
      s.error = std::current_exception();
    }
  }

  void work() {
    for (;;) {
      Queued q;
      {
        std::unique_lock<std::mutex> lock(m_);
        ready_.wait(lock, [this] { return closed_ || !queue_.empty(); });
        if (queue_.empty()) return;
        q = std::move(queue_.front());
        queue_.pop_front();
      }
      run(*q.slot, q.job);
      {
        std::lock_guard<std::mutex> lock(m_);
        q.slot->done = true;
      }
      done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::deque<std::shared_ptr<Slot>> order_;  // submission order (the submitting thread's)
  std::mutex m_;
  std::condition_variable ready_, done_;
  std::deque<Queued> queue_;
  bool closed_ = false;
};

/// Runs body(0), ..., body(n - 1) on `pool` and waits for all of them; then rethrows the first
/// (lowest i) exception a call threw. The shape of Pipeline::parallel.
inline void parallel_for(OrderedPool<bool>& pool, std::size_t n, const std::function<void(std::size_t)>& body) {
  for (std::size_t i = 0; i < n; ++i)
    pool.submit([&body, i] {
      body(i);
      return true;
    });
  std::exception_ptr first;
  for (std::size_t i = 0; i < n; ++i) {
    try {
      pool.pop();
    } catch (...) {
      if (!first) first = std::current_exception();
    }
  }
  if (first) std::rethrow_exception(first);
}

}  // namespace ifs
