#include "stream/render_thread.hpp"

#include <cstdlib>
#include <exception>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "log.hpp"
#include "stream/frame_drawer.hpp"
#include "stream/render_log.hpp"
#include "stream/renderer_repair.hpp"
#include "stream/room_registry.hpp"

namespace litstream::stream {

RenderThread::RenderThread(int index, RenderThreadParts parts) : parts_(parts) {
  slot_.index = index;
  cursor_.takes_snapshots = slot_.primary();
}

RenderThread::~RenderThread() { join(); }

void RenderThread::start_primary(std::promise<int>& ready) {
  thread_ = std::thread([this, &ready] { run(&ready); });
}

std::future<void> RenderThread::start_helper() {
  auto tried = first_try_.emplace().get_future();
  thread_ = std::thread([this] { run(nullptr); });
  return tried;
}

void RenderThread::join() {
  if (thread_.joinable()) thread_.join();
}

void RenderThread::run(std::promise<int>* ready) {
  if (ready && !build_first_renderer(*ready)) return;
  auto& scheduler = parts_.scheduler;
  Lock lock = scheduler.lock();
  while (!scheduler.stopping(lock)) {
    if (parts_.lifecycle.outdated(slot_)) {  // another thread found it broken
      drop_renderer(lock);
    } else if (!slot_.renderer) {
      if (slot_.primary()) wait_for_renderer(lock);
      else make_helper_renderer(lock);
    } else if (!scheduler.buffer_free(lock)) {
      scheduler.wait(lock);  // every buffer is in use: a release wakes us
    } else {
      draw_or_wait(lock);
    }
  }
  drop_renderer(lock);
  tried();
}

bool RenderThread::build_first_renderer(std::promise<int>& ready) {
  int render_threads = 1;
  try {
    render_threads = parts_.lifecycle.build_first(slot_);
    parts_.scheduler.make_buffers(render_threads);
  } catch (...) {
    slot_.renderer.reset();
    ready.set_exception(std::current_exception());
    return false;
  }
  ready.set_value(render_threads);
  return true;
}

void RenderThread::drop_renderer(Lock& lock) {
  lock.unlock();
  parts_.lifecycle.drop(slot_);
  lock.lock();
}

void RenderThread::wait_for_renderer(Lock& lock) {
  auto& repair = parts_.repair;
  parts_.scheduler.refuse_snapshots(
      lock, repair.gave_up_at()
                ? "render failed: the renderer could not be rebuilt; the server is exiting"
                : "render failed: the renderer is being rebuilt after: " + repair.last_error());
  if (parts_.scheduler.stopping(lock)) return;
  if (const auto gave_up_at = repair.gave_up_at()) return wait_to_be_stopped(lock, *gave_up_at);
  if (const auto next_attempt = repair.next_attempt(); Clock::now() < next_attempt) {
    parts_.scheduler.wait(lock, next_attempt);
    return;
  }
  lock.unlock();
  if (repair.rebuild(slot_)) redraw_every_room();
  lock.lock();
}

void RenderThread::wait_to_be_stopped(Lock& lock, Clock::time_point gave_up_at) {
  // The owner stops us (the scheduler's stop()); should that hang, the process ends anyway.
  if (!parts_.repair.exits_on_give_up()) {
    parts_.scheduler.wait(lock);
  } else if (Clock::now() - gave_up_at < kGiveUpGrace) {
    parts_.scheduler.wait(lock, gave_up_at + kGiveUpGrace);
  } else {
    log::error("render", "the server did not stop within " + std::to_string(kGiveUpGrace.count()) +
                             " s of giving up; exiting now");
    std::_Exit(kExitRendererGaveUp);
  }
}

void RenderThread::make_helper_renderer(Lock& lock) {
  const auto epoch = parts_.lifecycle.helper_epoch(slot_);
  if (!epoch) {
    tried();
    parts_.scheduler.wait(lock);  // the primary's renderer proving itself, or the next epoch
    return;
  }
  lock.unlock();
  parts_.lifecycle.build_helper(slot_, *epoch);
  lock.lock();
  tried();
}

void RenderThread::draw_or_wait(Lock& lock) {
  auto& scheduler = parts_.scheduler;
  const std::uint64_t generation = scheduler.look(lock, cursor_);
  lock.unlock();
  DueRoom due = pick_due_room(Clock::now());
  lock.lock();
  if (scheduler.stopping(lock) || draw_next(lock, due)) return;
  const auto next = due.due;
  due.room.reset();                                     // hold no room alive while waiting
  if (scheduler.woken_since(lock, generation)) return;  // something changed while we looked
  wait_for_work(lock, next);
}

DueRoom RenderThread::pick_due_room(Clock::time_point now) {
  parts_.rooms.list(cursor_.room_list);
  if (slot_.primary()) parts_.log.summaries(now);
  DueRoom due = stream::pick_due_room(cursor_.room_list, cursor_.busy, cursor_.round_robin, now);
  cursor_.room_list.clear();  // the rooms stay alive only through `due`
  return due;
}

bool RenderThread::draw_next(Lock& lock, const DueRoom& due) {
  Claim claim = parts_.scheduler.claim(lock, cursor_, due);
  switch (claim.kind) {
    case Claim::Kind::Nothing: return false;
    case Claim::Kind::TryAgain: return true;
    case Claim::Kind::Snapshot: draw_snapshot(lock, claim); return true;
    case Claim::Kind::Live: draw_live(lock, claim, due); return true;
  }
  return false;
}

void RenderThread::draw_snapshot(Lock& lock, Claim& claim) {
  Snapshot& s = claim.snapshot;
  const Room* room = s.room.get();
  lock.unlock();
  if (s.trial) {  // a shader to build, no frame: the buffer goes back unused
    parts_.drawer.try_shader(slot_, *s.trial);
    lock.lock();
    parts_.scheduler.finish(lock, room, claim.buffer);
    return;
  }
  RenderJob job = s.room->snapshot_job(s.t);
  parts_.drawer.draw(slot_, claim.buffer, std::move(s.room), std::move(job), std::move(s.done),
                     s.encoding);
  lock.lock();
  parts_.scheduler.finish(lock, room);
}

void RenderThread::draw_live(Lock& lock, const Claim& claim, const DueRoom& due) {
  lock.unlock();
  auto job = due.room->begin_render(Clock::now());
  if (job) {
    cursor_.round_robin = due.index + 1;
    if (job->states) parts_.drawer.send_frame_state(*due.room, *job);
  }
  const bool drawn = job && job->pixels;
  if (drawn) parts_.drawer.draw(slot_, claim.buffer, due.room, std::move(*job), nullptr);
  lock.lock();
  parts_.scheduler.finish(lock, due.room.get(),
                          drawn ? std::nullopt : std::optional<int>(claim.buffer));
}

void RenderThread::wait_for_work(Lock& lock, std::optional<Clock::time_point> due) {
  if (slot_.primary() && parts_.repair.failing()) {
    // Frames failed and none is due to tell whether the renderer works: ask a probe frame
    // rather than leave the renderer marked as failing (and /healthz unhealthy).
    lock.unlock();
    parts_.repair.probe(slot_);
    lock.lock();
    return;
  }
  if (slot_.primary()) {
    if (const auto summary = parts_.log.next_summary(); summary && (!due || *summary < *due))
      due = summary;
  }
  parts_.scheduler.wait(lock, due);
}

void RenderThread::redraw_every_room() {
  std::vector<std::shared_ptr<Room>> rooms;
  parts_.rooms.list(rooms);
  for (const auto& r : rooms) r->redraw();
}

void RenderThread::tried() {
  if (first_try_) first_try_->set_value();
  first_try_.reset();
}

}  // namespace litstream::stream
