#include "stream/tile_feed.hpp"

#include <map>
#include <mutex>

#include "encode/jpeg_thumbnail.hpp"
#include "log.hpp"
#include "stream/room.hpp"

namespace litstream::stream {

namespace {
constexpr int kTileQuality = 70;
}  // namespace

struct TileFeed::Inner {
  // What the feed last made of a room, and when it last asked for a snapshot of it.
  struct Seen {
    std::uint64_t seq = 0;  // of the live frame the tile came from
    std::uint64_t version = 0;
    double time = -1.0;
    bool made = false;
    Clock::time_point made_at{};
    Clock::time_point asked_at{};
    bool asking = false;
  };

  explicit Inner(Ready r) : ready(std::move(r)) {}

  // A tile of `frame` (a live frame or a snapshot), handed to `ready`.
  void make(const std::string& room, const Frame& frame) {
    Tile tile;
    {
      std::lock_guard lock(mutex);
      if (stopped) return;
      try {
        encode::Thumbnail t =
            thumbnailer.make(frame.image.data(), frame.image.size(), kMaxWidth, kTileQuality);
        tile.jpeg = std::make_shared<const std::vector<std::uint8_t>>(std::move(t.jpeg));
        tile.width = t.width;
        tile.height = t.height;
      } catch (const std::exception& e) {
        log::warn("tiles", "room " + room + ": " + e.what());
        return;
      }
    }
    tile.room = room;
    tile.version = frame.version;
    tile.time = frame.time;
    ready(std::move(tile));
  }

  std::mutex mutex;  // seen, stopped and the thumbnailer (poll and snapshot answers)
  std::map<std::string, Seen, std::less<>> seen;
  encode::JpegThumbnailer thumbnailer;
  bool stopped = false;
  const Ready ready;
};

TileFeed::TileFeed(TakeSnapshot take_snapshot, Ready ready)
    : inner_(std::make_shared<Inner>(std::move(ready))), take_snapshot_(std::move(take_snapshot)) {}

TileFeed::~TileFeed() {
  std::lock_guard lock(inner_->mutex);
  inner_->stopped = true;  // a snapshot answering later makes nothing
}

void TileFeed::poll(const std::vector<std::shared_ptr<Room>>& rooms, Clock::time_point now) {
  for (const auto& room : rooms) {
    const FramePtr live = room->last_frame();
    const ParamsStatePtr state = room->state();
    const bool playing = state->params.animation.playing && state->params.animation.speed != 0.0;
    bool from_live = false;
    bool ask = false;
    {
      std::lock_guard lock(inner_->mutex);
      Inner::Seen& s = inner_->seen[room->name()];
      if (live && live->seq > s.seq) {
        s.seq = live->seq;
        from_live = true;
      } else {
        const bool out_of_date = !s.made || s.version != state->version ||
                                 (playing && now - s.made_at >= kSnapshotInterval);
        ask = out_of_date && !s.asking && now - s.asked_at >= kSnapshotInterval;
        if (ask) {
          s.asking = true;
          s.asked_at = now;
        }
      }
      if (from_live) {
        s.made = true;
        s.made_at = now;
        s.version = live->version;
      }
    }
    if (from_live) inner_->make(room->name(), *live);
    if (!ask) continue;
    std::weak_ptr<Inner> weak = inner_;
    const std::string name = room->name();
    const bool queued = take_snapshot_(room, [weak, name](FramePtr frame, const std::string&) {
      const auto inner = weak.lock();
      if (!inner) return;
      {
        std::lock_guard lock(inner->mutex);
        Inner::Seen& s = inner->seen[name];
        s.asking = false;
        if (frame) {
          s.made = true;
          s.made_at = Clock::now();
          s.version = frame->version;
        }
      }
      if (frame) inner->make(name, *frame);
    });
    if (!queued) {  // the render queue is full: try again on a later poll
      std::lock_guard lock(inner_->mutex);
      inner_->seen[name].asking = false;
    }
  }
  // Rooms that are gone are forgotten.
  std::lock_guard lock(inner_->mutex);
  std::erase_if(inner_->seen, [&rooms](const auto& kv) {
    for (const auto& r : rooms)
      if (r->name() == kv.first) return false;
    return true;
  });
}

}  // namespace litstream::stream
