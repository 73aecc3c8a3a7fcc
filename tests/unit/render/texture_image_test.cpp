// Texture decoding: a JPEG file decodes to its size and colours; one over the 4096x4096 limit
// is rejected with a message naming the file and its size; built-ins exist by name.
#include <gtest/gtest.h>

#include <turbojpeg.h>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "render/texture_catalog.hpp"
#include "render/texture_image.hpp"

namespace litstream::render {
namespace {

// Writes a solid-colour JPEG of the given size with TurboJPEG.
void write_jpeg(const std::filesystem::path& file, int width, int height, std::uint8_t r,
                std::uint8_t g, std::uint8_t b) {
  std::vector<std::uint8_t> rgb(std::size_t(width) * height * 3);
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = r;
    rgb[i + 1] = g;
    rgb[i + 2] = b;
  }
  tjhandle tj = tjInitCompress();
  unsigned char* jpeg = nullptr;
  unsigned long size = 0;
  ASSERT_EQ(
      tjCompress2(tj, rgb.data(), width, 0, height, TJPF_RGB, &jpeg, &size, TJSAMP_444, 95, 0), 0);
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(jpeg), std::streamsize(size));
  tjFree(jpeg);
  tjDestroy(tj);
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("litstream-" + name + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(TextureImage, DecodesAJpegFile) {
  const auto dir = temp_dir("tex-ok");
  write_jpeg(dir / "solid.jpg", 40, 24, 200, 100, 50);
  const TextureImage img = load_jpeg_texture(dir / "solid.jpg");
  EXPECT_EQ(img.width, 40);
  EXPECT_EQ(img.height, 24);
  ASSERT_EQ(img.rgba.size(), 40u * 24u * 4u);
  EXPECT_NEAR(img.rgba[0], 200, 3);
  EXPECT_NEAR(img.rgba[1], 100, 3);
  EXPECT_NEAR(img.rgba[2], 50, 3);
  EXPECT_EQ(img.rgba[3], 255);
  std::filesystem::remove_all(dir);
}

TEST(TextureImage, RejectsATextureOverTheSizeLimit) {
  const auto dir = temp_dir("tex-big");
  write_jpeg(dir / "huge.jpg", 4097, 8, 10, 20, 30);
  try {
    load_jpeg_texture(dir / "huge.jpg");
    FAIL() << "a 4097x8 texture was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("huge.jpg"), std::string::npos) << what;
    EXPECT_NE(what.find("4097x8"), std::string::npos) << what;
    EXPECT_NE(what.find("4096x4096"), std::string::npos) << what;
  }
  // Exactly at the limit on one side is fine.
  write_jpeg(dir / "edge.jpg", 4096, 8, 10, 20, 30);
  EXPECT_EQ(load_jpeg_texture(dir / "edge.jpg").width, 4096);
  std::filesystem::remove_all(dir);
}

TEST(TextureImage, RejectsAFileThatIsNotAJpeg) {
  const auto dir = temp_dir("tex-bad");
  std::ofstream(dir / "bad.jpg") << "not a jpeg";
  EXPECT_THROW(load_jpeg_texture(dir / "bad.jpg"), std::runtime_error);
  EXPECT_THROW(load_jpeg_texture(dir / "missing.jpg"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(TextureImage, EveryBuiltInNameHasATexture) {
  for (const auto& name : builtin_texture_names()) {
    const auto img = procedural_texture(name);
    ASSERT_TRUE(img.has_value()) << name;
    EXPECT_EQ(img->rgba.size(), std::size_t(img->width) * img->height * 4) << name;
  }
  EXPECT_FALSE(procedural_texture("no-such-texture").has_value());
}

TEST(TextureCatalog, ListsJpegFilesAfterTheBuiltIns) {
  const auto dir = temp_dir("tex-list");
  write_jpeg(dir / "zebra.jpg", 8, 8, 1, 2, 3);
  write_jpeg(dir / "apple.jpeg", 8, 8, 1, 2, 3);
  std::ofstream(dir / "notes.txt") << "x";
  const auto names = texture_names(dir);
  const auto builtins = builtin_texture_names();
  ASSERT_EQ(names.size(), builtins.size() + 2);
  EXPECT_EQ(names[builtins.size()], "apple");
  EXPECT_EQ(names[builtins.size() + 1], "zebra");
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace litstream::render
