// Forwards to the renderer's CPU-only exports (see scene_export.hpp).
#include "stream/scene_export.hpp"

#include "render/scene_gltf.hpp"
#include "render/texture_bytes.hpp"

namespace litstream::stream {

std::vector<std::uint8_t> scene_glb(const params::Params& params, double t,
                                    const std::filesystem::path& texture_dir) {
  return render::scene_glb(params, t, texture_dir);
}

TextureFile texture_file(const std::filesystem::path& texture_dir, std::string_view name) {
  auto t = render::texture_exact(texture_dir, name);
  return {std::move(t.media_type), std::move(t.bytes)};
}

}  // namespace litstream::stream
