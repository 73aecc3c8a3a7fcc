#version 300 es
// The scene's fragment shader: texel colour times the light weighting, either interpolated
// from the vertices (the lecture) or computed here per pixel (PER_FRAGMENT defined) with
// lightWeighting() of lighting.glsl, which the renderer splices in after the #defines.
precision highp float;

in vec2 vTextureCoordinates;
in vec3 vLightWeighting;
in vec3 vPositionEye;
in vec3 vNormalEye;

uniform sampler2D uSampler;
out vec4 fragColor;

void main() {
  vec4 texelColor = texture(uSampler, vTextureCoordinates);
#ifdef PER_FRAGMENT
  vec3 weighting = lightWeighting(vPositionEye, normalize(vNormalEye));
#else
  vec3 weighting = vLightWeighting;
#endif
  fragColor = vec4(weighting * texelColor.rgb, texelColor.a);
}
