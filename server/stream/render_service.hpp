// The frame loop: ONE render thread owns the Renderer (the GL context) and draws, earliest
// deadline first, every room that has viewers; an encoder pool turns each RGBA frame into one
// shared JPEG Frame. RGBA buffers are pooled so render and encode overlap without allocating.
// A failing frame is counted, logged (rate-limited) and answered; a renderer that stops
// working is rebuilt on the render thread, and one that cannot be rebuilt for
// kRendererGiveUpAfter makes the server exit (render_recovery.hpp).
#pragma once

#include <chrono>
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
#include "stream/fault_injection.hpp"
#include "stream/frame.hpp"
#include "stream/render_recovery.hpp"
#include "stream/repeat_log_limiter.hpp"
#include "stream/room_registry.hpp"

namespace litstream::stream {

struct Metrics;

// The exit status of a server whose renderer could not be rebuilt (for its supervisor).
inline constexpr int kExitRendererGaveUp = 3;

// The renderer as /healthz tells it.
struct RendererHealth {
  RenderRecovery::State state = RenderRecovery::State::Ok;
  double failing_seconds = 0.0;  // since the first failure not followed by a good frame
  std::string last_error;        // of the renderer (not of one room's parameters)
  int rebuild_attempts = 0;      // since it started failing
  bool unhealthy = false;        // failing long enough for /healthz to answer 503
};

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
  // Called once on the render thread when the renderer cannot be rebuilt: the owner stops
  // the server and exits with kExitRendererGaveUp. If it has not stopped the service within
  // kGiveUpGrace, the process exits at once with that status.
  using GiveUp = std::function<void(const std::string& why)>;
  static constexpr std::chrono::seconds kGiveUpGrace{10};

  RenderService(RenderServiceOptions options, Metrics& metrics);
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  // Starts the render thread and the encoders; throws std::runtime_error when the renderer
  // cannot be created (the message says why) or LITSTREAM_FAULT_INJECT is not understood.
  // Without `give_up`, a renderer that cannot be rebuilt leaves every frame failing.
  void start(RoomRegistry& rooms, GiveUp give_up = {});
  // Finishes the frames in flight and stops every thread. Idempotent.
  void stop();
  // The schedule changed (new params, a viewer joined): re-evaluate at once.
  void wake();

  // One frame of `room` at animation time `t` (now when nullopt), through the render thread.
  // Returns false (and never calls `done`) when too many snapshots are queued.
  bool snapshot(std::shared_ptr<Room> room, std::optional<double> t, SnapshotDone done);
  std::future<FramePtr> snapshot(std::shared_ptr<Room> room, std::optional<double> t);

  render::ContextInfo info() const;  // of the current renderer (it may have been rebuilt)
  RendererHealth health() const;

 private:
  using Clock = std::chrono::steady_clock;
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

  // --- failures and recovery (render thread) ---
  void frame_failed(Room& room, FrameFailure failure, const std::string& error);
  void act(RenderRecovery::Action action);
  // Draws a small frame of default parameters and records whether it rendered; `next`: what
  // the recovery wants done then.
  bool probe(RenderRecovery::Action& next);
  void rebuild_renderer();
  void give_up();
  // Without a renderer: answer every queued snapshot with `why`, without drawing.
  void refuse_snapshots(std::unique_lock<std::mutex>& lock, const std::string& why);
  void log_limited(const std::string& line);
  void log_summaries(Clock::time_point now);
  void publish_health();  // health_mutex_ held: the renderer_failing gauge

  RenderServiceOptions options_;
  Metrics& metrics_;
  RoomRegistry* rooms_ = nullptr;
  std::optional<render::Renderer> renderer_;  // lives on the render thread only; empty while rebuilding
  GiveUp give_up_;
  FaultInjection faults_;            // render thread only
  RepeatLogLimiter log_limiter_;     // render thread only
  render::RgbaFrame probe_frame_;    // render thread only
  std::optional<Clock::time_point> gave_up_at_;  // render thread only

  mutable std::mutex health_mutex_;  // written by the render thread, read by /healthz
  render::ContextInfo info_;
  RenderRecovery recovery_;
  std::string last_error_;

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
