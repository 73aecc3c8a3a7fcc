// The page's own renderer, put together: a WebGL 2 context on a canvas of its own, the server's
// shaders, the meshes of scene.glb, the textures, and the scene renderer. Made once when
// browser rendering is first asked for; anything that keeps it from drawing what the server
// draws (no WebGL 2, a shader that does not compile, a missing mesh or texture) is a
// RenderFailure with a reason, and the page shows server frames instead.

import { Glb } from './glb.js';
import { createMeshes } from './meshes.js';
import { createPrograms, fetchShaderSources } from './programs.js';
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
   * @param {() => void} o.onLost  the context was lost (the renderer is dead from then on)
   * @param {() => void} o.onTexture  a texture finished loading: a waiting state can be drawn
   * @param {(err: RenderFailure) => void} o.onFailed  a texture could not be loaded later on
   * @param {Document} [o.doc]
   * @param {typeof fetch} [o.fetch]
   */
  static async create({ urls, schema, texture, onLost, onTexture, onFailed, doc = document, fetch = (...a) => globalThis.fetch(...a) }) {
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
    let programs;
    try {
      programs = createPrograms(gl, sources);
    } catch (err) {
      throw new RenderFailure('shader', err.message);
    }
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
  }

  /** Draws a frame state into this.canvas; false while its texture loads. */
  draw(state, params) {
    if (this.lost) return false;
    return this.scene.draw(state, params);
  }
}

async function resource(load) {
  try {
    return await load();
  } catch (err) {
    throw err instanceof RenderFailure ? err : new RenderFailure('resource', err.message);
  }
}
