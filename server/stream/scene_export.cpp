// Forwards to the renderer's glTF export (see scene_export.hpp).
#include "stream/scene_export.hpp"

#include "render/scene_gltf.hpp"

namespace litstream::stream {

std::vector<std::uint8_t> scene_glb(const params::Params& params, double t,
                                    const std::filesystem::path& texture_dir) {
  return render::scene_glb(params, t, texture_dir);
}

}  // namespace litstream::stream
