// One line per event on stderr: "2026-12-12T20:31:00Z INFO  render: message".
// The threshold comes from LITSTREAM_LOG (debug|info|warn|error, default info), read once.
#pragma once

#include <string_view>

namespace litstream::log {

enum class Level { Debug = 0, Info = 1, Warn = 2, Error = 3 };

bool enabled(Level level);
void write(Level level, std::string_view component, std::string_view message);

inline void debug(std::string_view c, std::string_view m) { write(Level::Debug, c, m); }
inline void info(std::string_view c, std::string_view m) { write(Level::Info, c, m); }
inline void warn(std::string_view c, std::string_view m) { write(Level::Warn, c, m); }
inline void error(std::string_view c, std::string_view m) { write(Level::Error, c, m); }

}  // namespace litstream::log
