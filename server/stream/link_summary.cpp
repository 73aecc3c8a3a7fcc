#include "stream/link_summary.hpp"

#include <tuple>

namespace litstream::stream {

bool is_behind(const ViewerReport& viewer, double room_fps) {
  return viewer.fps + 1.0 < kBehindShare * room_fps ||
         (viewer.rtt_seconds && *viewer.rtt_seconds > kSlowRttSeconds);
}

std::optional<LinkSummary> summarize_links(const std::vector<ViewerReport>& viewers,
                                           double room_fps) {
  if (viewers.empty()) return std::nullopt;
  // Worse: behind, then fewer frames, then a longer round trip.
  const auto badness = [room_fps](const ViewerReport& v) {
    return std::make_tuple(is_behind(v, room_fps), -v.fps, v.rtt_seconds.value_or(0.0));
  };
  const ViewerReport* worst = &viewers.front();
  LinkSummary s;
  s.viewers = viewers.size();
  for (const auto& v : viewers) {
    if (is_behind(v, room_fps)) ++s.behind;
    if (badness(v) > badness(*worst)) worst = &v;
  }
  s.fps = worst->fps;
  s.rtt_seconds = worst->rtt_seconds;
  return s;
}

}  // namespace litstream::stream
