#include "stream/encoder_pool.hpp"

#include <algorithm>
#include <exception>
#include <string>

#include "encode/downscale.hpp"
#include "encode/jpeg_encoder.hpp"
#include "encode/png_writer.hpp"
#include "log.hpp"
#include "protocol/messages.hpp"
#include "render/renderer.hpp"
#include "stream/metrics.hpp"

namespace litstream::stream {

// One encoder thread's own: its TurboJPEG handle and buffers reused from frame to frame
// (worst-case sizes: each frame gets an exact copy).
struct EncoderPool::Scratch {
  encode::JpegEncoder encoder;
  std::vector<std::uint8_t> jpeg;
  std::vector<std::uint8_t> half;  // the small tier's pixels
};

EncoderPool::EncoderPool(Metrics& metrics, ReleaseBuffer release)
    : metrics_(metrics), release_(std::move(release)) {}

EncoderPool::~EncoderPool() { stop(); }

void EncoderPool::start(int threads) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { run(); });
}

void EncoderPool::push(EncodeJob job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  cv_.notify_one();
}

void EncoderPool::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void EncoderPool::run() {
  Scratch scratch;
  while (auto job = next_job()) encode(*job, scratch);
}

std::optional<EncodeJob> EncoderPool::next_job() {
  std::unique_lock lock(mutex_);
  cv_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
  if (jobs_.empty()) return std::nullopt;
  EncodeJob job = std::move(jobs_.front());
  jobs_.pop_front();
  return job;
}

namespace {

// The tiers of a live frame, heaviest first (a snapshot and a frame nobody chose: full only).
std::vector<Tier> tiers_of(const EncodeJob& job) {
  std::vector<Tier> out;
  if (!job.done && job.encoding == ImageEncoding::Jpeg)
    for (std::size_t i = 0; i < kTierCount; ++i)
      if (job.job.tiers.has(static_cast<Tier>(i))) out.push_back(static_cast<Tier>(i));
  if (out.empty()) out.push_back(Tier::Full);
  return out;
}

}  // namespace

std::shared_ptr<Frame> EncoderPool::encode_tier(const EncodeJob& job, Tier tier, Scratch& s) {
  const auto& rgba = *job.rgba;
  auto frame = std::make_shared<Frame>();
  const auto start = std::chrono::steady_clock::now();
  frame->width = rgba.width;
  frame->height = rgba.height;
  if (job.encoding == ImageEncoding::Png) {
    frame->image = encode::encode_png(rgba.pixels.data(), rgba.width, rgba.height, true);
  } else {
    const std::uint8_t* pixels = rgba.pixels.data();
    if (tier == Tier::Small) {  // a 2x2 box: cheaper than TurboJPEG's DCT scaling (performance.md)
      encode::downscale_half(pixels, rgba.width, rgba.height, s.half);
      pixels = s.half.data();
      frame->width = rgba.width / 2;
      frame->height = rgba.height / 2;
    }
    s.encoder.encode(pixels, frame->width, frame->height,
                     tier_quality(tier, job.job.state->params.stream.quality, job.job.role), true,
                     s.jpeg);
    frame->image.assign(s.jpeg.begin(), s.jpeg.end());
  }
  const auto i = static_cast<std::size_t>(tier);
  metrics_.tier_frames[i].fetch_add(1, std::memory_order_relaxed);
  metrics_.tier_encode_ns[i].fetch_add(
      static_cast<std::uint64_t>(
          std::chrono::nanoseconds(std::chrono::steady_clock::now() - start).count()),
      std::memory_order_relaxed);
  frame->tier = tier;
  frame->role = job.job.role;
  frame->seq = job.job.seq;
  frame->version = job.job.state->version;
  frame->time = job.job.time;
  frame->render_start = job.render_start;
  return frame;
}

void EncoderPool::encode(EncodeJob& job, Scratch& scratch) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::shared_ptr<Frame>> frames;  // heaviest first: the first is published
  try {
    for (const Tier tier : tiers_of(job)) frames.push_back(encode_tier(job, tier, scratch));
  } catch (const std::exception& e) {
    release_(job.buffer);
    metrics_.drop(DropReason::Error);
    log::error("encode", e.what());
    if (job.done) job.done(nullptr, std::string("encode failed: ") + e.what());
    return;
  }
  release_(job.buffer);
  const auto encoded_at = std::chrono::steady_clock::now();
  metrics_.encode_seconds.observe(std::chrono::duration<double>(encoded_at - start).count());
  metrics_.frames_encoded.fetch_add(1, std::memory_order_relaxed);
  for (const auto& f : frames) {
    f->encoding = job.encoding;
    f->encoded_at = encoded_at;
    f->meta_json = protocol::wire_text(
        protocol::FrameMessage{f->seq, f->version, f->time, f->width, f->height, f->image.size(),
                               tier_name(f->tier), role_name(f->role)});
  }
  auto& frame = frames.front();
  for (std::size_t i = 1; i < frames.size(); ++i)
    frame->tiers[static_cast<std::size_t>(frames[i]->tier)] = std::move(frames[i]);
  if (job.done) {
    metrics_.snapshots.fetch_add(1, std::memory_order_relaxed);
    job.done(std::move(frame), {});
  } else if (job.room) {
    job.room->publish(std::move(frame));
  }
}

}  // namespace litstream::stream
