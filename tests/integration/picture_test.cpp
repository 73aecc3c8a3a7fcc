// The default scene at the default size looks as it did before the renderer learned to draw
// less: level of detail for small spheres, culling, front-to-back order, and bilinear filtering
// in the nearest mipmap level instead of trilinear. The reference pictures in pictures/ are
// GET /api/frame.png?t=T of the server at commit 7d06430 (llvmpipe), per vertex at t = 0 and
// 4.25, per fragment at t = 1.5.
//
// Tolerance: at least 94% of pixels within 3/255 in every channel, and a PSNR of at least
// 38 dB. Measured on llvmpipe: 95.6-96.1% and 40.9-43.2 dB. What differs is the texture where
// a surface crosses from one mipmap level to the next, and the silhouette and interpolated
// per-vertex light of the small spheres. One small object missing or misplaced alone brings
// the PSNR down to about 29 dB.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "clients.hpp"
#include "server_process.hpp"

namespace litstream::itest {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

struct Closeness {
  double within = 0;  // share of pixels within 3/255 in every RGB channel
  double psnr = 0;    // dB over RGB
};

Closeness closeness(const Rgba& a, const Rgba& b) {
  std::size_t within = 0;
  double squares = 0;
  const std::size_t pixels = std::size_t(a.width) * a.height;
  for (std::size_t p = 0; p < pixels; ++p) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int e = int(a.pixels[p * 4 + c]) - int(b.pixels[p * 4 + c]);
      squares += double(e) * e;
      worst = std::max(worst, std::abs(e));
    }
    if (worst <= 3) ++within;
  }
  const double mse = squares / (3.0 * double(pixels));
  return {double(within) / double(pixels), mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255 / mse)};
}

TEST(ServerPicture, TheDefaultSceneLooksAsBefore) {
  ServerProcess server;
  const struct {
    const char* shading;
    const char* t;
    const char* reference;
  } cases[] = {{"vertex", "0", "default_scene_t0.png"},
               {"vertex", "4.25", "default_scene_t4.25.png"},
               {"fragment", "1.5", "default_scene_fragment_t1.5.png"}};
  for (const auto& c : cases) {
    const std::string patch = std::string(R"({"shading":")") + c.shading + "\"}";
    ASSERT_EQ(http(server.port(), "PATCH", "/api/params", patch,
                   {{"Content-Type", "application/json"}})
                  .status,
              200);
    const auto frame = http(server.port(), "GET", std::string("/api/frame.png?t=") + c.t);
    ASSERT_EQ(frame.status, 200) << c.reference;
    const auto now = decode_png(frame.body);
    const auto before = decode_png(read_file(std::string(LITSTREAM_SOURCE_DIR) +
                                             "/tests/integration/pictures/" + c.reference));
    ASSERT_TRUE(now && before) << c.reference;
    ASSERT_EQ(now->width, before->width);
    ASSERT_EQ(now->height, before->height);
    const Closeness k = closeness(*now, *before);
    EXPECT_GE(k.within, 0.94) << c.reference;
    EXPECT_GE(k.psnr, 38.0) << c.reference;
    std::printf("%s: %.2f%% of pixels within 3/255, %.1f dB\n", c.reference, 100 * k.within,
                k.psnr);
  }
}

}  // namespace
}  // namespace litstream::itest
