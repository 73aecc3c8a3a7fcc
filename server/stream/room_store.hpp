// Saves rooms (name, parameters, params version, salted token hash, lock, own shader), the
// teacher's spotlights and the classes' render settings to DIR/rooms.json and loads them at start.
// Writes are atomic (temp file + fsync + rename), debounced on a writer thread, and flushed by
// stop(). A file that cannot be read is moved aside (rooms.json.corrupt-<time>).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "stream/token.hpp"

namespace litstream::stream {

struct StoredRoom {
  std::string name;
  std::string params_json;  // the parameter document as JSON text
  std::uint64_t version = 1;
  std::optional<TokenHash> token;
  bool locked = false;
  // Its shader: its own lighting.glsl / deform.glsl (nullopt: the lecture's) and their version.
  std::uint64_t shader_version = 1;
  std::optional<std::string> lighting;
  std::optional<std::string> deform;
};

// Everything saved: the rooms, and the spotlights (class name, "" for the whole server → the
// room shown).
struct StoredState {
  std::vector<StoredRoom> rooms;
  std::map<std::string, std::string> spotlights;
  // The render settings: class ("" : the whole server) → "server", "browser" or "auto".
  std::map<std::string, std::string> renders;
};

class RoomStore {
 public:
  using Snapshot = std::function<StoredState()>;

  // `dir` empty: persistence off (load() returns nothing, schedule() does nothing).
  explicit RoomStore(std::filesystem::path dir);
  ~RoomStore();
  RoomStore(const RoomStore&) = delete;
  RoomStore& operator=(const RoomStore&) = delete;

  bool enabled() const { return !dir_.empty(); }
  const std::filesystem::path& file() const { return file_; }

  // The saved rooms; a corrupt file is logged with the reason, renamed aside, and yields none.
  StoredState load();
  // Starts the writer thread; `snapshot` is called on it to get what to save.
  void start(Snapshot snapshot);
  // Something changed: saved within the debounce delay.
  void schedule();
  // Writes now when something is unsaved, then stops the thread. Idempotent.
  void stop();

 private:
  void run();
  bool write(const StoredState& state);  // atomic; logs failures

  const std::filesystem::path dir_;
  const std::filesystem::path file_;
  Snapshot snapshot_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool dirty_ = false;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace litstream::stream
