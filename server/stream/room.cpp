#include "stream/room.hpp"

#include <algorithm>
#include <cstdio>
#include <utility>

#include "params/param_json.hpp"
#include "protocol/messages.hpp"
#include "stream/metrics.hpp"

namespace litstream::stream {

namespace {
constexpr double kBurst = 2.0;
// Changes closer than this while paused are a drag (more than 5 a second); the full-quality
// still follows kStillAfter after the last of them.
constexpr auto kDragInterval = std::chrono::milliseconds(200);
constexpr auto kStillAfter = std::chrono::milliseconds(150);
}  // namespace

Room::Room(std::string name, const params::ParamTable& table, Metrics& metrics, Wake wake,
           const params::Params& initial, RoomInit init)
    : name_(std::move(name)), table_(table), metrics_(metrics), wake_(std::move(wake)),
      token_(std::move(init.token)), on_change_(std::move(init.on_change)), locked_(init.locked) {
  const auto now = Clock::now();
  state_ = make_state(std::max<std::uint64_t>(1, init.version), initial);
  init.shader.version = std::max<std::uint64_t>(1, init.shader.version);
  shader_ = std::make_shared<const ShaderState>(std::move(init.shader));
  clock_ = AnimationClock(now);
  clock_.set(initial.animation.playing, initial.animation.speed, now);
  dirty_since_ = now;
  tokens_at_ = now;
  fps_window_start_ = now;
  spotlight_ = std::move(init.spotlight);
  render_ = init.render;
}

Room::~Room() {
  if (failure_) metrics_.rooms_render_failing.fetch_sub(1, std::memory_order_relaxed);
}

void Room::live_viewers_locked(std::vector<std::shared_ptr<Subscriber>>& out) const {
  for (const auto& w : viewers_)
    if (auto s = w.lock()) out.push_back(std::move(s));
}

bool Room::watched_locked() const {
  return std::any_of(viewers_.begin(), viewers_.end(), [](const auto& w) { return !w.expired(); });
}

void Room::count_published_locked(Clock::time_point now) {
  ++fps_window_count_;
  const double window = std::chrono::duration<double>(now - fps_window_start_).count();
  if (window >= 1.0) {
    fps_ = fps_window_count_ / window;
    fps_window_count_ = 0;
    fps_window_start_ = now;
  }
}

void Room::mark_dirty_locked(Clock::time_point now) {
  if (!dirty_) dirty_since_ = now;
  dirty_ = true;
}

double Room::tokens_at(Clock::time_point now, double fps) const {
  return std::min(kBurst, tokens_ + std::chrono::duration<double>(now - tokens_at_).count() * fps);
}

ParamsStatePtr Room::make_state(std::uint64_t version, const params::Params& p) const {
  auto s = std::make_shared<ParamsState>();
  s->version = version;
  s->params = p;
  const nlohmann::json doc = params::to_json(table_, p);
  s->json = doc.dump();
  s->message = protocol::wire_text(protocol::ParamsMessage{version, protocol::Json(doc)});
  return s;
}

ParamsStatePtr Room::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

ParamsStatePtr Room::update(const std::function<params::Params(const params::Params&)>& change) {
  ParamsStatePtr next;
  std::vector<std::shared_ptr<Subscriber>> targets;
  {
    std::lock_guard lock(mutex_);
    params::Params p = change(state_->params);  // may throw: nothing has changed yet
    next = make_state(state_->version + 1, p);
    const auto now = Clock::now();
    if (p.animation.playing != clock_.playing() || p.animation.speed != clock_.speed())
      clock_.set(p.animation.playing, p.animation.speed, now);
    state_ = next;
    dragging_ = !p.animation.playing && last_change_ && now - *last_change_ < kDragInterval;
    if (dragging_) still_at_ = now + kStillAfter;
    last_change_ = now;
    mark_dirty_locked(now);
    live_viewers_locked(targets);
  }
  metrics_.params_changes.fetch_add(1, std::memory_order_relaxed);
  for (const auto& s : targets) s->on_params(next);
  if (wake_) wake_();
  if (on_change_) on_change_();
  return next;
}

ShaderStatePtr Room::shader() const {
  std::lock_guard lock(mutex_);
  return shader_;
}

ShaderStatePtr Room::set_shader(shader::SceneShader sources) {
  std::unique_lock lock(mutex_);
  shader_refusal_.reset();
  return replace_shader(lock, ShaderState{shader_->version + 1, std::move(sources)});
}

void Room::shader_refused(std::string first_error) {
  // Kept small: the listing goes to every teacher's page once a second.
  constexpr std::size_t kMaxError = 300;
  if (first_error.size() > kMaxError) {
    std::size_t cut = kMaxError;
    while (cut > 0 && (static_cast<unsigned char>(first_error[cut]) & 0xC0) == 0x80) --cut;
    first_error.resize(cut);
    first_error += "…";
  }
  std::lock_guard lock(mutex_);
  shader_refusal_ = ShaderRefusal{std::chrono::system_clock::now(), std::move(first_error)};
}

std::optional<Room::ShaderRefusal> Room::shader_refusal() const {
  std::lock_guard lock(mutex_);
  return shader_refusal_;
}

ShaderStatePtr Room::shader_frame(std::uint64_t version, double seconds, double budget) {
  std::unique_lock lock(mutex_);
  if (shader_->version != version || !shader_->sources.own()) return nullptr;
  if (seconds <= kWatchdogFactor * budget) {
    slow_frames_ = 0;
    return nullptr;
  }
  slow_fastest_ = slow_frames_ == 0 ? seconds : std::min(slow_fastest_, seconds);
  if (++slow_frames_ < kWatchdogFrames) return nullptr;
  char why[300];
  std::snprintf(why, sizeof why,
                "the room's shader made %d frames in a row take %.0f ms or more, over %gx the "
                "room's frame budget (%.0f ms at %.0f fps): the room draws with the lecture's "
                "shader again",
                kWatchdogFrames, slow_fastest_ * 1000.0, kWatchdogFactor, budget * 1000.0,
                1.0 / budget);
  return replace_shader(lock, ShaderState{shader_->version + 1, {}, why});
}

ShaderStatePtr Room::fall_back(std::string why) {
  std::unique_lock lock(mutex_);
  return replace_shader(lock, ShaderState{shader_->version + 1, {}, std::move(why)});
}

void Room::own_frame_begun(Clock::time_point at) {
  own_frame_since_.store(std::max<Clock::rep>(1, at.time_since_epoch().count()));
}

void Room::own_frame_ended() { own_frame_since_.store(0); }

std::optional<Room::Clock::time_point> Room::own_frame_since() const {
  const auto since = own_frame_since_.load();
  if (since == 0) return std::nullopt;
  return Clock::time_point(Clock::duration(since));
}

ShaderStatePtr Room::replace_shader(std::unique_lock<std::mutex>& lock, ShaderState next_state) {
  std::vector<std::shared_ptr<Subscriber>> targets;
  auto next = std::make_shared<const ShaderState>(std::move(next_state));
  shader_ = next;
  slow_frames_ = 0;
  mark_dirty_locked(Clock::now());
  live_viewers_locked(targets);
  lock.unlock();
  for (const auto& s : targets) s->on_shader(next);
  if (wake_) wake_();
  if (on_change_) on_change_();
  return next;
}

bool Room::token_matches(std::string_view candidate) const {
  return token_ && stream::token_matches(*token_, candidate);
}

bool Room::try_take_slot(std::size_t limit) {
  std::size_t n = slots_.load();
  do {
    if (limit != 0 && n >= limit) return false;
  } while (!slots_.compare_exchange_weak(n, n + 1));
  return true;
}

void Room::release_slot() { slots_.fetch_sub(1); }

void Room::close() {
  std::vector<std::shared_ptr<Subscriber>> targets;
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
    live_viewers_locked(targets);
  }
  for (const auto& s : targets) s->on_room_closed();
  if (wake_) wake_();
}

