// The frame loop's facade, what the server, the CLI, the bench and the tests call: render
// threads draw, earliest deadline first, every room that has viewers, and an encoder pool
// turns each RGBA frame into one shared JPEG Frame. Its parts, each with its own lock:
// RenderScheduler (what is drawn next, snapshots, RGBA buffers), RendererLifecycle (the
// renderers, a helper's second EGL display), RendererRepair (recovery, give up), EncoderPool.
// start() and stop() from one owning thread; everything else from any thread.
#pragma once

#include <chrono>
#include <filesystem>
#include <future>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "stream/frame.hpp"
#include "stream/render_types.hpp"
#include "stream/room_registry.hpp"

namespace litstream::stream {

struct Metrics;

class RenderService {
 public:
  using SnapshotDone = stream::SnapshotDone;
  using GiveUp = stream::GiveUp;
  static constexpr std::chrono::seconds kGiveUpGrace = stream::kGiveUpGrace;

  RenderService(RenderServiceOptions options, Metrics& metrics);
  ~RenderService();
  RenderService(const RenderService&) = delete;
  RenderService& operator=(const RenderService&) = delete;

  // Starts the render threads and the encoders; throws std::runtime_error when the renderer
  // cannot be created (the message says why) or LITSTREAM_FAULT_INJECT is not understood.
  // Without `give_up`, a renderer that cannot be rebuilt leaves every frame failing.
  void start(RoomRegistry& rooms, GiveUp give_up = {});
  // Finishes the frames in flight and stops every thread. Idempotent.
  void stop();
  // The schedule changed (new params, a viewer joined): re-evaluate at once.
  void wake();

  // One frame of `room` at animation time `t` (now when nullopt), through the first render thread.
  // Returns false (and never calls `done`) when too many snapshots are queued.
  // `encoding`: JPEG at the room's stream.quality, or lossless PNG.
  bool snapshot(std::shared_ptr<Room> room, std::optional<double> t, SnapshotDone done,
                ImageEncoding encoding = ImageEncoding::Jpeg);
  std::future<FramePtr> snapshot(std::shared_ptr<Room> room, std::optional<double> t,
                                 ImageEncoding encoding = ImageEncoding::Jpeg);

  // Builds variant `variant` of `shader` on the first render thread, between frames as a
  // snapshot is drawn (render_types.hpp, ShaderTrial); false (and `built` is never called)
  // when too many snapshots are queued. `built` is called on that thread, or with the reason
  // when the renderer is being rebuilt or the service stops.
  // The variant (0..3, shader/scene_shader.hpp) that `room`'s frames draw with now.
  static std::size_t variant_drawn(const Room& room);
  bool try_shader(std::shared_ptr<Room> room, std::shared_ptr<const shader::SceneShader> shader,
                  std::size_t variant, std::function<void(std::exception_ptr)> built);

  RendererInfo info() const;  // of the current renderer (it may have been rebuilt)
  // The textures a renderer can show with textures from `texture_dir`: built-in, then files.
  static std::vector<std::string> texture_names(const std::filesystem::path& texture_dir);
  RendererHealth health() const;

 private:
  struct Parts;  // render_service.cpp: the parts above and the render threads
  void start_helpers(RoomRegistry& rooms, int render_threads);

  const RenderServiceOptions options_;
  std::unique_ptr<Parts> parts_;
};

}  // namespace litstream::stream
