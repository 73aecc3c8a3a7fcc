#version 300 es
// The scene's fragment shader: texel colour times the light weighting, either interpolated
// from the vertices (the lecture) or computed here per pixel (PER_FRAGMENT defined).
precision highp float;

in vec2 vTextureCoordinates;
in vec3 vLightWeighting;
in vec3 vPositionEye;
in vec3 vNormalEye;

uniform sampler2D uSampler;
uniform vec3 uLightPosition;  // eye coordinates
uniform vec3 uAmbientLightColor;
uniform vec3 uDiffuseLightColor;
uniform vec3 uSpecularLightColor;
uniform vec3 uAmbientReflection;
uniform vec3 uDiffuseReflection;
uniform vec3 uSpecularReflection;
uniform float uShininess;

out vec4 fragColor;

// Same as lightWeighting() in scene.vert (GLSL has no include).
vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {
  vec3 vectorToLightSource = normalize(uLightPosition - positionEye);
  vec3 viewVectorEye = -normalize(positionEye);
  float diffuseLightWeighting = max(dot(normalEye, vectorToLightSource), 0.0);
#ifdef BLINN
  vec3 halfVector = normalize(vectorToLightSource + viewVectorEye);
  float specularLightWeighting = pow(max(dot(normalEye, halfVector), 0.0), uShininess);
#else
  vec3 reflectionVector = normalize(reflect(-vectorToLightSource, normalEye));
  float specularLightWeighting = pow(max(dot(reflectionVector, viewVectorEye), 0.0), uShininess);
#endif
  return uAmbientLightColor * uAmbientReflection +
         uDiffuseLightColor * uDiffuseReflection * diffuseLightWeighting +
         uSpecularLightColor * uSpecularReflection * specularLightWeighting;
}

void main() {
  vec4 texelColor = texture(uSampler, vTextureCoordinates);
#ifdef PER_FRAGMENT
  vec3 weighting = lightWeighting(vPositionEye, normalize(vNormalEye));
#else
  vec3 weighting = vLightWeighting;
#endif
  fragColor = vec4(weighting * texelColor.rgb, texelColor.a);
}
