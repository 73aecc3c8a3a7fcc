// The real server as a child process of the bench: `EXE serve --host 127.0.0.1 --port 0 ...`,
// its port from the "listening on" line, and its CPU time and memory from /proc.
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <string>
#include <vector>

namespace litstream::bench {

class ServerChild {
 public:
  // Starts the server and waits (at most 30 s) for its listening line; throws
  // std::runtime_error with the tail of its stderr when it does not come.
  ServerChild(const std::string& exe, const std::vector<std::string>& extra_args);
  ~ServerChild();  // SIGTERM, then SIGKILL after 3 s
  ServerChild(const ServerChild&) = delete;
  ServerChild& operator=(const ServerChild&) = delete;

  std::uint16_t port() const { return port_; }
  pid_t pid() const { return pid_; }
  double cpu_seconds() const;   // utime + stime from /proc/PID/stat
  std::size_t rss_kib() const;  // VmRSS
  std::size_t hwm_kib() const;  // VmHWM: peak resident memory
  std::string stderr_tail(std::size_t bytes = 2000) const;
  // Stops the server; its exit status (-1 when it had to be killed).
  int stop();

 private:
  std::size_t status_field(const char* name) const;

  pid_t pid_ = -1;
  int stdout_fd_ = -1;
  std::string stderr_path_;
  std::uint16_t port_ = 0;
};

}  // namespace litstream::bench
