uniform float uPhase;
void deform(inout vec3 position, inout vec3 normal, vec3 tangent, vec2 curvature, vec3 weight) {
  position *= 1.0 + 0.1 * sin(uPhase);
}
