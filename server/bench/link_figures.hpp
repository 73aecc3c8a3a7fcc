// The links section's figures from what its viewers recorded (the tier of each frame, when it
// came) and the small tier's cost made both ways the issue names, measured in this process.
#pragma once

#include <string>
#include <vector>

#include "bench/results.hpp"
#include "bench/ws_viewer.hpp"

namespace litstream::bench {

// The frames that arrived in [joined, end): fps from joined + 2 s, tier changes, settling.
LinkViewer summarize_link(std::string link, const std::vector<Viewer::Arrival>& frames,
                          Clock::time_point joined, Clock::time_point end);

// The full JPEG decoded to RGBA, then `rounds` times each: the full encode, a 2x2 box downscale
// + encode, and a decode at 1/2 by DCT scaling + encode (at the small tier's quality).
SmallTierCost measure_small_tier(const std::string& full_jpeg, int quality, int rounds);

}  // namespace litstream::bench
