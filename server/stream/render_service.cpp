#include "stream/render_service.hpp"

#include <cstdio>
#include <cstdlib>

#include "encode/jpeg_encoder.hpp"
#include "encode/png_writer.hpp"
#include "log.hpp"
#include "protocol/messages.hpp"
#include "render/render_errors.hpp"
#include "render/renderer.hpp"
#include "render/texture_catalog.hpp"
#include "stream/frame_pool.hpp"
#include "stream/frame_state.hpp"
#include "stream/metrics.hpp"

namespace litstream::stream {

namespace {

// "2.5" for the log: a duration in seconds with `decimals` digits after the point.
std::string seconds_text(std::chrono::steady_clock::duration d, int decimals = 1) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, std::chrono::duration<double>(d).count());
  return buf;
}

render::RendererOptions renderer_options(const RenderServiceOptions& o) {
  return {o.shader_dir, o.texture_dir};
}

RendererInfo renderer_info(const render::Renderer& r) {
  const auto& i = r.info();
  return {i.egl_path, i.gl_renderer, i.gl_version, i.reset_notification};
}

}  // namespace

RenderService::RenderService(RenderServiceOptions options, Metrics& metrics)
    : options_(std::move(options)), metrics_(metrics),
      probe_frame_(std::make_unique<render::RgbaFrame>()),
      frames_(std::make_unique<FramePool>(std::max(2, options_.rgba_buffers))) {}

RenderService::~RenderService() { stop(); }

void RenderService::start(RoomRegistry& rooms, GiveUp give_up) {
  rooms_ = &rooms;
  give_up_ = std::move(give_up);
  if (const char* spec = std::getenv(kFaultInjectEnv); spec && *spec) {
    faults_ = FaultInjection::parse(spec);  // throws for a spec it does not understand
    log::warn("render", std::string("FAULT INJECTION ACTIVE (") + kFaultInjectEnv + "=" + spec +
                            "): " + faults_.describe() + ". For tests only: never in production.");
  }
  std::promise<void> ready;
  auto ready_future = ready.get_future();
  render_thread_ = std::thread([this, &ready] { render_loop(ready); });
  try {
    ready_future.get();
  } catch (...) {
    render_thread_.join();
    throw;
  }
  const int encoders = std::max(1, options_.encoder_threads);
  for (int i = 0; i < encoders; ++i) encoders_.emplace_back([this] { encode_loop(); });
  started_ = true;
}

RendererInfo RenderService::info() const {
  std::lock_guard lock(health_mutex_);
  return info_;
}

std::vector<std::string> RenderService::texture_names(const std::filesystem::path& texture_dir) {
  return render::texture_names(texture_dir);
}

RendererHealth RenderService::health() const {
  const auto now = Clock::now();
  std::lock_guard lock(health_mutex_);
  RendererHealth h;
  h.state = recovery_.state();
  if (const auto since = recovery_.failing_since())
    h.failing_seconds = std::chrono::duration<double>(now - *since).count();
  if (h.state != RenderRecovery::State::Ok) h.last_error = last_error_;
  h.rebuild_attempts = recovery_.attempts();
  h.unhealthy = recovery_.unhealthy(now);
  return h;
}

void RenderService::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (render_thread_.joinable()) render_thread_.join();
  {
    std::lock_guard lock(encode_mutex_);
    encode_stopping_ = true;
  }
  encode_cv_.notify_all();
  for (auto& t : encoders_) t.join();
  encoders_.clear();
  std::deque<Snapshot> left;
  {
    std::lock_guard lock(mutex_);
    left.swap(snapshots_);
  }
  for (auto& s : left) s.done(nullptr, "the server is shutting down");
}

void RenderService::wake() {
  {
    std::lock_guard lock(mutex_);
    ++wake_gen_;
  }
  cv_.notify_all();
}

bool RenderService::snapshot(std::shared_ptr<Room> room, std::optional<double> t, SnapshotDone done,
                             ImageEncoding encoding) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || snapshots_.size() >= options_.max_snapshots) return false;
    snapshots_.push_back(Snapshot{std::move(room), t, std::move(done), encoding});
    ++wake_gen_;
  }
  cv_.notify_all();
  return true;
}

