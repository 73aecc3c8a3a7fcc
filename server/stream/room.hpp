// A room: one scene with versioned parameters, an animation clock, its viewers and its latest
// frame. Thread safe. Also holds the render schedule the RenderScheduler reads (at most
// stream.fps per room, at once on a change, nothing while paused and unchanged).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "params/param_table.hpp"
#include "stream/animation_clock.hpp"
#include "stream/subscriber.hpp"
#include "stream/tier.hpp"
#include "stream/token.hpp"

namespace litstream::stream {

struct Metrics;

// What the render thread needs to draw one frame of a room.
struct RenderJob {
  ParamsStatePtr state;
  double time = 0.0;
  std::uint64_t seq = 0;
  // Who wants it, when it was claimed: a viewer of JPEG frames (then render and encode), one
  // of frame states (then build one), one of JSON frame states (then build that form too).
  bool pixels = true;
  bool states = false;
  bool json_states = false;
  ShaderStatePtr shader{};  // the room's shader (null: the lecture's)
  // The JPEG tiers its viewers take (Subscriber::frame_tier) and what the frame is for.
  TierSet tiers{};
  FrameRole role = FrameRole::Live;
};

// What a room starts with besides its parameters (restored or created rooms).
struct RoomInit {
  std::uint64_t version = 1;        // params version of the initial parameters
  std::optional<TokenHash> token;   // set: only this token (or the admin's) may write
  bool locked = false;              // only the admin may write (the teacher locked it)
  std::string spotlight;            // the room its viewers are shown ("": their own)
  std::function<void()> on_change;  // after every accepted parameter change (persistence)
  // Who the class's teacher wants to draw (ClassRenders).
  RenderChoice render = RenderChoice::Server;
  ShaderState shader;  // its own shader texts, if any, and their version (restored rooms)
};

class Room {
 public:
  using Clock = std::chrono::steady_clock;
  using Wake = std::function<void()>;  // tells the render thread the schedule changed

  Room(std::string name, const params::ParamTable& table, Metrics& metrics, Wake wake,
       const params::Params& initial = {}, RoomInit init = {});
  ~Room();
  Room(const Room&) = delete;
  Room& operator=(const Room&) = delete;

  const std::string& name() const { return name_; }
  bool is_protected() const { return token_.has_value(); }
  const std::optional<TokenHash>& token_hash() const { return token_; }
  bool token_matches(std::string_view candidate) const;  // constant time; false if unprotected

  // Locked: only the admin may change the parameters. The spotlight: the room whose scene the
  // viewers are shown now. A change goes to every viewer (Subscriber::on_class_state) and, for
  // the lock, to the saved state; false when nothing changed.
  bool locked() const { return locked_.load(std::memory_order_relaxed); }
  stream::ClassState class_state() const;
  bool set_locked(bool locked);
  bool set_spotlight(const std::string& room);
  bool set_render(RenderChoice render);  // the class's render setting (ClassRenders)
  // Viewers that take JPEG frames now (ViewMode::Server): the server draws for them.
  std::size_t server_viewers() const;

  // Viewer slots (admission control, before the viewer subscribes): false when `limit`
  // (0: none) are taken. Every admitted viewer calls release_slot() once.
  bool try_take_slot(std::size_t limit);
  void release_slot();
  // The room was deleted: every viewer is told (Subscriber::on_room_closed), no new ones join.
  void close();
  bool closed() const;

  // The frame budget's share for this room (frames per second; <= 0: no cap).
  void set_fps_cap(double fps) { fps_cap_.store(fps, std::memory_order_relaxed); }
  double fps_cap() const { return fps_cap_.load(std::memory_order_relaxed); }
  // What the room would render without a budget: stream.fps while watched and playing,
  // 1 while watched and still, 0 unwatched.
  double demand_fps() const;
  ParamsStatePtr state() const;
  // When the parameters last changed (nullopt: not since the room was made or restored).
  std::optional<Clock::time_point> last_change() const;

