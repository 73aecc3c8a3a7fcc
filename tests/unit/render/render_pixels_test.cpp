// Pixels of a known configuration (one sphere, white texture, no deformation, t = 0) against
// the CPU Phong of phong_reference.hpp, for both shading modes and each light term alone.
//
// Tolerances (8-bit channel levels, over every pixel whose surface faces the camera,
// n.v > 0.25, so the polygonal silhouette of the 96x72 sphere is left out):
//   fragment shading: 2 levels, mean 0.1 (llvmpipe: max 1, mean 0.03). The GPU normal is the
//   interpolated vertex normal of the
//     tessellated sphere; the CPU uses the exact sphere, plus float rounding.
//   vertex shading: 3 levels for ambient, 5 for diffuse, 30 for specular, and a mean error of
//     at most 1 level over all compared channels. The lecture's vLightWeighting is interpolated
//     linearly across each triangle: exact for a constant term, within a few levels for the
//     diffuse term (worst at the max(n.l, 0) kink of the terminator), but it flattens the peak
//     of the narrow pow(r.v, 32) highlight (28 levels low at its brightest pixel on llvmpipe),
//     which is what vertex shading looks like. Fragment shading is the tight check.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "phong_reference.hpp"
#include "render/renderer.hpp"
#include "render/scene_layout.hpp"

namespace litstream::render {
namespace {

constexpr int kSize = 200;

class PixelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::filesystem::path src = LITSTREAM_SOURCE_DIR;
    renderer_ = std::make_unique<Renderer>(RendererOptions{src / "shaders", src / "textures"});
  }
  static void TearDownTestSuite() { renderer_.reset(); }

  static params::Params known_scene() {
    params::Params p;
    p.model = "sphere";
    p.texture = "white";
    p.animation.deform = 0;
    p.animation.playing = false;
    p.light.marker = false;
    p.light.position = {2.0, 2.5, -2.0};
    p.camera = {6.0, 45.0, 20.0, 0.0};
    p.stream.width = kSize;
    p.stream.height = kSize;
    p.render.samples = 0;
    p.render.background = {0.0, 0.0, 0.0};
    return p;
  }

  struct Comparison {
    int compared = 0;
    int max_error = 0;         // levels
    double mean_error = 0;     // levels, over every compared channel
    std::string worst;         // where, for the failure message
    float reference_peak = 0;  // largest reference channel value seen
  };

  // Renders p at t = 0 and compares every sphere pixel with n.v > 0.25 to the CPU Phong.
  static Comparison compare(const params::Params& p, const glm::vec3& centre = {0, 0, -6}) {
    RgbaFrame frame;
    renderer_->render(p, 0.0, frame);
    Comparison c;
    for (int y = 0; y < kSize; ++y) {
      for (int x = 0; x < kSize; ++x) {
        const auto hit = test::hit_sphere(p, x, y, centre, kSphereRadius);
        if (!hit || glm::dot(hit->normal, -glm::normalize(hit->position)) < 0.25f) continue;
        const glm::vec3 expected =
            glm::clamp(test::phong(p, hit->position, hit->normal), 0.0f, 1.0f);
        const std::uint8_t* px = &frame.pixels[(std::size_t(y) * kSize + x) * 4];
        for (int ch = 0; ch < 3; ++ch) {
          const int want = int(std::lround(expected[ch] * 255));
          const int error = std::abs(int(px[ch]) - want);
          c.mean_error += error;
          c.reference_peak = std::max(c.reference_peak, expected[ch]);
          if (error > c.max_error) {
            c.max_error = error;
            c.worst = "pixel (" + std::to_string(x) + "," + std::to_string(y) + ") channel " +
                      std::to_string(ch) + ": got " + std::to_string(px[ch]) + ", want " +
                      std::to_string(want);
          }
        }
        ++c.compared;
      }
    }
    c.mean_error /= std::max(1, 3 * c.compared);
    return c;
  }

  static std::unique_ptr<Renderer> renderer_;
};

std::unique_ptr<Renderer> PixelTest::renderer_;

params::Params only(params::Params p, const params::Vec3& la, const params::Vec3& ld,
                    const params::Vec3& ls) {
  p.light.ambient = la;
  p.light.diffuse = ld;
  p.light.specular = ls;
  return p;
}

struct Case {
  const char* name;
  params::Vec3 la, ld, ls;
  int vertex_tolerance;
};

const Case kCases[] = {
    {"all three lights", {0.2, 0.2, 0.2}, {0.8, 0.8, 0.8}, {1.0, 1.0, 1.0}, 30},
    {"ambient only", {0.31, 0.52, 0.71}, {0, 0, 0}, {0, 0, 0}, 3},
    {"diffuse only", {0, 0, 0}, {0.9, 0.7, 0.5}, {0, 0, 0}, 5},
    {"specular only", {0, 0, 0}, {0, 0, 0}, {1.0, 0.9, 0.8}, 30},
};

