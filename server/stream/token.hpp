// Room and admin tokens: SHA-256, salted hashes and a constant-time comparison. A token is
// hashed as soon as it arrives; only its salted hash is kept, compared and saved.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace litstream::stream {

using Digest = std::array<std::uint8_t, 32>;
using Salt = std::array<std::uint8_t, 16>;

Digest sha256(std::string_view data);

struct TokenHash {
  Salt salt{};
  Digest hash{};  // sha256(salt || token)
};

// A fresh random salt (std::random_device) and the hash of `token` with it.
TokenHash hash_token(std::string_view token);
TokenHash hash_token(std::string_view token, const Salt& salt);
// A new token for someone to type: 16 characters of a-z and 2-7 (base32), 80 random bits.
std::string new_token();
// Hashes `candidate` with h's salt and compares all 32 bytes without an early exit.
bool token_matches(const TokenHash& h, std::string_view candidate);

std::string to_hex(const std::uint8_t* data, std::size_t size);
// Exactly 2*N hex digits into `out`; false otherwise.
template <std::size_t N>
bool from_hex(std::string_view text, std::array<std::uint8_t, N>& out);

}  // namespace litstream::stream