  // Computes the new parameters from the current ones under the room's lock; if `change`
  // throws (params::ParamError), nothing changes. Otherwise bumps the version, re-renders at
  // once and sends the new state to every viewer. Returns the new state.
  ParamsStatePtr update(const std::function<params::Params(const params::Params&)>& change);

  // The room's shader (never null), and a new one: its own texts (nullopt: the lecture's file),
  // checked and built by the caller. Bumps the shader's version, re-renders at once, tells
  // every viewer (Subscriber::on_shader) and saves. Returns the new state.
  ShaderStatePtr shader() const;
  ShaderStatePtr set_shader(shader::SceneShader sources);
  // The last change of the room's shader that was refused (a bad source), kept until the next
  // one applies (set_shader): when, and its first error (cut at 300 bytes). The teacher's tile
  // shows it; it is not saved.
  struct ShaderRefusal {
    std::chrono::system_clock::time_point at;
    std::string error;
  };
  void shader_refused(std::string first_error);
  std::optional<ShaderRefusal> shader_refusal() const;
  // The watchdog, after each frame drawn with the room's own shader `version`: the frame took
  // `seconds` against the room's budget (1 / stream.fps). After kWatchdogFrames frames in a
  // row over kWatchdogFactor times the budget, the room goes back to the lecture's shader as
  // set_shader({}) does, the new state's `fallback` saying why: that state, else null.
  static constexpr double kWatchdogFactor = 4.0;
  static constexpr int kWatchdogFrames = 3;
  ShaderStatePtr shader_frame(std::uint64_t version, double seconds, double budget);
  // Back to the lecture's shader as set_shader({}) does, `why` in the new state's `fallback`.
  ShaderStatePtr fall_back(std::string why);
  // A frame with the room's own shader is in the renderer since then (the stuck-frame
  // monitor's: ServerState::fall_back_hung); nullopt: none.
  void own_frame_begun(Clock::time_point at);
  void own_frame_ended();
  std::optional<Clock::time_point> own_frame_since() const;

  // A viewer joins: it gets the parameters, the room's own shader if it has one, and the
  // current frame at once when one matching the current version exists; otherwise a render
  // is scheduled now.
  void subscribe(const std::shared_ptr<Subscriber>& viewer);
  void unsubscribe(const Subscriber* viewer);
  std::size_t viewers() const;
  // What each viewer reports of its link (Subscriber::report), in the order they joined:
  // the list is copied under the lock and asked outside it.
  std::vector<ViewerReport> viewer_reports() const;

  double animation_time(Clock::time_point now = Clock::now()) const;
  double fps() const;  // frames published in the last full second
  FramePtr last_frame() const;

  // --- render service side ---
  // When the next live frame is due (nullopt: nothing to do: no viewers, or paused and unchanged).
  std::optional<Clock::time_point> next_due(Clock::time_point now) const;
  // Claims the next live frame if it is due at `now`.
  std::optional<RenderJob> begin_render(Clock::time_point now);
  // Parameters and time for a one-off frame (snapshot); t = nullopt means "now".
  RenderJob snapshot_job(std::optional<double> t) const;
  // An encoded live frame: becomes the room's latest and goes to every viewer. Frames older
  // than the latest are dropped (reason "stale"); viewers get frames in seq order even when
  // two encoder threads publish at once.
  void publish(FramePtr frame);
  // A frame state of a live frame: goes to every browser-mode viewer. `frame_follows`: the
  // JPEG of the same frame comes through publish() too (the frame is counted once).
  void publish_state(FrameStatePtr state, bool frame_follows);
  // Draw the picture again even if nothing changed (the renderer was rebuilt, or a viewer
  // switched between JPEG frames and frame states and needs one of its new kind now).
  void redraw();

