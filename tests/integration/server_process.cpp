#include "server_process.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace litstream::itest {

namespace {

std::vector<char*> c_args(std::vector<std::string>& args) {
  std::vector<char*> out;
  for (auto& a : args) out.push_back(a.data());
  out.push_back(nullptr);
  return out;
}

}  // namespace

ServerProcess::ServerProcess(std::vector<std::string> args,
                             std::vector<std::pair<std::string, std::string>> env,
                             std::string stderr_file) {
  std::vector<std::string> argv{LITSTREAM_BINARY, "serve",
                                "--host",         "127.0.0.1",
                                "--port",         "0",
                                "--shaders",      std::string(LITSTREAM_SOURCE_DIR) + "/shaders",
                                "--threads",      "2"};
  // Defaults a test may replace with its own.
  const auto given = [&](const char* option) {
    return std::find(args.begin(), args.end(), option) != args.end();
  };
  if (!given("--encoders")) argv.insert(argv.end(), {"--encoders", "2"});
  if (!given("--textures"))
    argv.insert(argv.end(), {"--textures", std::string(LITSTREAM_SOURCE_DIR) + "/textures"});
  for (auto& a : args) argv.push_back(std::move(a));
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    if (!stderr_file.empty()) {
      const int err = open(stderr_file.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
      if (err >= 0) {
        dup2(err, STDERR_FILENO);
        close(err);
      }
    }
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    auto cargs = c_args(argv);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  close(fds[1]);
  stdout_fd_ = fds[0];
  // Read stdout until the listening line, for at most 30 s.
  std::string out;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < deadline) {
    pollfd p{stdout_fd_, POLLIN, 0};
    if (poll(&p, 1, 100) > 0) {
      char buf[256];
      const ssize_t n = read(stdout_fd_, buf, sizeof buf);
      if (n <= 0) break;
      out.append(buf, static_cast<std::size_t>(n));
      const auto at = out.find("listening on http://127.0.0.1:");
      if (at != std::string::npos && out.find('\n', at) != std::string::npos) {
        port_ = static_cast<std::uint16_t>(std::stoi(out.substr(at + 30)));
        return;
      }
    }
  }
  terminate(std::chrono::milliseconds(2000));
  throw std::runtime_error("the server did not print its listening line; stdout: " + out);
}

ServerProcess::~ServerProcess() {
  if (pid_ > 0) {
    const pid_t pid = pid_;
    const auto limit = stop_limit();
    const int status = terminate(limit);
    if (status != 0)
      ADD_FAILURE() << "litstream serve (pid " << pid << ") did not exit 0 on SIGTERM within "
                    << limit.count() << " ms: status " << status
                    << " (a crash, or a sanitizer report: scripts/sanitize.sh prints those)";
  }
  if (stdout_fd_ >= 0) close(stdout_fd_);
}

int ServerProcess::terminate(std::chrono::milliseconds limit, std::chrono::milliseconds* took) {
  send_sigterm();
  return wait_stopped(limit, took);
}

void ServerProcess::send_sigterm() {
  if (pid_ <= 0) return;
  sigterm_sent_ = std::chrono::steady_clock::now();
  kill(pid_, SIGTERM);
}

int ServerProcess::wait_stopped(std::chrono::milliseconds limit, std::chrono::milliseconds* took) {
  if (pid_ <= 0) return -1;
  const auto start = sigterm_sent_;
  int status = 0;
  while (std::chrono::steady_clock::now() - start < limit) {
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      if (took)
        *took = std::chrono::duration_cast<std::chrono::milliseconds>(
            std::chrono::steady_clock::now() - start);
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid_, SIGKILL);
  waitpid(pid_, &status, 0);
  pid_ = -1;
  if (took) *took = limit;
  return -1;
}

std::optional<int> ServerProcess::wait_exit(std::chrono::milliseconds limit) {
  if (pid_ <= 0) return std::nullopt;
  const auto give_up = std::chrono::steady_clock::now() + limit;
  int status = 0;
  while (std::chrono::steady_clock::now() < give_up) {
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

std::size_t ServerProcess::rss_kib() const {
  std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoul(line.substr(6));
  return 0;
}

double slowdown() {
  const char* v = std::getenv("LITSTREAM_TEST_SLOWDOWN");
  const double f = v ? std::atof(v) : 1.0;
  return f >= 1.0 ? f : 1.0;
}

std::chrono::milliseconds stop_limit() { return scaled(std::chrono::seconds(20)); }

std::chrono::milliseconds scaled(std::chrono::milliseconds d) {
  return std::chrono::milliseconds(static_cast<long>(static_cast<double>(d.count()) * slowdown()));
}

std::string file_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::pair<int, std::string> run_command(const std::vector<std::string>& argv_in) {
  std::vector<std::string> argv = argv_in;
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(fds[1], STDOUT_FILENO);
    close(fds[0]);
    close(fds[1]);
    auto cargs = c_args(argv);
    execv(cargs[0], cargs.data());
    _exit(127);
  }
  close(fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(fds[0], buf, sizeof buf)) > 0) out.append(buf, static_cast<std::size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

ScratchDir::ScratchDir(const std::string& tag)
    : path(std::filesystem::temp_directory_path() /
           ("litstream-" + tag + "-" + std::to_string(::getpid()))) {
  std::filesystem::remove_all(path);
  std::filesystem::create_directories(path);
}

ScratchDir::~ScratchDir() {
  std::error_code ec;  // a destructor does not throw
  std::filesystem::remove_all(path, ec);
}

}  // namespace litstream::itest
