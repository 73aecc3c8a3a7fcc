// Strong entity tags of response bodies, and If-None-Match against one (RFC 9110 13.1.2), so
// a client revalidates a large body (scene.glb) with a 304 instead of fetching it again.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace litstream::net {

// "\"<16 hex digits>\"": FNV-1a 64 of the bytes.
std::string strong_etag(std::span<const std::uint8_t> bytes);

// Whether an If-None-Match value ("*", or a list of tags, weak ones too) names `etag`.
bool none_match_hits(std::string_view if_none_match, std::string_view etag);

}  // namespace litstream::net
