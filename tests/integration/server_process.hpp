// Test support: the real litstream server as a child process on 127.0.0.1 with a free port.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace litstream::itest {

// How long a server may take to exit on SIGTERM before a test calls it hung: far beyond the
// fraction of a second it takes, so that a loaded machine never trips it (how quickly it
// stops is ws_test's to check, against a control server stopped at the same moment).
std::chrono::milliseconds stop_limit();

class ServerProcess {
 public:
  // Starts `litstream serve --host 127.0.0.1 --port 0 <args>` and waits for "listening on".
  // `stderr_file`: when set, the server's stderr (its log) goes to that file (appended).
  explicit ServerProcess(std::vector<std::string> args = {},
                         std::vector<std::pair<std::string, std::string>> env = {},
                         std::string stderr_file = {});
  ~ServerProcess();
  ServerProcess(const ServerProcess&) = delete;
  ServerProcess& operator=(const ServerProcess&) = delete;

  std::uint16_t port() const { return port_; }
  pid_t pid() const { return pid_; }
  // Sends SIGTERM and waits up to `limit`; the exit status (-1 if it had to be killed).
  // A server the test did not stop itself is stopped by the destructor, and the current test
  // fails unless it exits 0: a crash or a sanitizer report in the server (exit status 1 or
  // 66, or a signal) fails the test that drove it even when every answer looked right.
  int terminate(std::chrono::milliseconds limit = stop_limit(),
                std::chrono::milliseconds* took = nullptr);
  // terminate() in two halves, for servers stopped together: the signal, then the wait.
  void send_sigterm();
  int wait_stopped(std::chrono::milliseconds limit, std::chrono::milliseconds* took = nullptr);
  // Waits up to `limit` for the server to exit by itself: its exit status (-1: killed by a
  // signal), or nullopt while it still runs.
  std::optional<int> wait_exit(std::chrono::milliseconds limit);
  std::size_t rss_kib() const;  // resident memory from /proc/PID/status

 private:
  pid_t pid_ = -1;
  std::chrono::steady_clock::time_point sigterm_sent_;
  int stdout_fd_ = -1;
  std::uint16_t port_ = 0;
};

// How much slower than a plain build this one runs (LITSTREAM_TEST_SLOWDOWN, set by
// scripts/sanitize.sh; at least 1): timing limits multiply by it.
double slowdown();
// d stretched by slowdown(), for waits and limits that a slower build needs longer for.
std::chrono::milliseconds scaled(std::chrono::milliseconds d);

// A file's whole content ("" when it cannot be read): logs and saved state the server wrote.
std::string file_text(const std::filesystem::path& path);

// Runs a command, returns (exit status, stdout).
std::pair<int, std::string> run_command(const std::vector<std::string>& argv);

// A fresh, empty folder for one test (e.g. a server's --state-dir), removed with all in it
// afterwards. `tag` and the test process's id keep tests running side by side apart.
struct ScratchDir {
  std::filesystem::path path;
  explicit ScratchDir(const std::string& tag);
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
};

}  // namespace litstream::itest
