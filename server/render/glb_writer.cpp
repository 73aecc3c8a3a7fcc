// GLB packing (see glb_writer.hpp): 12-byte header, then JSON and BIN chunks, each padded to
// 4 bytes (JSON with spaces, BIN with zeros), as the glTF 2.0 specification requires.
#include "render/glb_writer.hpp"

#include <string>

namespace litstream::render {

namespace {

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));  // little endian
}

void pad(std::vector<std::uint8_t>& bytes, std::uint8_t with) {
  while (bytes.size() % 4 != 0) bytes.push_back(with);
}

void put_chunk(std::vector<std::uint8_t>& out, std::uint32_t type,
               const std::vector<std::uint8_t>& data) {
  put_u32(out, std::uint32_t(data.size()));
  put_u32(out, type);
  out.insert(out.end(), data.begin(), data.end());
}

}  // namespace

int GlbWriter::add(const char* key, nlohmann::json value) {
  auto& list = json_[key];
  if (!list.is_array()) list = nlohmann::json::array();
  list.push_back(std::move(value));
  return int(list.size()) - 1;
}

int GlbWriter::add_buffer_view(std::span<const std::uint8_t> bytes, int target, int stride) {
  pad(bin_, 0);
  nlohmann::json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes.size()}};
  if (stride > 0) view["byteStride"] = stride;
  if (target != 0) view["target"] = target;
  bin_.insert(bin_.end(), bytes.begin(), bytes.end());
  return add("bufferViews", std::move(view));
}

int GlbWriter::add_accessor(int buffer_view, std::size_t byte_offset, int component_type,
                            std::size_t count, const char* type, nlohmann::json extra) {
  nlohmann::json accessor = {{"bufferView", buffer_view},
                             {"byteOffset", byte_offset},
                             {"componentType", component_type},
                             {"count", count},
                             {"type", type}};
  accessor.update(extra);
  return add("accessors", std::move(accessor));
}

std::vector<std::uint8_t> GlbWriter::finish() {
  pad(bin_, 0);
  json_["buffers"] = nlohmann::json::array({{{"byteLength", bin_.size()}}});
  const std::string text = json_.dump();
  std::vector<std::uint8_t> json_bytes(text.begin(), text.end());
  pad(json_bytes, ' ');
  std::vector<std::uint8_t> out;
  const std::size_t total = 12 + 8 + json_bytes.size() + 8 + bin_.size();
  out.reserve(total);
  put_u32(out, 0x46546C67);  // "glTF"
  put_u32(out, 2);
  put_u32(out, std::uint32_t(total));
  put_chunk(out, 0x4E4F534A, json_bytes);  // "JSON"
  put_chunk(out, 0x004E4942, bin_);        // "BIN\0"
  return out;
}

}  // namespace litstream::render
