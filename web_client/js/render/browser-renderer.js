// The page's own renderer, put together: a WebGL 2 context on a canvas of its own, the server's
// shaders (with the room's own lighting.glsl / deform.glsl where it has them), the meshes of
// scene.glb, the textures, and the scene renderer. Made once when browser rendering is first
// asked for; anything that keeps it from drawing what the server draws (no WebGL 2, a shader
// that does not compile, a missing mesh or texture) is a RenderFailure with a reason, and the
// page shows server frames instead. A new room shader rebuilds the scene programs only; one
// this browser cannot compile leaves the last programs in place.

import { Glb } from './glb.js';
import { createMeshes } from './meshes.js';
import { createPrograms, createScenePrograms, deletePrograms, fetchShaderSources } from './programs.js';
import { withRoomFiles } from '../room-shader.js';
import { SceneRenderer, uniformBindings } from './scene-renderer.js';
import { TextureCache } from './textures.js';

/** Why the page cannot draw: 'no-webgl2' | 'shader' | 'resource' | 'lost'. */
export class RenderFailure extends Error {
  constructor(reason, message) {
    super(message);
    this.reason = reason;
  }
}

// Like the server's framebuffer: opaque, with a depth buffer, no multisampling of its own
// (render.samples decides, see target.js).
const CONTEXT = { alpha: false, depth: true, stencil: false, antialias: false, premultipliedAlpha: false, preserveDrawingBuffer: false };

export class BrowserRenderer {
  /**
   * Makes the renderer. Throws a RenderFailure.
   * @param {object} o
   * @param {{shaders: string, sceneGlb: string, texture: (name: string) => string}} o.urls
   * @param {object} o.schema  the parameter schema: x-uniform names and the texture enum
   * @param {string} [o.texture]  the texture to have ready first (the room's current one)
   * @param {object} [o.shader]  the room's shader document (GET …/shader): its files replace
   *        the lecture's lighting.glsl and deform.glsl; none: the lecture's
   * @param {() => void} o.onLost  the context was lost (the renderer is dead from then on)
   * @param {() => void} o.onTexture  a texture finished loading: a waiting state can be drawn
   * @param {(err: RenderFailure) => void} o.onFailed  a texture could not be loaded later on
   * @param {Document} [o.doc]
   * @param {typeof fetch} [o.fetch]
   */
  static async create({ urls, schema, texture, shader, onLost, onTexture, onFailed, doc = document, fetch = (...a) => globalThis.fetch(...a) }) {
    const canvas = doc.createElement('canvas');
    let gl = null;
    try {
      gl = canvas.getContext('webgl2', CONTEXT);
    } catch { /* some browsers throw instead of answering null */ }
    if (!gl) throw new RenderFailure('no-webgl2', 'WebGL 2 is not available in this browser');
    const r = new BrowserRenderer(canvas, gl, schema);
    // preventDefault: the browser may then restore the context; the page makes a new one anyway.
    canvas.addEventListener('webglcontextlost', (e) => { e.preventDefault(); r.lost = true; onLost(); });
    const sources = await resource(() => fetchShaderSources(urls.shaders, fetch));
    r.lectureSources = sources;
    let programs;
    try {
      programs = createPrograms(gl, shader ? withRoomFiles(sources, shader) : sources);
    } catch (err) {
      throw new RenderFailure(shader ? roomShaderReason(shader) : 'shader', err.message);
    }
    r.shaderVersion = Number(shader?.version ?? NaN);
    const meshes = await resource(async () => {
      const res = await fetch(urls.sceneGlb);
      if (!res.ok) throw new Error(`GET scene.glb: HTTP ${res.status}`);
      return createMeshes(gl, new Glb(await res.arrayBuffer()));
    });
    r.textures = new TextureCache(gl, urls.texture, {
      fetch,
      onLoaded: () => onTexture(),
      onFailed: (name, err) => onFailed(new RenderFailure('resource', err.message)),
    });
    if (texture) await resource(() => r.textures.ready(texture));
    r.scene = new SceneRenderer(gl, { programs, meshes, textures: r.textures, bindings: uniformBindings(schema) });
    await r.scene.warmUp();
    if (gl.isContextLost()) throw new RenderFailure('lost', 'the WebGL context was lost');
    return r;
  }

  constructor(canvas, gl, schema) {
    this.canvas = canvas;
    this.gl = gl;
    this.textureNames = schema?.properties?.texture?.enum ?? [];
    this.lost = false;
    this.textures = null;
    this.scene = null;
    this.lectureSources = null;  // the files of /shaders/
    this.shaderVersion = NaN;    // the room shader's version the scene programs were built from
    this.lectureScene = null;    // the scene programs of the lecture's files, made when first drawn
  }

  /**
   * Rebuilds the scene programs with the room's shader document `shader` (a "shader" message or
   * GET …/shader). Throws a RenderFailure ('room-shader', or 'shader' for the lecture's files)
   * when this browser cannot compile them: the last programs stay. False when already built.
   */
  useShader(shader) {
    const version = Number(shader.version);
    if (version === this.shaderVersion) return false;
    let scene;
    try {
      scene = createScenePrograms(this.gl, withRoomFiles(this.lectureSources, shader));
    } catch (err) {
      throw new RenderFailure(roomShaderReason(shader), err.message);
    }
    deletePrograms(this.gl, this.scene.programs.scene);
    this.scene.programs = { ...this.scene.programs, scene };
    this.shaderVersion = version;
    return true;
  }

  /** Draws a frame state into this.canvas; false while its texture loads. */
  draw(state, params) {
    if (this.lost) return false;
    return this.scene.draw(state, params);
  }

  /**
   * Draws the same frame state with the lecture's lighting.glsl and deform.glsl (the side by side
   * view's other half); false while its texture loads.
   */
  drawLecture(state, params) {
    if (this.lost) return false;
    if (!this.lectureScene) {
      try {
        this.lectureScene = createScenePrograms(this.gl, this.lectureSources);
      } catch (err) {
        throw new RenderFailure('shader', err.message);
      }
    }
    return this.scene.draw(state, params, this.lectureScene);
  }
}

/** A failure of the room's own files ('room-shader'), or of the lecture's ('shader'). */
function roomShaderReason(shader) {
  return shader?.lighting?.origin === 'room' || shader?.deform?.origin === 'room' ? 'room-shader' : 'shader';
}

async function resource(load) {
  try {
    return await load();
  } catch (err) {
    throw err instanceof RenderFailure ? err : new RenderFailure('resource', err.message);
  }
}
