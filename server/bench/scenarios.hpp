// The server sections of the bench: each starts its own `litstream serve` child (so its peak
// memory is its own) and measures it with WebSocket viewers on loopback.
#pragma once

#include <vector>

#include "bench/results.hpp"

namespace litstream::bench {

// End to end at each size: one viewer, stream.fps at the server's maximum.
std::vector<E2eResult> run_e2e(const BenchOptions& o, const std::vector<BareResult>& bare,
                               std::vector<SectionMemory>& memory);
// Change-to-frame latency at 640x480 / 30 fps.
LatencyResult run_latency(const BenchOptions& o, std::vector<SectionMemory>& memory);
// 1, 10, 50, 100 viewers of one room at 640x480 / 30 fps.
std::vector<CrowdPoint> run_fanout(const BenchOptions& o, std::vector<SectionMemory>& memory);
// 1, 4, 8, 16 rooms, one viewer each, at 640x480 / 30 fps; then the idle server.
std::vector<CrowdPoint> run_rooms_and_idle(const BenchOptions& o, IdleResult& idle,
                                           std::vector<SectionMemory>& memory);
// Browser rendering at 640x480 / 30 fps: one JPEG, one binary and one JSON frame-state viewer
// alone (bytes, server CPU); browser_viewers frame-state viewers of one room; change -> first
// frame state with its version.
BrowserResult run_browser(const BenchOptions& o, std::vector<SectionMemory>& memory);
// A class of class_rooms rooms, one viewer each that follows the class's render setting, at
// 640x480 / 30 fps: drawn by the server, then after POST /api/class/render {"render":"browser"}.
ClassRenderResult run_class_render(const BenchOptions& o, std::vector<SectionMemory>& memory);
// Quality per link: one room at 640x480 / 30 fps, a viewer behind 2 Mbit/s + 40 ms and one
// behind 10 Mbit/s + 20 ms (the pacing relay) beside an unshaped one; the tiers' encode cost;
// then a drag from the 2 Mbit/s viewer and the still after it.
LinksResult run_links(const BenchOptions& o, std::vector<SectionMemory>& memory);
// The cost of one more viewer (scale_scenario.cpp): scale_browser browser-mode viewers across
// rooms, then scale_jpeg JPEG viewers of one room, each point a fresh server and epoll viewers.
ScaleResult run_scale(const BenchOptions& o);
// A room's own shader: PUT -> answer and -> first frame with it at 640x480 (shader_applies
// runs); then a watched room's rate while 8 other watched rooms each apply a new shader every
// 2 s (shader_load_seconds), beside its rate before.
ShaderResult run_shader(const BenchOptions& o, std::vector<SectionMemory>& memory);

}  // namespace litstream::bench
