#include "net/process_cpu.hpp"

#include <sys/resource.h>

namespace litstream::net {

namespace {
double seconds(const timeval& t) { return static_cast<double>(t.tv_sec) + t.tv_usec / 1e6; }
}  // namespace

ProcessCpu::ProcessCpu() { readings_.push_back(read_now()); }

ProcessCpu::Reading ProcessCpu::read_now() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);  // every thread of the process
  return {Clock::now(), seconds(usage.ru_utime) + seconds(usage.ru_stime)};
}

ProcessCpu::Sample ProcessCpu::sample() {
  const Reading now = read_now();
  std::lock_guard lock(mutex_);
  // Keep the newest reading at least kWindow old and everything after it: the next sample
  // averages from there.
  while (readings_.size() > 1 && now.at - readings_[1].at >= kWindow) readings_.pop_front();
  const Reading& from = readings_.front();
  readings_.push_back(now);
  const double span = std::chrono::duration<double>(now.at - from.at).count();
  if (span <= 0.0) return {};
  return {(now.cpu_s - from.cpu_s) / span, span};
}

}  // namespace litstream::net
