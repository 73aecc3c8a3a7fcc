// One frame on a render thread: draw it with the thread's renderer into the buffer it claimed,
// hand it to the encoders, or count and answer its failure; and a room's frame state (no GL).
// No state and no lock of its own: every render thread calls the one drawer.
#pragma once

#include <memory>
#include <string>

#include "stream/render_recovery.hpp"
#include "stream/render_types.hpp"
#include "stream/room.hpp"

namespace litstream::stream {

class EncoderPool;
class RenderLog;
class RenderScheduler;
class RendererRepair;
struct Metrics;
struct RendererSlot;

class FrameDrawer {
 public:
  FrameDrawer(const RenderServiceOptions& options, Metrics& metrics, RenderLog& log,
              RenderScheduler& scheduler, RendererRepair& repair, EncoderPool& encoders)
      : options_(options), metrics_(metrics), log_(log), scheduler_(scheduler), repair_(repair),
        encoders_(encoders) {}

  // Draws into `buffer` (the caller's, from the scheduler) and hands it to the encoders, or
  // counts the failure and gives the buffer back.
  void draw(RendererSlot& slot, int buffer, std::shared_ptr<Room> room, RenderJob job,
            SnapshotDone done, ImageEncoding encoding = ImageEncoding::Jpeg);
  // Builds the trial's shader variant with the slot's renderer and tells `trial.built`.
  void try_shader(RendererSlot& slot, const ShaderTrial& trial);
  // The frame state of `job` to the room's browser-mode viewers (no GL: it is computed).
  void send_frame_state(Room& room, const RenderJob& job);

 private:
  void frame_failed(RendererSlot& slot, Room& room, FrameFailure failure, const std::string& error);

  const RenderServiceOptions& options_;
  Metrics& metrics_;
  RenderLog& log_;
  RenderScheduler& scheduler_;  // the buffers
  RendererRepair& repair_;
  EncoderPool& encoders_;
};

}  // namespace litstream::stream
