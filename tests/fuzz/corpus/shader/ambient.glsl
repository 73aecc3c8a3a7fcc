precision highp float;
uniform vec3 uAmbientLightColor;
// 環境光だけ
vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {
  float s = 0.0;
  for (int i = 0; i < 8; i++) { s += 0.01; }
  return uAmbientLightColor + vec3(s);
}