std::future<FramePtr> RenderService::snapshot(std::shared_ptr<Room> room, std::optional<double> t,
                                              ImageEncoding encoding) {
  auto promise = std::make_shared<std::promise<FramePtr>>();
  auto future = promise->get_future();
  const bool queued = snapshot(
      std::move(room), t,
      [promise](FramePtr f, const std::string& error) {
        if (f) promise->set_value(std::move(f));
        else promise->set_exception(std::make_exception_ptr(std::runtime_error(error)));
      },
      encoding);
  if (!queued)
    promise->set_exception(
        std::make_exception_ptr(std::runtime_error("too many snapshots queued")));
  return future;
}

void RenderService::render_loop(std::promise<void>& ready) {
  if (!create_first_renderer(ready)) return;
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (!renderer_) {
      wait_for_renderer(lock);
      continue;
    }
    if (!frames_->available()) {  // every buffer is being encoded: an encoder will wake us
      cv_.wait(lock);
      continue;
    }
    const std::uint64_t gen = wake_gen_;
    const bool have_snapshot = !snapshots_.empty();
    lock.unlock();
    DueRoom due = pick_due_room(Clock::now());
    lock.lock();
    if (stopping_) break;
    if (draw_next(lock, due, have_snapshot)) continue;
    const auto next = due.due;
    due.room.reset();                // hold no room alive while waiting
    if (wake_gen_ != gen) continue;  // something changed while we looked
    wait_for_work(lock, next);
  }
  lock.unlock();
  renderer_.reset();  // the GL context ends on the thread that made it
}

bool RenderService::create_first_renderer(std::promise<void>& ready) {
  try {
    renderer_ = std::make_unique<render::Renderer>(renderer_options(options_));
    std::lock_guard health(health_mutex_);
    info_ = renderer_info(*renderer_);
  } catch (...) {
    ready.set_exception(std::current_exception());
    return false;
  }
  ready.set_value();
  return true;
}

void RenderService::wait_for_renderer(std::unique_lock<std::mutex>& lock) {
  refuse_snapshots(lock,
                   gave_up_at_
                       ? "render failed: the renderer could not be rebuilt; the server is exiting"
                       : "render failed: the renderer is being rebuilt after: " + last_error_);
  if (stopping_) return;
  if (gave_up_at_) {
    // The owner stops us (stopping_); should that hang, the process ends anyway.
    if (!give_up_) {
      cv_.wait(lock);
    } else if (Clock::now() - *gave_up_at_ < kGiveUpGrace) {
      cv_.wait_until(lock, *gave_up_at_ + kGiveUpGrace);
    } else {
      log::error("render", "the server did not stop within " +
                               std::to_string(kGiveUpGrace.count()) +
                               " s of giving up; exiting now");
      std::_Exit(kExitRendererGaveUp);
    }
    return;
  }
  if (Clock::now() < recovery_.next_attempt()) {
    cv_.wait_until(lock, recovery_.next_attempt());
    return;
  }
  lock.unlock();
  rebuild_renderer();
  lock.lock();
}

RenderService::DueRoom RenderService::pick_due_room(Clock::time_point now) {
  rooms_->list(room_list_);
  log_summaries(now);
  DueRoom best;
  for (std::size_t i = 0; i < room_list_.size(); ++i) {
    const std::size_t k = (round_robin_ + i) % room_list_.size();
    const auto due = room_list_[k]->next_due(now);
    if (due && (!best.due || *due < *best.due)) best = {room_list_[k], due, k};
  }
  room_list_.clear();  // the rooms stay alive only through `best`
  return best;
}

