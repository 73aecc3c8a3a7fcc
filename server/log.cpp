#include "log.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <string>

namespace litstream::log {

namespace {

Level threshold() {
  static const Level level = [] {
    const char* env = std::getenv("LITSTREAM_LOG");
    const std::string_view v = env ? env : "info";
    if (v == "debug") return Level::Debug;
    if (v == "warn") return Level::Warn;
    if (v == "error") return Level::Error;
    return Level::Info;
  }();
  return level;
}

const char* name(Level level) {
  switch (level) {
    case Level::Debug: return "DEBUG";
    case Level::Info: return "INFO ";
    case Level::Warn: return "WARN ";
    case Level::Error: return "ERROR";
  }
  return "?";
}

}  // namespace

bool enabled(Level level) { return level >= threshold(); }

void write(Level level, std::string_view component, std::string_view message) {
  if (!enabled(level)) return;
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", &utc);
  // One fprintf per line so lines from different threads do not interleave.
  std::fprintf(stderr, "%s %s %.*s: %.*s\n", stamp, name(level), int(component.size()),
               component.data(), int(message.size()), message.data());
}

}  // namespace litstream::log
