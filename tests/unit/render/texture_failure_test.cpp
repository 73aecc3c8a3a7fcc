// A texture file that cannot be decoded fails only the frames that use it, as a
// FrameInputError that names the file (not the server's folders); other textures keep
// rendering, and once the file is fixed on disk it renders without a restart.
#include <gtest/gtest.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>

#include "render/render_errors.hpp"
#include "render/renderer.hpp"

namespace litstream::render {
namespace {

const std::filesystem::path kSource = LITSTREAM_SOURCE_DIR;

std::string failure_of(Renderer& r, const std::string& texture) {
  params::Params p;
  p.stream.width = 96;
  p.stream.height = 64;
  p.texture = texture;
  RgbaFrame f;
  try {
    r.render(p, 0.0, f);
  } catch (const FrameInputError& e) {
    return e.what();
  }
  EXPECT_EQ(f.width, 96);
  return {};
}

TEST(TextureFailure, ABrokenFileFailsItsFramesOnlyUntilItIsFixed) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("litstream-broken-tex-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "broken.jpg", std::ios::binary) << std::string(2000, '\x5a');
  Renderer r({kSource / "shaders", dir});

  const std::string first = failure_of(r, "broken");
  EXPECT_NE(first.find("broken.jpg"), std::string::npos) << first;
  EXPECT_EQ(first.find(dir.string()), std::string::npos)
      << "the message shows the folder: " << first;
  EXPECT_EQ(failure_of(r, "checker"), "");    // other textures are fine
  EXPECT_EQ(failure_of(r, "broken"), first);  // the same failure, the same words
  EXPECT_NE(failure_of(r, "no-such-texture").find("no-such-texture"), std::string::npos);

  std::filesystem::copy_file(kSource / "textures" / "seigaiha.jpg", dir / "broken.jpg",
                             std::filesystem::copy_options::overwrite_existing);
  EXPECT_EQ(failure_of(r, "broken"), "");  // fixed on disk: it renders now
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace litstream::render