bool Room::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

double Room::demand_fps() const {
  std::lock_guard lock(mutex_);
  const bool watched = watched_locked();
  if (!watched) return 0.0;
  return clock_.playing() ? std::max(1, state_->params.stream.fps) : 1.0;
}

double Room::rate_locked() const {
  const double fps = std::max(1, state_->params.stream.fps);
  const double cap = fps_cap_.load(std::memory_order_relaxed);
  return cap > 0.0 ? std::max(0.1, std::min(fps, cap)) : fps;
}

std::optional<Room::Clock::time_point> Room::last_change() const {
  std::lock_guard lock(mutex_);
  return last_change_;
}

ClassState Room::class_state_locked() const {
  return {locked_.load(std::memory_order_relaxed), spotlight_, render_};
}

ClassState Room::class_state() const {
  std::lock_guard lock(mutex_);
  return class_state_locked();
}

void Room::tell_class_state(std::unique_lock<std::mutex>& lock) {
  const ClassState now = class_state_locked();
  std::vector<std::shared_ptr<Subscriber>> targets;
  live_viewers_locked(targets);
  lock.unlock();
  for (const auto& s : targets) s->on_class_state(now);
}

bool Room::set_locked(bool locked) {
  std::unique_lock lock(mutex_);
  if (locked_.load(std::memory_order_relaxed) == locked) return false;
  locked_.store(locked, std::memory_order_relaxed);
  tell_class_state(lock);
  if (on_change_) on_change_();
  return true;
}

