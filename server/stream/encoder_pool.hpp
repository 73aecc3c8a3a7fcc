// The encoders: threads that turn each drawn RGBA buffer into one shared JPEG (or PNG) Frame,
// publish it to its room or answer its snapshot, and give the buffer back. mutex_ guards the
// queue of drawn buffers (render threads push, encoders pop, first in first out) and stopping_.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "stream/render_types.hpp"
#include "stream/room.hpp"

namespace litstream::render {
struct RgbaFrame;
}  // namespace litstream::render

namespace litstream::stream {

struct Metrics;

// One drawn frame on its way to the encoders.
struct EncodeJob {
  std::shared_ptr<Room> room;  // live frame of this room
  SnapshotDone done;           // or a snapshot
  RenderJob job;
  int buffer = -1;
  const render::RgbaFrame* rgba = nullptr;  // the buffer's pixels: this job's until released
  std::chrono::steady_clock::time_point render_start;
  ImageEncoding encoding = ImageEncoding::Jpeg;
};

class EncoderPool {
 public:
  // Gives a buffer back once its pixels are encoded (or failed to be), on an encoder thread.
  using ReleaseBuffer = std::function<void(int buffer)>;

  EncoderPool(Metrics& metrics, ReleaseBuffer release);
  ~EncoderPool();  // stop()
  EncoderPool(const EncoderPool&) = delete;
  EncoderPool& operator=(const EncoderPool&) = delete;

  void start(int threads);   // at least one
  void push(EncodeJob job);  // a render thread hands over its buffer
  // Encodes every job pushed so far, then ends the threads. Idempotent.
  void stop();

 private:
  void run();
  std::optional<EncodeJob> next_job();  // nullopt: stopping and nothing left
  struct Scratch;  // one encoder thread's TurboJPEG handle and buffers (encoder_pool.cpp)
  // Every tier the job's viewers take, once each; the heaviest is published with the others.
  void encode(EncodeJob& job, Scratch& scratch);
  std::shared_ptr<Frame> encode_tier(const EncodeJob& job, Tier tier, Scratch& scratch);

  Metrics& metrics_;
  const ReleaseBuffer release_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  std::deque<EncodeJob> jobs_;
  std::vector<std::thread> threads_;
};

}  // namespace litstream::stream
