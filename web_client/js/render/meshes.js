// The scene's meshes on the GPU: one vertex array object per mesh of scene.glb, each glTF
// attribute in its own buffer at the location scene.vert gives it (the marker program uses
// location 0 only), and the UNSIGNED_INT indices.

/** Mesh names by their number in a binary frame state (the server's MeshKind order). */
export const MESH_NAMES = [
  'sphere', 'medium_sphere', 'cube', 'torus', 'small_sphere', 'small_cube',
  'smaller_sphere', 'smallest_sphere',  // coarser spheres for small ones on screen
];

/** glTF attribute → [shader location, components], as in shaders/scene.vert. */
export const ATTRIBUTES = {
  POSITION: [0, 3],     // aVertexPosition
  NORMAL: [1, 3],       // aVertexNormal
  TEXCOORD_0: [2, 2],   // aTextureCoordinates
  _TANGENT_U: [3, 3],   // aTangent
  _CURVATURE: [4, 2],   // aCurvature
  _WAVE_WEIGHT: [5, 3], // aWeight
};

/**
 * Uploads every mesh of MESH_NAMES from `glb` (a Glb). Throws, naming the mesh or attribute,
 * when one is missing: the page then shows server frames instead.
 * @returns {Map<string, {vao: WebGLVertexArrayObject, count: number}>}
 */
export function createMeshes(gl, glb) {
  const meshes = new Map();
  for (const name of MESH_NAMES) {
    const mesh = glb.mesh(name);
    if (!mesh) throw new Error(`scene.glb has no mesh "${name}"`);
    if (!mesh.indices || mesh.mode !== 4) throw new Error(`scene.glb: mesh "${name}" is not indexed triangles`);
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    for (const [attr, [location, size]] of Object.entries(ATTRIBUTES)) {
      const data = mesh.attributes[attr];
      if (!(data instanceof Float32Array)) throw new Error(`scene.glb: mesh "${name}" has no float attribute ${attr}`);
      const buffer = gl.createBuffer();
      gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
      gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
      gl.enableVertexAttribArray(location);
      gl.vertexAttribPointer(location, size, gl.FLOAT, false, 0, 0);
    }
    const indices = mesh.indices instanceof Uint32Array ? mesh.indices : Uint32Array.from(mesh.indices);
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, gl.createBuffer());  // part of the VAO's state
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, indices, gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    meshes.set(name, { vao, count: indices.length });
  }
  return meshes;
}

/** Draws one mesh from createMeshes(). */
export function drawMesh(gl, mesh) {
  gl.bindVertexArray(mesh.vao);
  gl.drawElements(gl.TRIANGLES, mesh.count, gl.UNSIGNED_INT, 0);
}