bool RenderService::draw_next(std::unique_lock<std::mutex>& lock, const DueRoom& due,
                              bool have_snapshot) {
  const bool live_due = due.room && *due.due <= Clock::now();
  // Snapshots and live frames alternate when both wait, so neither starves the other.
  const bool take_snapshot =
      have_snapshot && !snapshots_.empty() && (!live_due || !last_was_snapshot_);
  if (!take_snapshot && !live_due) return false;
  if (take_snapshot) {
    const int buffer = *frames_->acquire();  // the loop checked that one is free
    Snapshot s = std::move(snapshots_.front());
    snapshots_.pop_front();
    lock.unlock();
    last_was_snapshot_ = true;
    RenderJob job = s.room->snapshot_job(s.t);
    draw(buffer, std::move(s.room), std::move(job), std::move(s.done), s.encoding);
    lock.lock();
    return true;
  }
  lock.unlock();
  last_was_snapshot_ = false;
  auto job = due.room->begin_render(Clock::now());
  if (job) {
    round_robin_ = due.index + 1;
    if (job->states) send_frame_state(*due.room, *job);
  }
  lock.lock();
  if (job && job->pixels) {
    // Only this thread takes buffers, so the one the loop saw free still is.
    const int buffer = *frames_->acquire();
    lock.unlock();
    draw(buffer, due.room, std::move(*job), nullptr);
    lock.lock();
  }
  return true;
}

void RenderService::send_frame_state(Room& room, const RenderJob& job) {
  try {
    room.publish_state(make_frame_state(job.state->params, job.time, job.seq, job.state->version,
                                        options_.textures, job.json_states),
                       job.pixels);
    metrics_.frame_states.fetch_add(1, std::memory_order_relaxed);
  } catch (const std::exception& e) {  // a frame the format cannot carry: say so, go on
    log_limited("room \"" + room.name() + "\": no frame state: " + e.what());
  }
}

void RenderService::wait_for_work(std::unique_lock<std::mutex>& lock,
                                  std::optional<Clock::time_point> due) {
  if (recovery_.state() == RenderRecovery::State::Failing) {
    // Frames failed and none is due to tell whether the renderer works: ask a probe frame
    // rather than leave the renderer marked as failing (and /healthz unhealthy).
    lock.unlock();
    act(RenderRecovery::Action::Probe);
    lock.lock();
    return;
  }
  if (const auto summary = log_limiter_.next_due(); summary && (!due || *summary < *due))
    due = summary;
  if (due) cv_.wait_until(lock, *due);
  else cv_.wait(lock);
}

void RenderService::draw(int buffer, std::shared_ptr<Room> room, RenderJob job, SnapshotDone done,
                         ImageEncoding encoding) {
  const auto start = Clock::now();
  std::optional<FrameFailure> failure;
  std::string error;
  try {
    renderer_->render(job.state->params, job.time, frames_->at(buffer));
    if (faults_.lose_context_now())  // test only: handled exactly as a real loss
      throw render::ContextLostError(std::string("GL context lost (injected by ") +
                                     kFaultInjectEnv + ")");
  } catch (const render::FrameInputError& e) {
    failure = FrameFailure::Input;
    error = e.what();
  } catch (const render::ContextLostError& e) {
    failure = FrameFailure::ContextLost;
    error = e.what();
  } catch (const std::exception& e) {
    failure = FrameFailure::Unexplained;
    error = e.what();
  }
  if (failure) {
    release_buffer(buffer);
    if (done) done(nullptr, "render failed: " + error);
    frame_failed(*room, *failure, error);
    return;
  }
  metrics_.render_seconds.observe(std::chrono::duration<double>(Clock::now() - start).count());
  metrics_.frames_rendered.fetch_add(1, std::memory_order_relaxed);
  if (recovery_.state() != RenderRecovery::State::Ok) {
    std::lock_guard health(health_mutex_);
    recovery_.frame_ok();
    publish_health();
  }
  if (const auto ended = room->render_ok()) {
    log::info("render", "room \"" + room->name() + "\" renders again after " +
                            std::to_string(ended->frames) + " failed frames in " +
                            seconds_text(Clock::now() - ended->since) + " s");
  }
  hand_to_encoders(
      EncodeJob{std::move(room), std::move(done), std::move(job), buffer, start, encoding});
}

void RenderService::hand_to_encoders(EncodeJob job) {
  {
    std::lock_guard lock(encode_mutex_);
    encode_jobs_.push_back(std::move(job));
  }
  encode_cv_.notify_one();
}

