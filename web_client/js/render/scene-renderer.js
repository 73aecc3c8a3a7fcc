// One frame state drawn with WebGL 2 the way the server's renderer draws it: clear with the
// background, depth test, back faces culled (counter-clockwise in front), then each draw with
// its mesh and uniforms. The lighting uniforms come from the params document the state was
// computed with, by the schema's x-uniform names, so a new lighting parameter needs no change
// here; uPhase, uDeform and the matrices come from the state itself.

import { drawMesh } from './meshes.js';
import { variantIndex } from './programs.js';
import { RenderTarget } from './target.js';

/** [{path: "light.position", uniform: "uLightPosition"}, …]: every schema leaf with an x-uniform. */
export function uniformBindings(schema, prefix = '') {
  return Object.entries(schema?.properties ?? {}).flatMap(([key, node]) => {
    const path = prefix ? `${prefix}.${key}` : key;
    if (node?.properties) return uniformBindings(node, path);
    return typeof node?.['x-uniform'] === 'string' ? [{ path, uniform: node['x-uniform'] }] : [];
  });
}

/** A value from a params document at a dotted path (undefined when absent). */
function valueAt(doc, path) {
  return path.split('.').reduce((node, key) => (node == null ? undefined : node[key]), doc);
}

/** Sets `value` to a uniform by the type the shader declares (float, vecN, int, bool). */
export function setUniform(gl, { location, type }, value) {
  const v = Array.isArray(value) ? value.map(Number) : Number(value);  // true → 1
  switch (type) {
    case gl.FLOAT: gl.uniform1f(location, v); return true;
    case gl.FLOAT_VEC2: gl.uniform2fv(location, v); return true;
    case gl.FLOAT_VEC3: gl.uniform3fv(location, v); return true;
    case gl.FLOAT_VEC4: gl.uniform4fv(location, v); return true;
    case gl.INT: case gl.BOOL: gl.uniform1i(location, v); return true;
    default: return false;
  }
}

export class SceneRenderer {
  /**
   * @param {WebGL2RenderingContext} gl
   * @param {object} o
   * @param {{scene: object[], marker: object}} o.programs  from createPrograms()
   * @param {Map<string, object>} o.meshes  from createMeshes()
   * @param {{get(name: string): WebGLTexture|null}} o.textures
   * @param {{path: string, uniform: string}[]} o.bindings  from uniformBindings(schema)
   */
  constructor(gl, { programs, meshes, textures, bindings }) {
    Object.assign(this, { gl, programs, meshes, textures, bindings });
    this.target = new RenderTarget(gl);
  }

  /**
   * Draws `state` with `params` (the document of the state's version) into the canvas, with
   * the scene programs `scenePrograms` (the room's by default; the side by side view passes
   * the lecture's). False when its texture is still loading (nothing drawn); throws on a mesh
   * it does not know.
   */
  draw(state, params, scenePrograms = this.programs.scene) {
    const gl = this.gl;
    const texture = this.textures.get(state.texture);
    if (!texture) return false;
    this.target.begin(state.width, state.height, Number(valueAt(params, 'render.samples')) || 0);
    const [r, g, b] = state.background;
    gl.clearColor(r, g, b, 1);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
    gl.enable(gl.DEPTH_TEST);
    gl.enable(gl.CULL_FACE);
    gl.cullFace(gl.BACK);
    gl.frontFace(gl.CCW);
    gl.activeTexture(gl.TEXTURE0);
    gl.bindTexture(gl.TEXTURE_2D, texture);
    const scene = scenePrograms[variantIndex(params)];
    let current = null;
    for (const d of state.draws) {
      const mesh = this.meshes.get(d.mesh);
      if (!mesh) throw new Error(`frame state draws mesh "${d.mesh}", which scene.glb does not have`);
      const program = d.program === 'marker' ? this.programs.marker : scene;
      if (program !== current) {
        current = program;
        gl.useProgram(program.program);
        if (program === scene) this.setFrameUniforms(scene, state, params);
        else this.set(program, 'uColor', state.markerColour);
        this.set(program, 'uPMatrix', state.projection);
      }
      this.set(program, 'uMVMatrix', d.mv);
      if (program === scene) this.set(program, 'uNMatrix', d.normal);
      drawMesh(gl, mesh);
    }
    gl.bindVertexArray(null);
    this.target.end();
    return true;
  }

  /**
   * Draws once with every program, with nothing on screen (its uniforms are all zero, so every
   * vertex lands on one point), so that the driver builds its pipelines now rather than on the
   * first frame, which would stall the picture at the switch. Resolves when the GPU is done.
   */
  async warmUp() {
    const gl = this.gl;
    this.target.begin(gl.canvas.width, gl.canvas.height, 0);
    gl.enable(gl.DEPTH_TEST);
    gl.enable(gl.CULL_FACE);
    gl.cullFace(gl.BACK);
    gl.frontFace(gl.CCW);
    const mesh = this.meshes.get('small_cube');
    for (const program of [...this.programs.scene, this.programs.marker]) {
      gl.useProgram(program.program);
      drawMesh(gl, mesh);
    }
    gl.bindVertexArray(null);
    const sync = gl.fenceSync(gl.SYNC_GPU_COMMANDS_COMPLETE, 0);
    if (!sync) return;  // a lost context
    gl.flush();
    // Polled between tasks (a sync's status changes only then), so the page stays responsive.
    for (let i = 0; i < 500 && gl.clientWaitSync(sync, 0, 0) === gl.TIMEOUT_EXPIRED; i++) {
      await new Promise((resolve) => setTimeout(resolve, 10));
    }
    gl.deleteSync(sync);
  }

  /** The scene program's uniforms shared by every draw of the frame. */
  setFrameUniforms(program, state, params) {
    for (const { path, uniform } of this.bindings) {
      const u = program.uniforms.get(uniform);
      const value = valueAt(params, path);
      if (u && value !== undefined) setUniform(this.gl, u, value);  // a variant may not use it
    }
    this.set(program, 'uPhase', state.phase);
    this.set(program, 'uDeform', state.deform);
    this.set(program, 'uSampler', 0);
  }

  set(program, name, value) {
    const u = program.uniforms.get(name);
    if (!u) return;
    const gl = this.gl;
    if (u.type === gl.FLOAT_MAT4) gl.uniformMatrix4fv(u.location, false, value);
    else if (u.type === gl.FLOAT_MAT3) gl.uniformMatrix3fv(u.location, false, value);
    else if (u.type === gl.SAMPLER_2D) gl.uniform1i(u.location, value);
    else setUniform(gl, u, value);
  }
}
