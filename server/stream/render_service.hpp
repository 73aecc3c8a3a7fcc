// The frame loop: ONE render thread owns the Renderer (the GL context) and draws, earliest
// deadline first, every room that has viewers; an encoder pool turns each RGBA frame into one
// shared JPEG Frame. RGBA buffers are pooled so render and encode overlap without allocating.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "render/renderer.hpp"
#include "stream/frame.hpp"
#include "stream/room_registry.hpp"

namespace litstream::stream {

struct Metrics;

struct RenderServiceOptions {
  render::RendererOptions renderer;
  int encoder_threads = 2;
  int rgba_buffers = 3;          // frames in flight between render and encode
  std::size_t max_snapshots = 16;  // queued one-off frames before refusing
};

class RenderService {
 public:
  // Called on an encoder thread with the frame, or with null and the reason it failed.
  using SnapshotDone = std::function<void(FramePtr frame, const std::string& error)>;

  RenderService(RenderServiceOptions options, Metrics& metrics);
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  // Starts the render thread and the encoders; throws std::runtime_error when the renderer
  // cannot be created (the message says why).
  void start(RoomRegistry& rooms);
  // Finishes the frames in flight and stops every thread. Idempotent.
  void stop();
  // The schedule changed (new params, a viewer joined): re-evaluate at once.
  void wake();

  // One frame of `room` at animation time `t` (now when nullopt), through the render thread.
  // Returns false (and never calls `done`) when too many snapshots are queued.
  bool snapshot(std::shared_ptr<Room> room, std::optional<double> t, SnapshotDone done);
  std::future<FramePtr> snapshot(std::shared_ptr<Room> room, std::optional<double> t);

  const render::ContextInfo& info() const { return info_; }

 private:
  struct Snapshot {
    std::shared_ptr<Room> room;
    std::optional<double> t;
    SnapshotDone done;
  };
  struct EncodeJob {
    std::shared_ptr<Room> room;  // live frame of this room
    SnapshotDone done;           // or a snapshot
    RenderJob job;
    int buffer = -1;
    std::chrono::steady_clock::time_point render_start;
  };

  void render_loop(std::promise<void>& ready);
  void render_one(int buffer, std::shared_ptr<Room> room, RenderJob job, SnapshotDone done);
  void encode_loop();
  void release_buffer(int buffer);

  RenderServiceOptions options_;
  Metrics& metrics_;
  RoomRegistry* rooms_ = nullptr;
  render::ContextInfo info_;
  std::optional<render::Renderer> renderer_;  // lives on the render thread only

  std::mutex mutex_;  // the schedule: buffers, snapshots, wake generation
  std::condition_variable cv_;
  bool stopping_ = false;
  std::uint64_t wake_gen_ = 0;
  std::vector<render::RgbaFrame> buffers_;
  std::vector<int> free_buffers_;
  std::deque<Snapshot> snapshots_;

  std::mutex encode_mutex_;
  std::condition_variable encode_cv_;
  bool encode_stopping_ = false;
  std::deque<EncodeJob> encode_jobs_;

  std::thread render_thread_;
  std::vector<std::thread> encoders_;
  bool started_ = false;
};

}  // namespace litstream::stream
