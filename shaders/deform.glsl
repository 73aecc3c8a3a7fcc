// The lecture's deformation (sample webgl_sample_lighting_01), for the scene's vertex shader:
// the renderer splices this file into scene.vert after lighting.glsl (the browser renderer
// does the same). It moves the vertex AND its normal: deform() is called once per vertex with
// the mesh's object-space position and normal and the surface data the wave needs.
precision highp float;

uniform float uDeform;  // wave amplitude (animation.deform)
uniform float uPhase;   // animation.speed * t

// The wave s(p) and its gradient, in object coordinates.
float wave(vec3 p, out vec3 gradient) {
  float a = 4.0 * p.y - 3.0 * uPhase;
  float b = 3.0 * p.x + 2.0 * uPhase;
  gradient = vec3(-3.0 * sin(a) * sin(b), 4.0 * cos(a) * cos(b), 0.0);
  return sin(a) * cos(b);
}

// position, normal: object coordinates, replaced by the deformed ones (normal of unit length).
// tangent: the principal direction t_u (unit, orthogonal to the normal); curvature: the
// principal curvatures (k_u, k_v); weight: the wave weight w and its derivatives dw/du, dw/dv.
void deform(inout vec3 position, inout vec3 normal, vec3 tangent, vec2 curvature, vec3 weight) {
  vec3 n = normal;
  vec3 tu = tangent;
  vec3 tv = cross(n, tu);
  vec3 gradient;
  float s = wave(position, gradient);
  // p' = p + h n with h = A w s; the deformed tangents (derivatives along arc length) are
  // dp'/du = (1 + h k_u) t_u + dh/du n, dp'/dv = (1 + h k_v) t_v + dh/dv n.
  float h = uDeform * weight.x * s;
  float hu = uDeform * (weight.y * s + weight.x * dot(gradient, tu));
  float hv = uDeform * (weight.z * s + weight.x * dot(gradient, tv));
  vec3 du = (1.0 + h * curvature.x) * tu + hu * n;
  vec3 dv = (1.0 + h * curvature.y) * tv + hv * n;
  position = position + h * n;
  normal = normalize(cross(du, dv));
}
