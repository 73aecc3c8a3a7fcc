#include "stream/render_service.hpp"

#include <cinttypes>
#include <cstdio>

#include "encode/jpeg_encoder.hpp"
#include "log.hpp"
#include "stream/metrics.hpp"

namespace litstream::stream {

using Clock = std::chrono::steady_clock;

RenderService::RenderService(RenderServiceOptions options, Metrics& metrics)
    : options_(std::move(options)), metrics_(metrics) {
  const int n = std::max(2, options_.rgba_buffers);
  buffers_.resize(static_cast<std::size_t>(n));
  for (int i = n - 1; i >= 0; --i) free_buffers_.push_back(i);
}

RenderService::~RenderService() { stop(); }

void RenderService::start(RoomRegistry& rooms) {
  rooms_ = &rooms;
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

bool RenderService::snapshot(std::shared_ptr<Room> room, std::optional<double> t,
                             SnapshotDone done) {
  {
    std::lock_guard lock(mutex_);
    if (stopping_ || snapshots_.size() >= options_.max_snapshots) return false;
    snapshots_.push_back(Snapshot{std::move(room), t, std::move(done)});
    ++wake_gen_;
  }
  cv_.notify_all();
  return true;
}

std::future<FramePtr> RenderService::snapshot(std::shared_ptr<Room> room, std::optional<double> t) {
  auto promise = std::make_shared<std::promise<FramePtr>>();
  auto future = promise->get_future();
  const bool queued = snapshot(std::move(room), t, [promise](FramePtr f, const std::string& error) {
    if (f)
      promise->set_value(std::move(f));
    else
      promise->set_exception(std::make_exception_ptr(std::runtime_error(error)));
  });
  if (!queued) promise->set_exception(std::make_exception_ptr(std::runtime_error("too many snapshots queued")));
  return future;
}

void RenderService::render_loop(std::promise<void>& ready) {
  try {
    renderer_.emplace(options_.renderer);
    info_ = renderer_->info();
  } catch (...) {
    ready.set_exception(std::current_exception());
    return;
  }
  ready.set_value();

  std::vector<std::shared_ptr<Room>> rooms;
  std::size_t rr = 0;           // round robin start among rooms due at the same time
  bool last_was_snapshot = false;
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    if (free_buffers_.empty()) {
      cv_.wait(lock);
      continue;
    }
    const std::uint64_t gen = wake_gen_;
    const bool have_snapshot = !snapshots_.empty();
    lock.unlock();

    rooms_->list(rooms);
    const auto now = Clock::now();
    std::shared_ptr<Room> best;
    std::optional<Clock::time_point> best_due;
    std::size_t best_index = 0;
    for (std::size_t i = 0; i < rooms.size(); ++i) {
      const std::size_t k = (rr + i) % rooms.size();
      const auto due = rooms[k]->next_due(now);
      if (due && (!best_due || *due < *best_due)) {
        best_due = due;
        best = rooms[k];
        best_index = k;
      }
    }
    const bool live_due = best && *best_due <= now;

    lock.lock();
    if (stopping_) break;
    // Snapshots and live frames alternate when both wait, so neither starves the other.
    if (have_snapshot && !snapshots_.empty() && (!live_due || !last_was_snapshot)) {
      Snapshot s = std::move(snapshots_.front());
      snapshots_.pop_front();
      const int buffer = free_buffers_.back();
      free_buffers_.pop_back();
      lock.unlock();
      last_was_snapshot = true;
      RenderJob job = s.room->snapshot_job(s.t);
      render_one(buffer, nullptr, std::move(job), std::move(s.done));
      lock.lock();
      continue;
    }
    if (live_due) {
      const int buffer = free_buffers_.back();
      free_buffers_.pop_back();
      lock.unlock();
      last_was_snapshot = false;
      if (auto job = best->begin_render(Clock::now())) {
        rr = best_index + 1;
        render_one(buffer, best, std::move(*job), nullptr);
      } else {
        release_buffer(buffer);
      }
      lock.lock();
      continue;
    }
    rooms.clear();  // hold no room alive while waiting
    best.reset();
    if (wake_gen_ != gen) continue;  // something changed while we looked
    if (best_due)
      cv_.wait_until(lock, *best_due);
    else
      cv_.wait(lock);
  }
  lock.unlock();
  renderer_.reset();  // the GL context ends on the thread that made it
}

void RenderService::render_one(int buffer, std::shared_ptr<Room> room, RenderJob job,
                               SnapshotDone done) {
  const auto start = Clock::now();
  try {
    renderer_->render(job.state->params, job.time, buffers_[static_cast<std::size_t>(buffer)]);
  } catch (const std::exception& e) {
    metrics_.drop(DropReason::Error);
    log::error("render", std::string("frame failed: ") + e.what());
    release_buffer(buffer);
    if (done) done(nullptr, std::string("render failed: ") + e.what());
    return;
  }
  metrics_.render_seconds.observe(std::chrono::duration<double>(Clock::now() - start).count());
  metrics_.frames_rendered.fetch_add(1, std::memory_order_relaxed);
  {
    std::lock_guard lock(encode_mutex_);
    encode_jobs_.push_back(EncodeJob{std::move(room), std::move(done), std::move(job), buffer, start});
  }
  encode_cv_.notify_one();
}

void RenderService::release_buffer(int buffer) {
  {
    std::lock_guard lock(mutex_);
    free_buffers_.push_back(buffer);
  }
  cv_.notify_all();
}

void RenderService::encode_loop() {
  encode::JpegEncoder encoder;
  std::vector<std::uint8_t> scratch;  // worst-case size, reused: the frame gets an exact copy
  for (;;) {
    EncodeJob job;
    {
      std::unique_lock lock(encode_mutex_);
      encode_cv_.wait(lock, [&] { return encode_stopping_ || !encode_jobs_.empty(); });
      if (encode_jobs_.empty()) return;
      job = std::move(encode_jobs_.front());
      encode_jobs_.pop_front();
    }
    const auto& rgba = buffers_[static_cast<std::size_t>(job.buffer)];
    const auto& p = job.job.state->params;
    auto frame = std::make_shared<Frame>();
    const auto start = Clock::now();
    try {
      encoder.encode(rgba.pixels.data(), rgba.width, rgba.height, p.stream.quality, true, scratch);
    } catch (const std::exception& e) {
      release_buffer(job.buffer);
      metrics_.drop(DropReason::Error);
      log::error("encode", e.what());
      if (job.done) job.done(nullptr, std::string("encode failed: ") + e.what());
      continue;
    }
    frame->width = rgba.width;
    frame->height = rgba.height;
    release_buffer(job.buffer);
    frame->jpeg.assign(scratch.begin(), scratch.end());
    frame->encoded_at = Clock::now();
    metrics_.encode_seconds.observe(std::chrono::duration<double>(frame->encoded_at - start).count());
    metrics_.frames_encoded.fetch_add(1, std::memory_order_relaxed);
    frame->seq = job.job.seq;
    frame->version = job.job.state->version;
    frame->time = job.job.time;
    frame->render_start = job.render_start;
    char meta[192];
    const int n = std::snprintf(meta, sizeof meta,
                                "{\"type\":\"frame\",\"seq\":%" PRIu64 ",\"version\":%" PRIu64
                                ",\"time\":%.6f,\"width\":%d,\"height\":%d,\"bytes\":%zu}",
                                frame->seq, frame->version, frame->time, frame->width,
                                frame->height, frame->jpeg.size());
    frame->meta_json.assign(meta, static_cast<std::size_t>(std::max(0, n)));
    if (job.done) {
      metrics_.snapshots.fetch_add(1, std::memory_order_relaxed);
      job.done(std::move(frame), {});
    } else if (job.room) {
      job.room->publish(std::move(frame));
    }
  }
}

}  // namespace litstream::stream
