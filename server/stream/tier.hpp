// The quality tiers of a room's frame (docs/performance.md, "Quality per link"): the full frame,
// a lighter one (same size, lower JPEG quality) and a small one (half size). A viewer takes the
// tier its link carries; the room encodes each tier only while some viewer takes it.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace litstream::stream {

// Heaviest first: a step down is the next one.
enum class Tier : std::uint8_t { Full, Lighter, Small };
inline constexpr std::size_t kTierCount = 3;
inline constexpr std::array<std::string_view, kTierCount> kTierNames{"full", "lighter", "small"};

inline std::string_view tier_name(Tier t) { return kTierNames[static_cast<std::size_t>(t)]; }
inline std::optional<Tier> parse_tier(std::string_view name) {
  for (std::size_t i = 0; i < kTierCount; ++i)
    if (kTierNames[i] == name) return static_cast<Tier>(i);
  return std::nullopt;
}
inline Tier lighter_of(Tier a, Tier b) { return std::max(a, b); }

// What a frame is for, which decides each viewer's tier for it: a frame of the animation or of
// a slow change (its link's tier), one of a drag (changes faster than 5 a second while paused:
// at most the lighter tier), or the still that follows a drag (full, where the link takes it).
enum class FrameRole : std::uint8_t { Live, Interactive, Still };
inline std::string_view role_name(FrameRole r) {
  constexpr std::array<std::string_view, 3> kNames{"live", "interactive", "still"};
  return kNames[static_cast<std::size_t>(r)];
}

// The JPEG quality of a tier at the room's stream.quality: the lighter tier at most 50, the
// small one at most 70 (at 640x480 about a third of the full frame's bytes). A drag's frames
// are at most 50 at either size; the full tier stays at stream.quality (only a pinned viewer
// takes it during a drag).
inline int tier_quality(Tier t, int quality, FrameRole role = FrameRole::Live) {
  if (t == Tier::Full) return quality;
  if (t == Tier::Lighter || role == FrameRole::Interactive) return std::min(quality, 50);
  return std::min(quality, 70);
}

// A set of tiers (the tiers to encode for one frame).
class TierSet {
 public:
  void add(Tier t) { bits_ |= bit(t); }
  bool has(Tier t) const { return (bits_ & bit(t)) != 0; }
  bool empty() const { return bits_ == 0; }
  bool operator==(const TierSet&) const = default;

 private:
  static std::uint8_t bit(Tier t) { return static_cast<std::uint8_t>(1u << static_cast<int>(t)); }
  std::uint8_t bits_ = 0;
};

}  // namespace litstream::stream
