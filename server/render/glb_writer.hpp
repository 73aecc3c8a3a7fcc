// A glTF 2.0 binary (GLB) in the making: the JSON document, the one binary buffer, and the
// bufferViews and accessors that point into it; finish() packs header, JSON and BIN chunks.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <nlohmann/json.hpp>

namespace litstream::render {

namespace gltf {
inline constexpr int kArrayBuffer = 34962;         // vertex attributes
inline constexpr int kElementArrayBuffer = 34963;  // indices
inline constexpr int kFloat = 5126;
inline constexpr int kUnsignedInt = 5125;
}  // namespace gltf

class GlbWriter {
 public:
  nlohmann::json& json() { return json_; }

  // Appends `bytes` (4-byte aligned) as a bufferView; target 0: none (images); stride 0: none.
  int add_buffer_view(std::span<const std::uint8_t> bytes, int target = 0, int stride = 0);
  // An accessor into a bufferView; `extra` (min/max, normalized...) is merged in.
  int add_accessor(int buffer_view, std::size_t byte_offset, int component_type, std::size_t count,
                   const char* type, nlohmann::json extra = nlohmann::json::object());
  // Appends `value` to the top-level array `key` and returns its index.
  int add(const char* key, nlohmann::json value);

  std::vector<std::uint8_t> finish();

 private:
  nlohmann::json json_ = nlohmann::json::object();
  std::vector<std::uint8_t> bin_;
};

}  // namespace litstream::render
