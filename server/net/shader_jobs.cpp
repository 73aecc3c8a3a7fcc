#include "net/shader_jobs.hpp"

#include <exception>
#include <utility>

#include "log.hpp"

namespace litstream::net {

ShaderJobs::ShaderJobs(std::size_t max_queued)
    : max_queued_(max_queued), thread_([this] { run(); }) {}

ShaderJobs::~ShaderJobs() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

bool ShaderJobs::post(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || jobs_.size() >= max_queued_) return false;
    jobs_.push_back(std::move(job));
  }
  cv_.notify_all();
  return true;
}

void ShaderJobs::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    cv_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
    if (jobs_.empty()) return;  // stopping, nothing left
    auto job = std::move(jobs_.front());
    jobs_.pop_front();
    lock.unlock();
    try {
      job();
    } catch (const std::exception& e) {  // a job answers its own errors; this is a bug
      log::error("shader", std::string("a shader check failed unexpectedly: ") + e.what());
    }
    lock.lock();
  }
}

}  // namespace litstream::net
