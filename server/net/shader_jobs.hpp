// One worker thread for the shader checks of PUT /api/rooms/{room}/shader, so that running
// glslangValidator (tens of milliseconds, seconds at its deadline) never holds an I/O thread.
// A bounded queue: a check beyond it is refused (the caller answers 503). mutex_ guards the
// queue and the stop flag.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>

namespace litstream::net {

class ShaderJobs {
 public:
  explicit ShaderJobs(std::size_t max_queued = 8);
  ~ShaderJobs();  // runs what is queued, then joins
  ShaderJobs(const ShaderJobs&) = delete;
  ShaderJobs& operator=(const ShaderJobs&) = delete;

  // Queues `job` for the worker; false when max_queued wait already, or stopping.
  bool post(std::function<void()> job);

 private:
  void run();

  const std::size_t max_queued_;
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::thread thread_;  // last: starts once the rest is made
};

}  // namespace litstream::net
