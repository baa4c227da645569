// SPDX-License-Identifier: BSD-3-Clause
// Copyright (c) 2026 The ifs authors
// Bringing OpenNI2 up once per process, quietly.
#include <condition_variable>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

#include <OpenNI.h>

#include "oni_format.hpp"

namespace ifs::oni_detail {

std::string openni_error() {
  std::string s = openni::OpenNI::getExtendedError();
  std::string out;
  for (char c : s) {
    if (c == '\t') continue;
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  while (!out.empty() && out.front() == ' ') out.erase(out.begin());
  return out;
}

void ensure_openni() {
  // OpenNI2 counts initialize() calls; ifs holds one for the life of the process, so a caller
  // that initialises and shuts down OpenNI2 itself cannot pull it away from an open source.
  static std::once_flag once;
  static openni::Status status = openni::STATUS_ERROR;
  static std::string error;
  std::call_once(once, [] {
    openni::OpenNI::setLogConsoleOutput(false);
    openni::OpenNI::setLogFileOutput(false);
    status = openni::OpenNI::initialize();
    if (status != openni::STATUS_OK) error = openni_error();
    openni::OpenNI::setLogConsoleOutput(false);
    openni::OpenNI::setLogFileOutput(false);
  });
  if (status != openni::STATUS_OK)
    throw std::runtime_error("OpenNI2 failed to initialise" + (error.empty() ? std::string() : ": " + error));
}

namespace {

class PlaybackThread {
 public:
  static PlaybackThread& instance() {
    static PlaybackThread t;
    return t;
  }

  void run(const std::function<void()>& task) {
    if (std::this_thread::get_id() == worker_.get_id()) {
      task();
      return;
    }
    std::packaged_task<void()> job(task);
    std::future<void> done = job.get_future();
    {
      std::unique_lock<std::mutex> lock(mutex_);
      if (stop_) {  // during static destruction, after the thread has ended: run it here
        lock.unlock();
        task();
        return;
      }
      jobs_.push_back(std::move(job));
    }
    wake_.notify_one();
    done.get();
  }

  ~PlaybackThread() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    wake_.notify_one();
    worker_.join();
  }

  PlaybackThread(const PlaybackThread&) = delete;
  PlaybackThread& operator=(const PlaybackThread&) = delete;

 private:
  PlaybackThread() : worker_([this] { loop(); }) {}

  void loop() {
    for (;;) {
      std::packaged_task<void()> job;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        wake_.wait(lock, [this] { return stop_ || !jobs_.empty(); });
        if (jobs_.empty()) return;  // stopping
        job = std::move(jobs_.front());
        jobs_.pop_front();
      }
      job();
    }
  }

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::packaged_task<void()>> jobs_;
  bool stop_ = false;
  std::thread worker_;  // last: starts once the rest is built
};

}  // namespace

void run_on_playback_thread(const std::function<void()>& task) { PlaybackThread::instance().run(task); }

}  // namespace ifs::oni_detail