void RenderService::frame_failed(Room& room, FrameFailure failure, const std::string& error) {
  metrics_.drop(DropReason::Error);
  metrics_.render_failed(failure == FrameFailure::Input         ? RenderFailureCause::Params
                         : failure == FrameFailure::ContextLost ? RenderFailureCause::ContextLost
                                                                : RenderFailureCause::Renderer);
  room.render_failed(error);
  log_limited("room \"" + room.name() + "\": frame failed: " + error);
  RenderRecovery::Action action;
  {
    std::lock_guard health(health_mutex_);
    if (failure != FrameFailure::Input) last_error_ = error;
    action = recovery_.frame_failed(failure, Clock::now());
    publish_health();
  }
  act(action);
}

void RenderService::act(RenderRecovery::Action action) {
  switch (action) {
    case RenderRecovery::Action::None: return;
    case RenderRecovery::Action::Probe: {
      RenderRecovery::Action next;
      const bool works = probe(next);
      log_limited(works
                      ? "frames failed without a known cause, but a probe frame with default "
                        "parameters renders: the renderer works, the failures are those rooms' own"
                      : "a probe frame with default parameters fails too: the renderer is broken");
      return act(next);
    }
    case RenderRecovery::Action::Recreate:
      log::error("render", "the renderer is unusable (" + last_error_ +
                               "): tearing down the EGL context and GL objects to rebuild them");
      renderer_.reset();
      return;
    case RenderRecovery::Action::GiveUp: return give_up();
  }
}

bool RenderService::probe(RenderRecovery::Action& next) {
  params::Params p;  // the defaults: a built-in texture, no file
  p.stream.width = 64;
  p.stream.height = 64;
  bool works = false;
  std::string error = "no renderer";
  if (renderer_) {
    try {
      renderer_->render(p, 0.0, *probe_frame_);
      works = true;
    } catch (const std::exception& e) {
      error = e.what();
    }
  }
  std::lock_guard health(health_mutex_);
  if (!works) last_error_ = "probe frame: " + error;
  next = recovery_.probe_done(works, Clock::now());
  publish_health();
  return works;
}

void RenderService::rebuild_renderer() {
  log_summaries(Clock::now());
  try {
    if (faults_.fail_recreate_now())  // test only
      throw std::runtime_error(std::string("cannot create the renderer (injected by ") +
                               kFaultInjectEnv + ")");
    renderer_ = std::make_unique<render::Renderer>(renderer_options(options_));
  } catch (const std::exception& e) {
    renderer_.reset();
    metrics_.render_recreate_failures.fetch_add(1, std::memory_order_relaxed);
    RenderRecovery::Action next;
    {
      std::lock_guard health(health_mutex_);
      last_error_ = e.what();
      next = recovery_.recreate_failed(Clock::now());
      publish_health();
    }
    log_limited(std::string("rebuilding the renderer failed: ") + e.what());
    if (next == RenderRecovery::Action::GiveUp) give_up();
    return;
  }
  metrics_.render_recoveries.fetch_add(1, std::memory_order_relaxed);
  std::string took;
  int attempts = 0;
  {
    std::lock_guard health(health_mutex_);
    recovery_.recreated();
    info_ = renderer_info(*renderer_);
    attempts = recovery_.attempts();
    const auto now = Clock::now();
    took = seconds_text(now - recovery_.failing_since().value_or(now));
    publish_health();
  }
  // The rebuilt renderer proves itself at once, even when no room is watched.
  RenderRecovery::Action next;
  if (!probe(next)) {
    log_limited("the rebuilt renderer fails a probe frame: " + last_error_);
    return act(next);
  }
  log::info("render", "renderer rebuilt (attempt " + std::to_string(attempts) + ", " + took +
                          " s after the first failure) and drawing again");
  std::vector<std::shared_ptr<Room>> rooms;
  rooms_->list(rooms);
  for (const auto& r : rooms) r->redraw();  // frames lost while rebuilding
}

