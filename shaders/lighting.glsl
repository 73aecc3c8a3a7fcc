// The lecture's lighting equation, once, for both scene shaders: the renderer splices this
// file into scene.vert and scene.frag after the #version line and the variant #defines (the
// browser renderer does the same). Every uniform here is fed from the parameter table
// (params/param_table.cpp names the uniform of each parameter).
precision highp float;

uniform vec3 uLightPosition;  // eye coordinates
uniform vec3 uAmbientLightColor;
uniform vec3 uDiffuseLightColor;
uniform vec3 uSpecularLightColor;
uniform vec3 uAmbientReflection;
uniform vec3 uDiffuseReflection;
uniform vec3 uSpecularReflection;
uniform float uShininess;

// Phong (or, with BLINN defined, Blinn-Phong) light weighting in eye coordinates, as in the
// lecture. Specular is not gated on n.l, exactly like the lecture's code.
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
