#version 300 es
// The scene's vertex shader: the deformation of vertex AND normal (deform() of deform.glsl, as
// the lecture's sample webgl_sample_lighting_01), eye-space transform, and per-vertex Phong
// (the lecture's vLightWeighting) unless PER_FRAGMENT is defined. BLINN selects the
// Blinn-Phong specular term. The renderer adds those #defines after the #version line, then
// lighting.glsl (lightWeighting()) and deform.glsl (deform()).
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

out vec2 vTextureCoordinates;
out vec3 vLightWeighting;
out vec3 vPositionEye;
out vec3 vNormalEye;

void main() {
  vec3 position = aVertexPosition;
  vec3 normal = aVertexNormal;
  deform(position, normal, aTangent, aCurvature, aWeight);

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
