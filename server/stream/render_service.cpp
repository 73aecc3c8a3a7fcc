#include "stream/render_service.hpp"

#include <exception>
#include <stdexcept>
#include <utility>

#include "render/scene_program.hpp"
#include "render/texture_catalog.hpp"
#include "stream/encoder_pool.hpp"
#include "stream/frame_drawer.hpp"
#include "stream/render_log.hpp"
#include "stream/render_scheduler.hpp"
#include "stream/render_thread.hpp"
#include "stream/renderer_lifecycle.hpp"
#include "stream/renderer_repair.hpp"

namespace litstream::stream {

// Lock order: a render thread may hold the scheduler's lock while it takes the lifecycle's, the
// repair's or the log's; no other lock is taken under another one. None is held while calling
// into a Room, the registry or a SnapshotDone.
struct RenderService::Parts {
  Parts(const RenderServiceOptions& options, Metrics& metrics)
      : scheduler(options), lifecycle(options, scheduler), repair(lifecycle, metrics, log),
        encoders(metrics, [this](int buffer) { scheduler.release_buffer(buffer); }),
        drawer(options, metrics, log, scheduler, repair, encoders) {}

  RenderLog log;
  RenderScheduler scheduler;
  RendererLifecycle lifecycle;
  RendererRepair repair;
  EncoderPool encoders;
  FrameDrawer drawer;
  std::vector<std::unique_ptr<RenderThread>> threads;  // [0] the primary; fixed once started

  RenderThreadParts for_threads(RoomRegistry& rooms) {
    return {scheduler, lifecycle, repair, drawer, log, rooms};
  }
};

RenderService::RenderService(RenderServiceOptions options, Metrics& metrics)
    : options_(std::move(options)), parts_(std::make_unique<Parts>(options_, metrics)) {}

RenderService::~RenderService() { stop(); }

void RenderService::start(RoomRegistry& rooms, GiveUp give_up) {
  parts_->repair.start(std::move(give_up));
  auto& primary =
      *parts_->threads.emplace_back(std::make_unique<RenderThread>(0, parts_->for_threads(rooms)));
  std::promise<int> ready;
  auto render_threads = ready.get_future();
  primary.start_primary(ready);
  int threads = 1;
  try {
    threads = render_threads.get();
  } catch (...) {
    parts_->threads.clear();  // joins the primary, which has ended
    throw;
  }
  parts_->encoders.start(options_.encoder_threads);
  start_helpers(rooms, threads);
}

void RenderService::start_helpers(RoomRegistry& rooms, int render_threads) {
  parts_->lifecycle.add_helpers(render_threads);
  // The server listens once every render thread is drawing (or has said why it is not).
  std::vector<std::future<void>> tried;
  for (int i = 1; i < render_threads; ++i) {
    auto& helper = *parts_->threads.emplace_back(
        std::make_unique<RenderThread>(i, parts_->for_threads(rooms)));
    tried.push_back(helper.start_helper());
  }
  for (auto& t : tried) t.wait();
}

void RenderService::stop() {
  if (!parts_->scheduler.stop()) return;
  for (auto& t : parts_->threads) t->join();
  parts_->encoders.stop();
  for (auto& s : parts_->scheduler.take_snapshots()) s.done(nullptr, "the server is shutting down");
}

void RenderService::wake() { parts_->scheduler.wake(); }

bool RenderService::snapshot(std::shared_ptr<Room> room, std::optional<double> t, SnapshotDone done,
                             ImageEncoding encoding) {
  return parts_->scheduler.queue_snapshot(Snapshot{std::move(room), t, std::move(done), encoding});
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

std::size_t RenderService::variant_drawn(const Room& room) {
  return render::variant_of(room.state()->params);
}

bool RenderService::try_shader(std::shared_ptr<Room> room,
                               std::shared_ptr<const shader::SceneShader> shader,
                               std::size_t variant, std::function<void(std::exception_ptr)> built) {
  // A refusal (renderer being rebuilt, shutting down) comes through `done`, as for a frame.
  SnapshotDone refused = [built](FramePtr, const std::string& why) {
    built(std::make_exception_ptr(std::runtime_error(why)));
  };
  return parts_->scheduler.queue_snapshot(
      Snapshot{std::move(room), std::nullopt, std::move(refused), ImageEncoding::Jpeg,
               ShaderTrial{std::move(shader), variant, std::move(built)}});
}

RendererInfo RenderService::info() const { return parts_->lifecycle.info(); }

RendererHealth RenderService::health() const { return parts_->repair.health(); }

std::vector<std::string> RenderService::texture_names(const std::filesystem::path& texture_dir) {
  return render::texture_names(texture_dir);
}

}  // namespace litstream::stream
