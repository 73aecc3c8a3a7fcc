#version 300 es
// The light marker: a small unlit object at the light position (eye coordinates).
precision highp float;

layout(location = 0) in vec3 aVertexPosition;

uniform mat4 uMVMatrix;
uniform mat4 uPMatrix;

void main() { gl_Position = uPMatrix * uMVMatrix * vec4(aVertexPosition, 1.0); }
