// The teacher's grid (docs/classroom.md): a small picture of each room. It is made from the
// room's latest frame, scaled down with TurboJPEG's DCT scaling and encoded again (the room is
// never rendered for it), whenever that frame moved on. A room whose frames do not move on by
// themselves (nobody watches, or every viewer draws in the browser) gets a snapshot instead, at
// most once a second and only while its picture is out of date (new parameters, or a running
// animation). One feed per teacher connection, alive only while it is open.
// poll() runs on one thread; snapshot answers come on an encoder thread: thread safe.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "stream/render_types.hpp"

namespace litstream::stream {

class Room;

class TileFeed {
 public:
  using Clock = std::chrono::steady_clock;
  struct Tile {
    std::string room;
    std::shared_ptr<const std::vector<std::uint8_t>> jpeg;
    int width = 0;
    int height = 0;
    std::uint64_t version = 0;  // params version of the picture
    double time = 0.0;          // its animation time
  };
  // Called on poll()'s thread or an encoder thread; must not block.
  using Ready = std::function<void(Tile tile)>;

  static constexpr int kMaxWidth = 160;
  static constexpr std::chrono::seconds kSnapshotInterval{1};

  // Asks for a frame of the room now (RenderService::snapshot); false when it cannot be queued.
  using TakeSnapshot = std::function<bool(std::shared_ptr<Room> room, SnapshotDone done)>;

  TileFeed(TakeSnapshot take_snapshot, Ready ready);
  ~TileFeed();
  TileFeed(const TileFeed&) = delete;
  TileFeed& operator=(const TileFeed&) = delete;

  // One look at each room: a tile now from a newer live frame, or a snapshot asked for.
  void poll(const std::vector<std::shared_ptr<Room>>& rooms, Clock::time_point now = Clock::now());

 private:
  struct Inner;  // shared with the snapshot answers, which may outlive the feed
  std::shared_ptr<Inner> inner_;
  const TakeSnapshot take_snapshot_;
};

}  // namespace litstream::stream
