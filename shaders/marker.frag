#version 300 es
// The light marker's flat colour (no lighting).
precision mediump float;

uniform vec3 uColor;
out vec4 fragColor;

void main() { fragColor = vec4(uColor, 1.0); }