bool Room::set_spotlight(const std::string& room) {
  std::unique_lock lock(mutex_);
  if (spotlight_ == room) return false;
  spotlight_ = room;
  tell_class_state(lock);
  return true;
}

bool Room::set_render(RenderChoice render) {
  std::unique_lock lock(mutex_);
  if (render_ == render) return false;
  render_ = render;
  tell_class_state(lock);
  return true;
}

std::size_t Room::server_viewers() const {
  std::vector<std::shared_ptr<Subscriber>> live;
  {
    std::lock_guard lock(mutex_);
    live_viewers_locked(live);
  }  // released outside the lock: the last reference may run a viewer's destructor
  return static_cast<std::size_t>(std::count_if(live.begin(), live.end(), [](const auto& v) {
    return v->view_mode() == ViewMode::Server;
  }));
}

void Room::subscribe(const std::shared_ptr<Subscriber>& viewer) {
  bool closed = false;
  FramePtr current;
  ParamsStatePtr state;
  ShaderStatePtr shader;
  std::string render_error;
  ClassState held;
  {
    std::lock_guard lock(mutex_);
    std::erase_if(viewers_, [](const std::weak_ptr<Subscriber>& w) { return w.expired(); });
    shader = shader_;
    held = class_state_locked();
    if (closed_) {
      closed = true;
    } else {
      viewers_.push_back(viewer);
      state = state_;
      if (last_frame_ && last_frame_->version == state_->version) {
        current = last_frame_;
      } else {
        mark_dirty_locked(Clock::now());
      }
      if (failure_) render_error = failure_->error;
    }
  }
  if (closed) return viewer->on_room_closed();
  viewer->on_params(state);
  if (shader->sources.own()) viewer->on_shader(shader);  // the lecture's goes without saying
  if (current) viewer->on_frame(current);
  if (!render_error.empty()) viewer->on_render_error("render failed: " + render_error);
  if (held != ClassState{}) viewer->on_class_state(held);
  if (wake_) wake_();
}

void Room::unsubscribe(const Subscriber* viewer) {
  {
    std::lock_guard lock(mutex_);
    std::erase_if(viewers_, [viewer](const std::weak_ptr<Subscriber>& w) {
      const auto s = w.lock();
      return !s || s.get() == viewer;
    });
  }
  if (wake_) wake_();  // the frame budget may be shared among fewer rooms now
}

std::size_t Room::viewers() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(
      std::count_if(viewers_.begin(), viewers_.end(), [](const auto& w) { return !w.expired(); }));
}

std::vector<ViewerReport> Room::viewer_reports() const {
  std::vector<std::shared_ptr<Subscriber>> viewers;
  {
    std::lock_guard lock(mutex_);
    live_viewers_locked(viewers);
  }
  std::vector<ViewerReport> reports;
  for (const auto& v : viewers)
    if (auto r = v->report()) reports.push_back(std::move(*r));
  return reports;
}

double Room::animation_time(Clock::time_point now) const {
  std::lock_guard lock(mutex_);
  return clock_.time(now);
}

double Room::fps() const {
  std::lock_guard lock(mutex_);
  // A room that stopped publishing shows 0 after two seconds (one full window missed), not
  // its last rate.
  if (Clock::now() - fps_window_start_ > std::chrono::seconds(2)) return 0.0;
  return fps_;
}

FramePtr Room::last_frame() const {
  std::lock_guard lock(mutex_);
  return last_frame_;
}

std::optional<Room::Clock::time_point> Room::due_locked(Clock::time_point now) const {
  const bool watched = watched_locked();
  if (!watched) return std::nullopt;
  const double fps = rate_locked();
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
  const double tokens = tokens_at(now, fps);
  // When the bucket holds `need` tokens. A change (dirty) may borrow one token, so it is drawn
  // at once even right after an animation frame; animation frames wait for a whole token, so
  // while changes come they give way, and the room still never exceeds its rate for long.
  const auto ready = [&](double need) {
    return tokens >= need ? now
                          : now + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>((need - tokens) / fps));
  };
  if (dirty_) return std::max(dirty_since_, ready(0.0));
  if (still_at_) return std::max(*still_at_, ready(0.0));
  if (!clock_.playing()) return std::nullopt;
  return std::max(last_render_ + period, ready(1.0));
}