  // Frames of this room that fail to render, in a row (gauge litstream_rooms_render_failing).
  struct RenderFailure {
    std::string error;  // the latest failure's reason
    Clock::time_point since;
    std::uint64_t frames = 0;
  };
  // A frame of this room failed; when it is the first in a row, every viewer is told once
  // (Subscriber::on_render_error) and true is returned.
  bool render_failed(const std::string& error);
  // A frame of this room rendered: the failures it ends, if any.
  std::optional<RenderFailure> render_ok();
  std::optional<RenderFailure> render_failure() const;

 private:
  std::optional<Clock::time_point> due_locked(Clock::time_point now) const;
  // The viewers still alive, appended to `out`: called under the lock, told outside it.
  void live_viewers_locked(std::vector<std::shared_ptr<Subscriber>>& out) const;
  bool watched_locked() const;                                // any viewer alive
  void tell_class_state(std::unique_lock<std::mutex>& lock);  // to every viewer, unlocked
  ClassState class_state_locked() const;                      // under the lock
  void count_published_locked(Clock::time_point now);         // for fps()
  void mark_dirty_locked(Clock::time_point now);              // the picture must be drawn again
  double tokens_at(Clock::time_point now, double fps) const;  // the bucket refilled up to now
  ParamsStatePtr make_state(std::uint64_t version, const params::Params& p) const;
  double rate_locked() const;                    // stream.fps, capped by the frame budget
  FrameRole role_locked(Clock::time_point now);  // of the frame begun now (ends a drag's still)
  // Installs `next` as the shader (under `lock`), then tells the viewers (unlocked).
  ShaderStatePtr replace_shader(std::unique_lock<std::mutex>& lock, ShaderState next);

  const std::string name_;
  const params::ParamTable& table_;
  Metrics& metrics_;
  const Wake wake_;
  const std::optional<TokenHash> token_;
  const std::function<void()> on_change_;
  std::atomic<double> fps_cap_{0.0};
  std::atomic<std::size_t> slots_{0};
  std::atomic<bool> locked_{false};             // written under mutex_, read anywhere
  std::atomic<Clock::rep> own_frame_since_{0};  // 0: no frame with its own shader in progress

  // Lock order: publish_mutex_, then mutex_, then a viewer's own. publish_mutex_ is held from
  // the stale check to the end of the hand-off, so that a frame cannot reach the viewers after
  // a newer one that another encoder thread published meanwhile.
  std::mutex publish_mutex_;
  mutable std::mutex mutex_;
  ParamsStatePtr state_;
  ShaderStatePtr shader_;
  std::optional<ShaderRefusal> shader_refusal_;
  int slow_frames_ = 0;        // the watchdog's: frames in a row over its limit
  double slow_fastest_ = 0.0;  // the quickest of them, seconds
  AnimationClock clock_;
  std::vector<std::weak_ptr<Subscriber>> viewers_;
  FramePtr last_frame_;
  bool closed_ = false;
  std::string spotlight_;
  RenderChoice render_ = RenderChoice::Server;
  std::optional<Clock::time_point> last_change_;
  // A drag (docs/performance.md): paused, and a change came within kDragInterval of the one
  // before. Its frames are FrameRole::Interactive; the still follows at still_at_.
  bool dragging_ = false;
  std::optional<Clock::time_point> still_at_;
  std::optional<RenderFailure> failure_;
  std::uint64_t next_seq_ = 1;
  // Render schedule: a token bucket (rate stream.fps, burst 2) so a change renders at once yet
  // the room never exceeds its fps for long; `dirty`: the picture must be redrawn.
  bool dirty_ = true;
  Clock::time_point dirty_since_;
  Clock::time_point last_render_{};
  double tokens_ = 2.0;
  Clock::time_point tokens_at_{};
  // fps over the last full second
  Clock::time_point fps_window_start_{};
  int fps_window_count_ = 0;
  double fps_ = 0.0;
};

}  // namespace litstream::stream