void RenderService::give_up() {
  gave_up_at_ = Clock::now();
  renderer_.reset();
  std::string why;
  {
    std::lock_guard health(health_mutex_);
    why = "no working renderer for " +
          seconds_text(*gave_up_at_ - recovery_.failing_since().value_or(*gave_up_at_)) +
          " s after " + std::to_string(recovery_.attempts()) +
          " rebuild attempts (last error: " + last_error_ + ")";
    publish_health();
  }
  log::error("render",
             "FATAL: " + why +
                 (give_up_ ? "; exiting with status " + std::to_string(kExitRendererGaveUp) +
                                 " for the supervisor to restart the server"
                           : "; every frame fails from now on"));
  if (give_up_) give_up_(why);
}

void RenderService::refuse_snapshots(std::unique_lock<std::mutex>& lock, const std::string& why) {
  if (snapshots_.empty()) return;
  std::deque<Snapshot> refused;
  refused.swap(snapshots_);
  lock.unlock();
  for (auto& s : refused) s.done(nullptr, why);
  lock.lock();
}

void RenderService::publish_health() {
  metrics_.renderer_failing.store(recovery_.state() == RenderRecovery::State::Ok ? 0 : 1,
                                  std::memory_order_relaxed);
}

void RenderService::log_limited(const std::string& line) {
  if (log_limiter_.should_log(line, Clock::now())) log::error("render", line);
}

void RenderService::log_summaries(Clock::time_point now) {
  for (const auto& s : log_limiter_.take_summaries(now)) {
    log::warn("render", s.key + " (" + std::to_string(s.repeats) + " more in the last " +
                            seconds_text(s.over, 0) + " s)");
  }
}

void RenderService::release_buffer(int buffer) {
  {
    std::lock_guard lock(mutex_);
    frames_->release(buffer);
  }
  cv_.notify_all();
}

void RenderService::encode_loop() {
  encode::JpegEncoder encoder;
  std::vector<std::uint8_t> scratch;  // worst-case size, reused: the frame gets an exact copy
  while (auto job = next_encode_job()) encode(*job, encoder, scratch);
}

std::optional<RenderService::EncodeJob> RenderService::next_encode_job() {
  std::unique_lock lock(encode_mutex_);
  encode_cv_.wait(lock, [&] { return encode_stopping_ || !encode_jobs_.empty(); });
  if (encode_jobs_.empty()) return std::nullopt;
  EncodeJob job = std::move(encode_jobs_.front());
  encode_jobs_.pop_front();
  return job;
}

void RenderService::encode(EncodeJob& job, encode::JpegEncoder& encoder,
                           std::vector<std::uint8_t>& scratch) {
  const auto& rgba = frames_->at(job.buffer);  // this encoder holds the buffer now
  auto frame = std::make_shared<Frame>();
  const auto start = Clock::now();
  try {
    if (job.encoding == ImageEncoding::Png) {
      frame->image = encode::encode_png(rgba.pixels.data(), rgba.width, rgba.height, true);
    } else {
      encoder.encode(rgba.pixels.data(), rgba.width, rgba.height,
                     job.job.state->params.stream.quality, true, scratch);
      frame->image.assign(scratch.begin(), scratch.end());
    }
  } catch (const std::exception& e) {
    release_buffer(job.buffer);
    metrics_.drop(DropReason::Error);
    log::error("encode", e.what());
    if (job.done) job.done(nullptr, std::string("encode failed: ") + e.what());
    return;
  }
  frame->width = rgba.width;
  frame->height = rgba.height;
  release_buffer(job.buffer);
  frame->encoding = job.encoding;
  frame->encoded_at = Clock::now();
  metrics_.encode_seconds.observe(std::chrono::duration<double>(frame->encoded_at - start).count());
  metrics_.frames_encoded.fetch_add(1, std::memory_order_relaxed);
  frame->seq = job.job.seq;
  frame->version = job.job.state->version;
  frame->time = job.job.time;
  frame->render_start = job.render_start;
  frame->meta_json =
      protocol::wire_text(protocol::FrameMessage{frame->seq, frame->version, frame->time,
                                                 frame->width, frame->height, frame->image.size()});
  if (job.done) {
    metrics_.snapshots.fetch_add(1, std::memory_order_relaxed);
    job.done(std::move(frame), {});
  } else if (job.room) {
    job.room->publish(std::move(frame));
  }
}

}  // namespace litstream::stream
