// Steps the bench's server sections share: the server's arguments, a viewer joining and
// configuring its room, and one measuring window over a set of viewers.
#pragma once

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bench/results.hpp"
#include "bench/server_child.hpp"
#include "bench/ws_viewer.hpp"

namespace litstream::bench {

using json = nlohmann::json;

double seconds_between(Clock::time_point a, Clock::time_point b);
void sleep_s(double s);
// --max-fps, --max-rooms and --max-viewers for a section's server.
std::vector<std::string> server_args(const BenchOptions& o, int max_rooms = 24);
// The stream.fps maximum the server accepts (its --max-fps), from /api/schema.
int server_max_fps(const ServerChild& server, int fallback);
std::string room_ws(const std::string& room);  // "/api/rooms/ROOM/ws"
// Waits for the handshake and the first params message (the room's state on joining).
void join(Viewer& v, Clock::duration timeout = std::chrono::seconds(10));
// Sends a params patch as a viewer would; returns its version once a frame with it arrived.
std::uint64_t configure(Viewer& v, const json& patch,
                        Clock::duration timeout = std::chrono::seconds(10));
json stream_patch(int w, int h, int fps, int quality);  // the size, rate and quality, playing
std::string with_stderr(const std::string& what, const ServerChild& server);
double warmup_seconds(const BenchOptions& o);
// Measures every viewer over one window; fills fps, CPU and memory of `p`. Returns the window.
std::pair<Clock::time_point, Clock::time_point> measure_window(
    const BenchOptions& o, const ServerChild& server,
    const std::vector<std::shared_ptr<Viewer>>& viewers, CrowdPoint& p);

}  // namespace litstream::bench
