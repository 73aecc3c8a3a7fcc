// Who draws a class's pictures (POST /api/class/render, --default-render; docs/classroom.md):
// the server (JPEG frames), the students' browsers, or "auto" (the browser where the page can
// draw, the server otherwise). The pages decide per tab; the server only tells them.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace litstream::stream {

enum class RenderChoice { Server, Browser, Auto };

inline constexpr std::array<std::string_view, 3> kRenderChoiceNames{"server", "browser", "auto"};

constexpr std::string_view render_choice_name(RenderChoice c) {
  return kRenderChoiceNames[static_cast<std::size_t>(c)];
}

// "server", "browser" or "auto" exactly; nullopt for anything else.
constexpr std::optional<RenderChoice> parse_render_choice(std::string_view name) {
  for (std::size_t i = 0; i < kRenderChoiceNames.size(); ++i)
    if (kRenderChoiceNames[i] == name) return static_cast<RenderChoice>(i);
  return std::nullopt;
}

}  // namespace litstream::stream
