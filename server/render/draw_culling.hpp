// Drawing less without drawing worse, on the CPU before any GL call: a small sphere gets the
// coarsest mesh whose facets still span at most a few pixels where it is on screen, and an object
// wholly outside the view or smaller than a pixel is not drawn. frame_draws() applies it (and
// orders the draws front to back), so the browser renderer draws the same meshes.
#pragma once

#include <glm/glm.hpp>

#include "render/scene_layout.hpp"

namespace litstream::render {

// Facets of a sphere may span this many pixels along its equator before a finer mesh is used:
// fine enough that per-vertex lighting still has several vertices across every highlight.
inline constexpr float kMaxFacetPixels = 8.0f;

// The frame's view: projection and the viewport height in pixels; deform: the vertex
// shader's wave amplitude, by which objects may grow past their mesh.
struct CullView {
  glm::mat4 projection;
  int height = 0;
  float deform = 0.0f;
};

// The mesh that `mesh` is drawn with at this size on screen: for the small sphere the
// coarsest of its levels (SmallSphere, SmallerSphere, SmallestSphere) that keeps facets
// within kMaxFacetPixels; every other mesh as it is.
MeshKind level_of_detail(MeshKind mesh, const glm::mat4& model_view, const CullView& view);

// True when the object cannot show: its bounding sphere lies wholly outside the view
// frustum, or its projected radius is under half a pixel.
bool culled(MeshKind mesh, const glm::mat4& model_view, const CullView& view);

// The radius of the sphere round the origin that holds every vertex of `mesh` (object units).
float mesh_bounding_radius(MeshKind mesh);

}  // namespace litstream::render
