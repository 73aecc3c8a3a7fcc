// Parsing and counting the test-only renderer faults (see fault_injection.hpp).
#include "stream/fault_injection.hpp"

#include <charconv>
#include <stdexcept>

namespace litstream::stream {

namespace {

std::int64_t count_of(std::string_view item, std::string_view value) {
  std::int64_t n = -1;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), n);
  if (ec != std::errc() || end != value.data() + value.size() || n < 0)
    throw std::invalid_argument(std::string(kFaultInjectEnv) + ": '" + std::string(item) +
                                "' needs a whole number >= 0 after the colon");
  return n;
}

}  // namespace

FaultInjection FaultInjection::parse(std::string_view spec) {
  FaultInjection f;
  while (!spec.empty()) {
    const auto comma = spec.find(',');
    const std::string_view item = spec.substr(0, comma);
    spec = comma == std::string_view::npos ? std::string_view() : spec.substr(comma + 1);
    const auto colon = item.find(':');
    const std::string_view name = item.substr(0, colon);
    const std::string_view value =
        colon == std::string_view::npos ? std::string_view() : item.substr(colon + 1);
    if (name == "context-lost-after") f.lose_after_ = count_of(item, value);
    else if (name == "recreate-fails") f.recreate_failures_ = count_of(item, value);
    else if (item == "hang-own-shader") f.hang_own_shader_ = true;
    else
      throw std::invalid_argument(
          std::string(kFaultInjectEnv) + ": unknown fault '" + std::string(item) +
          "'; known: context-lost-after:N, recreate-fails:M, hang-own-shader");
  }
  return f;
}

std::string FaultInjection::describe() const {
  std::string out;
  if (lose_after_ >= 0)
    out += "the GL context is reported lost after " + std::to_string(lose_after_) + " frames";
  if (recreate_failures_ > 0) {
    if (!out.empty()) out += ", ";
    out += "the next " + std::to_string(recreate_failures_) + " renderer rebuilds fail";
  }
  if (hang_own_shader_) {
    if (!out.empty()) out += ", ";
    out += "frames drawn with a room's own shader hang";
  }
  return out.empty() ? "none" : out;
}

bool FaultInjection::lose_context_now() {
  if (lose_after_ < 0) return false;
  return lose_after_-- == 0;
}

bool FaultInjection::fail_recreate_now() {
  if (recreate_failures_ <= 0) return false;
  --recreate_failures_;
  return true;
}

}  // namespace litstream::stream
