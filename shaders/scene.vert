#version 300 es
// The scene's vertex shader: wave deformation of vertex AND normal (lecture sample
// webgl_sample_lighting_01), eye-space transform, and per-vertex Phong (the lecture's
// vLightWeighting) unless PER_FRAGMENT is defined. BLINN selects the Blinn-Phong specular term.
// The renderer adds those #defines after the #version line, then lighting.glsl (lightWeighting()).
precision highp float;

layout(location = 0) in vec3 aVertexPosition;
layout(location = 1) in vec3 aVertexNormal;
layout(location = 2) in vec2 aTextureCoordinates;
layout(location = 3) in vec3 aTangent;    // principal direction t_u (unit, orthogonal to n)
layout(location = 4) in vec2 aCurvature;  // principal curvatures (k_u, k_v), outward normal
layout(location = 5) in vec3 aWeight;     // wave weight w and dw/du, dw/dv

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;
uniform mat3 uNMatrix;  // transpose(inverse(mat3(uMVMatrix))), computed on the CPU
uniform float uDeform;  // wave amplitude (animation.deform)
uniform float uPhase;   // animation.speed * t

out vec2 vTextureCoordinates;
out vec3 vLightWeighting;
out vec3 vPositionEye;
out vec3 vNormalEye;

// The wave s(p) and its gradient, in object coordinates.
float wave(vec3 p, out vec3 gradient) {
  float a = 4.0 * p.y - 3.0 * uPhase;
  float b = 3.0 * p.x + 2.0 * uPhase;
  gradient = vec3(-3.0 * sin(a) * sin(b), 4.0 * cos(a) * cos(b), 0.0);
  return sin(a) * cos(b);
}

void main() {
  vec3 n = aVertexNormal;
  vec3 tu = aTangent;
  vec3 tv = cross(n, tu);
  vec3 gradient;
  float s = wave(aVertexPosition, gradient);
  // p' = p + h n with h = A w s; the deformed tangents (derivatives along arc length) are
  // dp'/du = (1 + h k_u) t_u + dh/du n, dp'/dv = (1 + h k_v) t_v + dh/dv n.
  float h = uDeform * aWeight.x * s;
  float hu = uDeform * (aWeight.y * s + aWeight.x * dot(gradient, tu));
  float hv = uDeform * (aWeight.z * s + aWeight.x * dot(gradient, tv));
  vec3 du = (1.0 + h * aCurvature.x) * tu + hu * n;
  vec3 dv = (1.0 + h * aCurvature.y) * tv + hv * n;
  vec3 position = aVertexPosition + h * n;
  vec3 normal = normalize(cross(du, dv));

  vec4 vertexPositionEye4 = uMVMatrix * vec4(position, 1.0);
  vec3 vertexPositionEye3 = vertexPositionEye4.xyz / vertexPositionEye4.w;
  vec3 normalEye = normalize(uNMatrix * normal);

  vTextureCoordinates = aTextureCoordinates;
  vPositionEye = vertexPositionEye3;
  vNormalEye = normalEye;
#ifdef PER_FRAGMENT
  vLightWeighting = vec3(0.0);
#else
  vLightWeighting = lightWeighting(vertexPositionEye3, normalEye);
#endif
  gl_Position = uPMatrix * vertexPositionEye4;
}
