#include "stream/link_meter.hpp"

namespace litstream::stream {

void LinkMeter::sent(std::size_t bytes, Clock::time_point now) {
  std::lock_guard lock(mutex_);
  roll_locked(now);
  ++window_frames_;
  window_bytes_ += bytes;
  ++last_.frames;
}

LinkMeter::Rates LinkMeter::rates(Clock::time_point now) const {
  std::lock_guard lock(mutex_);
  roll_locked(now);
  return last_;
}

ViewerReport LinkMeter::report(ViewerKind kind, Clock::time_point now) const {
  const Rates r = rates(now);
  ViewerReport report;
  report.kind = kind;
  report.fps = r.fps;
  report.bytes_per_second = r.bytes_per_second;
  report.frames_sent = r.frames;
  report.dropped = dropped_count();
  report.connected_seconds = std::chrono::duration<double>(now - connected_).count();
  return report;
}

void LinkMeter::roll_locked(Clock::time_point now) const {
  if (now - window_start_ < kWindow) return;
  const double seconds = std::chrono::duration<double>(now - window_start_).count();
  last_.fps = static_cast<double>(window_frames_) / seconds;
  last_.bytes_per_second = static_cast<double>(window_bytes_) / seconds;
  window_start_ = now;
  window_frames_ = 0;
  window_bytes_ = 0;
}

}  // namespace litstream::stream
