// The room's worst link, for the teacher's tile ("1 of 2 viewers at 6 fps, RTT 180 ms"): how
// many viewers fall behind the room's own frame rate or wait long for their pongs, and the
// numbers of the worst of them (or of the slowest, when none does). Pure.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "stream/viewer_report.hpp"

namespace litstream::stream {

// Behind: fewer frames than this share of the room's, with one frame a second of slack (a
// still room sends about one), or a round trip longer than kSlowRttSeconds.
constexpr double kBehindShare = 0.8;
constexpr double kSlowRttSeconds = 0.15;

struct LinkSummary {
  std::size_t viewers = 0;
  std::size_t behind = 0;
  double fps = 0.0;                   // the worst viewer's
  std::optional<double> rtt_seconds;  // the worst viewer's (none: MJPEG, or no pong yet)
};

bool is_behind(const ViewerReport& viewer, double room_fps);
// nullopt when the room has no viewer that reports.
std::optional<LinkSummary> summarize_links(const std::vector<ViewerReport>& viewers,
                                           double room_fps);

}  // namespace litstream::stream
