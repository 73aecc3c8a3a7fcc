// Drawing less (draw_culling.hpp, frame_draws.hpp): small spheres take a coarser mesh by their
// size on screen and never the big ones; what lies outside the view or under a pixel is not
// drawn, what shows even in part is; the draws go front to back with the marker last.
#include <gtest/gtest.h>

#include <algorithm>

#include <glm/gtc/matrix_transform.hpp>

#include "render/draw_culling.hpp"
#include "render/frame_draws.hpp"
#include "render/scene_meshes.hpp"
#include "render/transforms.hpp"

namespace litstream::render {
namespace {

CullView view_640x480() { return {projection_matrix(45.0, 640.0 / 480.0), 480, 0.15f}; }

// A uniform `scale` at eye position `at`.
glm::mat4 placed(const glm::vec3& at, float scale) {
  return glm::scale(glm::translate(glm::mat4(1.0f), at), glm::vec3(scale));
}

// The radius on screen of a unit sphere of `scale` at depth 6, for the default view.
float radius_pixels(float scale) { return scale * view_640x480().projection[1][1] * 240.0f / 6.0f; }

TEST(LevelOfDetail, SmallSpheresGetCoarserWithTheirSizeOnScreen) {
  const CullView v = view_640x480();
  const glm::vec3 at{0, 0, -6};
  EXPECT_EQ(level_of_detail(MeshKind::SmallSphere, placed(at, 0.5f), v), MeshKind::SmallSphere);
  EXPECT_EQ(level_of_detail(MeshKind::SmallSphere, placed(at, 0.21f), v), MeshKind::SmallerSphere);
  EXPECT_EQ(level_of_detail(MeshKind::SmallSphere, placed(at, 0.08f), v), MeshKind::SmallestSphere);
  // Each coarser choice keeps the facets within kMaxFacetPixels along the equator.
  for (const float scale : {0.05f, 0.1f, 0.15f, 0.19f}) {
    const MeshKind m = level_of_detail(MeshKind::SmallSphere, placed(at, scale), v);
    EXPECT_LE(2 * 3.14159f * radius_pixels(scale) / float(sphere_slices(m)), kMaxFacetPixels)
        << scale;
  }
  // Nearer is bigger on screen: never coarser.
  EXPECT_EQ(level_of_detail(MeshKind::SmallSphere, placed({0, 0, -2}, 0.21f), v),
            MeshKind::SmallSphere);
}

TEST(LevelOfDetail, BigSpheresAndOtherMeshesKeepTheirMesh) {
  const CullView v = view_640x480();
  for (const MeshKind m : {MeshKind::Sphere, MeshKind::MediumSphere, MeshKind::Cube,
                           MeshKind::Torus, MeshKind::SmallCube})
    EXPECT_EQ(level_of_detail(m, placed({0, 0, -30}, 0.05f), v), m) << mesh_name(m);
}

TEST(Culling, OnlyWhatCannotShowIsCulled) {
  const CullView v = view_640x480();
  EXPECT_FALSE(culled(MeshKind::SmallCube, placed({0, 0, -6}, 0.2f), v));
  EXPECT_TRUE(culled(MeshKind::SmallCube, placed({0, 0, 6}, 0.2f), v)) << "behind the eye";
  EXPECT_TRUE(culled(MeshKind::SmallCube, placed({20, 0, -6}, 0.2f), v)) << "far to the right";
  EXPECT_TRUE(culled(MeshKind::SmallCube, placed({0, -20, -6}, 0.2f), v)) << "far below";
  EXPECT_TRUE(culled(MeshKind::SmallCube, placed({0, 0, -200}, 0.2f), v)) << "past the far plane";
  EXPECT_TRUE(culled(MeshKind::SmallSphere, placed({0, 0, -6}, 0.001f), v)) << "under a pixel";
  EXPECT_TRUE(culled(MeshKind::SmallSphere, placed({0, 0, -6}, 0.0f), v)) << "faded out";
  // Half in view at the right edge (x = 2.485 at depth 6 for 45 degrees and 4:3), straddling
  // the near plane, or round the eye: drawn.
  EXPECT_FALSE(culled(MeshKind::SmallCube, placed({2.485f + 0.2f, 0, -6}, 0.3f), v));
  EXPECT_FALSE(culled(MeshKind::Sphere, placed({0, 0, -0.5f}, 1.0f), v));
  EXPECT_FALSE(culled(MeshKind::Sphere, placed({0, 0, 0}, 1.0f), v));
}

TEST(Culling, BoundingRadiusHoldsEveryVertex) {
  EXPECT_NEAR(mesh_bounding_radius(MeshKind::SmallSphere), 1.0f, 1e-5f);
  EXPECT_NEAR(mesh_bounding_radius(MeshKind::Cube), std::sqrt(3.0f), 1e-5f);
  EXPECT_NEAR(mesh_bounding_radius(MeshKind::Torus), 1.1f + 0.45f, 1e-4f);
}

TEST(FrameDraws, FrontToBackWithTheMarkerLast) {
  params::Params p;  // the default spiral
  FrameDraws f;
  for (const double t : {0.0, 1.5, 4.25, 17.0}) {
    frame_draws(p, t, f);
    ASSERT_GE(f.draws.size(), 2u);
    EXPECT_EQ(f.draws.back().program, DrawProgram::Marker);
    for (std::size_t i = 1; i + 1 < f.draws.size(); ++i)
      EXPECT_GE(f.draws[i - 1].model_view[3][2], f.draws[i].model_view[3][2]) << t << " " << i;
    EXPECT_EQ(std::count_if(f.draws.begin(), f.draws.end(),
                            [](const Draw& d) { return d.mesh == MeshKind::MediumSphere; }),
              1);
  }
}

}  // namespace
}  // namespace litstream::render