TEST_F(PixelTest, FragmentShadingMatchesCpuPhong) {
  for (const Case& k : kCases) {
    params::Params p = only(known_scene(), k.la, k.ld, k.ls);
    p.shading = "fragment";
    const Comparison c = compare(p);
    EXPECT_GT(c.compared, 8000) << k.name;
    EXPECT_LE(c.max_error, 2) << k.name << ": " << c.worst;
    EXPECT_LE(c.mean_error, 0.1) << k.name;
    std::printf("fragment shading, %s: %d pixels, max error %d, mean %.3f levels\n", k.name,
                c.compared, c.max_error, c.mean_error);
  }
}

TEST_F(PixelTest, VertexShadingMatchesCpuPhong) {
  for (const Case& k : kCases) {
    params::Params p = only(known_scene(), k.la, k.ld, k.ls);
    p.shading = "vertex";
    const Comparison c = compare(p);
    EXPECT_GT(c.compared, 8000) << k.name;
    EXPECT_LE(c.max_error, k.vertex_tolerance) << k.name << ": " << c.worst;
    EXPECT_LE(c.mean_error, 1.0) << k.name;
    std::printf("vertex shading, %s: %d pixels, max error %d, mean %.3f levels\n", k.name,
                c.compared, c.max_error, c.mean_error);
  }
}

TEST_F(PixelTest, SpecularHighlightIsInThePicture) {
  // Guards the specular cases above against comparing an all-black picture.
  params::Params p = only(known_scene(), {0, 0, 0}, {0, 0, 0}, {1, 1, 1});
  p.shading = "fragment";
  EXPECT_GT(compare(p).reference_peak, 0.95f);
}

TEST_F(PixelTest, MaterialReflectionColoursMultiplyTheLights) {
  params::Params p = known_scene();
  p.material.ambient = {0.5, 1.0, 0.2};
  p.material.diffuse = {0.9, 0.6, 0.3};
  p.material.specular = {0.4, 0.8, 1.0};
  p.material.shininess = 12;
  p.shading = "fragment";
  const Comparison c = compare(p);
  EXPECT_LE(c.max_error, 2) << c.worst;
}

TEST_F(PixelTest, BlinnSpecularMatchesCpu) {
  params::Params p = only(known_scene(), {0, 0, 0}, {0, 0, 0}, {1, 1, 1});
  p.material.specular_model = "blinn";
  p.material.shininess = 64;
  p.shading = "fragment";
  const Comparison c = compare(p);
  EXPECT_GT(c.reference_peak, 0.95f);
  EXPECT_LE(c.max_error, 2) << c.worst;
}

// The lecture does not gate the specular term on n.l: with the light behind the sphere's
// edge, pixels where n.l < 0 still get pow(max(r.v, 0), s) > 0. The renderer does the same.
TEST_F(PixelTest, SpecularIsNotGatedOnNDotLAsInTheLecture) {
  params::Params p = only(known_scene(), {0, 0, 0}, {0, 0, 0}, {1, 1, 1});
  p.light.position = {5.0, 0.0, -9.0};
  p.material.shininess = 4;
  p.shading = "fragment";
  RgbaFrame frame;
  renderer_->render(p, 0.0, frame);
  int checked = 0;
  for (int y = 0; y < kSize; ++y) {
    for (int x = 0; x < kSize; ++x) {
      const auto hit = test::hit_sphere(p, x, y, {0, 0, -6}, kSphereRadius);
      if (!hit || glm::dot(hit->normal, -glm::normalize(hit->position)) < 0.25f) continue;
      const glm::vec3 l = glm::normalize(glm::vec3(5, 0, -9) - hit->position);
      const float expected = test::phong(p, hit->position, hit->normal).r;
      if (glm::dot(hit->normal, l) >= 0 || expected < 0.1f) continue;
      ++checked;
      EXPECT_NEAR(frame.pixels[(std::size_t(y) * kSize + x) * 4] / 255.0, expected, 2.5 / 255.0)
          << "pixel " << x << "," << y;
    }
  }
  EXPECT_GT(checked, 20) << "the configuration no longer has lit pixels with n.l < 0";
}

TEST_F(PixelTest, BackgroundIsTheClearColour) {
  params::Params p = known_scene();
  p.render.background = {0.2, 0.4, 0.6};
  RgbaFrame frame;
  renderer_->render(p, 0.0, frame);
  const std::uint8_t* corner = &frame.pixels[0];
  EXPECT_EQ(corner[0], 51);
  EXPECT_EQ(corner[1], 102);
  EXPECT_EQ(corner[2], 153);
  EXPECT_EQ(corner[3], 255);
}

}  // namespace
}  // namespace litstream::render