std::optional<Room::Clock::time_point> Room::next_due(Clock::time_point now) const {
  std::lock_guard lock(mutex_);
  return due_locked(now);
}

std::optional<RenderJob> Room::begin_render(Clock::time_point now) {
  std::lock_guard lock(mutex_);
  const auto due = due_locked(now);
  if (!due || *due > now) return std::nullopt;
  const double fps = rate_locked();
  tokens_ = std::max(-1.0, tokens_at(now, fps) - 1.0);
  tokens_at_ = now;
  // Animation frames keep their cadence from when they were due (a late wake-up does not push
  // every later frame back); a change restarts it from now.
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / fps));
  const auto cadence = last_render_ + period;
  last_render_ = (!dirty_ && now >= cadence && now - cadence < period) ? cadence : now;
  RenderJob job{state_, clock_.time(now), next_seq_++, false, false, false, shader_};
  job.role = role_locked(now);
  dirty_ = false;
  for (const auto& w : viewers_) {
    const auto viewer = w.lock();
    if (!viewer) continue;
    const ViewMode mode = viewer->view_mode();
    if (mode == ViewMode::Server) job.tiers.add(viewer->frame_tier(job.role));
    job.pixels = job.pixels || mode == ViewMode::Server;
    job.states = job.states || mode != ViewMode::Server;
    job.json_states = job.json_states || mode == ViewMode::BrowserJson;
  }
  return job;
}

FrameRole Room::role_locked(Clock::time_point now) {
  if (dirty_) return dragging_ ? FrameRole::Interactive : FrameRole::Live;
  if (!still_at_ || now < *still_at_) return FrameRole::Live;
  still_at_.reset();  // this is the still
  dragging_ = false;
  return FrameRole::Still;
}

RenderJob Room::snapshot_job(std::optional<double> t) const {
  std::lock_guard lock(mutex_);
  RenderJob job{state_, t ? *t : clock_.time(Clock::now()), 0};
  job.shader = shader_;
  return job;
}

void Room::publish(FramePtr frame) {
  thread_local std::vector<std::shared_ptr<Subscriber>> targets;
  targets.clear();
  std::lock_guard in_order(publish_mutex_);
  {
    std::lock_guard lock(mutex_);
    if (last_frame_ && frame->seq < last_frame_->seq) {
      metrics_.drop(DropReason::Stale);
      return;
    }
    last_frame_ = frame;
    count_published_locked(Clock::now());
    live_viewers_locked(targets);
  }
  for (const auto& s : targets)
    if (s->view_mode() == ViewMode::Server) s->on_frame(frame);
  targets.clear();
}

void Room::publish_state(FrameStatePtr state, bool frame_follows) {
  thread_local std::vector<std::shared_ptr<Subscriber>> targets;
  targets.clear();
  {
    std::lock_guard lock(mutex_);
    live_viewers_locked(targets);
    if (!frame_follows) count_published_locked(Clock::now());  // else publish() counts it
  }
  for (const auto& s : targets)
    if (s->view_mode() != ViewMode::Server) s->on_frame_state(state);
  targets.clear();
}

void Room::redraw() {
  {
    std::lock_guard lock(mutex_);
    mark_dirty_locked(Clock::now());
  }
  if (wake_) wake_();
}

bool Room::render_failed(const std::string& error) {
  std::vector<std::shared_ptr<Subscriber>> targets;
  {
    std::lock_guard lock(mutex_);
    if (failure_) {
      failure_->error = error;
      ++failure_->frames;
      return false;
    }
    failure_ = RenderFailure{error, Clock::now(), 1};
    metrics_.rooms_render_failing.fetch_add(1, std::memory_order_relaxed);
    live_viewers_locked(targets);
  }
  for (const auto& s : targets) s->on_render_error("render failed: " + error);
  return true;
}

std::optional<Room::RenderFailure> Room::render_ok() {
  std::lock_guard lock(mutex_);
  if (!failure_) return std::nullopt;
  metrics_.rooms_render_failing.fetch_sub(1, std::memory_order_relaxed);
  return std::exchange(failure_, std::nullopt);
}

std::optional<Room::RenderFailure> Room::render_failure() const {
  std::lock_guard lock(mutex_);
  return failure_;
}

}  // namespace litstream::stream
