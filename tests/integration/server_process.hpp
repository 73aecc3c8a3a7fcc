// Test support: the real litstream server as a child process on 127.0.0.1 with a free port.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace litstream::itest {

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
  int terminate(std::chrono::milliseconds limit, std::chrono::milliseconds* took = nullptr);
  std::size_t rss_kib() const;  // resident memory from /proc/PID/status

 private:
  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::uint16_t port_ = 0;
};

// Runs a command, returns (exit status, stdout).
std::pair<int, std::string> run_command(const std::vector<std::string>& argv);

}  // namespace litstream::itest
