// Who draws the picture: the Server / Browser / Compare / Side by side switch above the view
// (?render= opens the page in one). Server: JPEG frames. Browser: frame states drawn by the
// page with the server's shaders, the room's own lighting.glsl / deform.glsl included (rebuilt
// on every "shader" message). Compare: browser frames beside the server's lossless frame at the
// same time. Side by side (offered while the room has a shader of its own): the room's picture
// beside the lecture's shader (side-by-side-view.js). When the page cannot draw (no WebGL 2, a
// shader error, a missing mesh or texture, a lost context, a server without frame states) it
// goes back to server frames and the status line under the switch says why; after a room
// shader this browser could not compile, the next one that compiles brings the mode back.
// The teacher may set the mode for the class (class-render.js): the status line then says
// that the class draws in the browser and this page cannot.

import { BrowserRenderer } from './render/browser-renderer.js';
import { BrowserView } from './browser-view.js';
import { ClassRender } from './class-render.js';
import { CompareView } from './compare-view.js';
import { fill, STRINGS, text } from './i18n.js';
import { ParamsHistory } from './params-history.js';
import { SideBySideView } from './side-by-side-view.js';

export const MODES = ['server', 'browser', 'compare', 'side'];

/** The mode named by ?render=server|browser|compare|side (case-insensitive); "server" otherwise. */
export function renderModeFromLocation(location) {
  const mode = (new URLSearchParams(location.search).get('render') ?? '').trim().toLowerCase();
  return MODES.includes(mode) ? mode : 'server';
}

export class RenderModes {
  /**
   * @param {Document} doc  holds #render-switch, #render-status, #view-title and #compare
   * @param {object} o
   * @param {ReturnType<import('./endpoints.js').endpoints>} o.ep
   * @param {() => Promise<object>} o.schema  the parameter schema
   * @param {import('./params-store.js').ParamsStore} o.store
   * @param {import('./room-shader.js').RoomShader} o.shader  the room's shader, drawn by the page
   * @param {import('./live-view.js').LiveView} o.view
   * @param {{setRender(render: string): void}} o.link
   * @param {() => string} o.lang
   * @param {(message: string) => void} o.onFallback  e.g. a toast
   * @param {(ms: number) => void} o.onDrawTime  the (median) time the page takes to draw a frame
   * @param {Location} o.location  ?render= there is the student's own choice (class-render.js)
   */
  constructor(doc, { ep, schema, store, shader, view, link, lang, onFallback, onDrawTime, location }) {
    Object.assign(this, { doc, link, lang, onFallback, view, shader });
    this.classSetting = null;  // 'browser' | 'auto' while the page follows the teacher's setting
    this.classRender = new ClassRender({ modes: this, location });
    this.buttons = [...doc.querySelectorAll('#render-switch [data-render]')];
    this.status = doc.querySelector('#render-status');
    this.title = doc.querySelector('#view-title');
    this.mode = 'server';
    this.failure = null;  // the last RenderFailure shown
    this.resume = null;   // the mode to go back to when the room's next shader compiles here
    const history = new ParamsHistory();
    store.onChange(() => history.add(store.version, store.params));
    const paramsOf = (version) => history.get(version) ?? store.params;
    this.compare = new CompareView(doc, { framePng: ep.framePng, view, lang, current: () => this.browser.renderer?.shaderVersion === shader.version });
    this.side = new SideBySideView(doc, { shader, lang });
    this.browser = new BrowserView({
      view,
      paramsOf,
      shader,
      create: async (hooks) => BrowserRenderer.create({
        urls: { shaders: ep.shaders, sceneGlb: ep.sceneGlb, texture: ep.texture },
        schema: await schema(),
        texture: store.params?.texture,
        shader: await shader.ready(),
        ...hooks,
      }),
      onFailure: (failure) => this.fallBack(failure),
      onDrawn: (state) => {
        onDrawTime(this.browser.drawMs);
        this.compare.request();
        try {
          this.side.drawn(this.browser.renderer, state, paramsOf(state.version));
        } catch (failure) {
          this.fallBack(failure);
        }
      },
    });
    shader.onChange(() => this.shaderChanged());
    for (const b of this.buttons) {
      b.addEventListener('click', () => {
        this.classRender.chose();
        this.set(b.dataset.render);
      });
    }
  }

  /** A frame state from the link. */
  push(detail) {
    this.browser.push(detail);
  }

  /**
   * Switches to `mode`; browser, compare and side by side once the renderer is ready (server
   * frames meanwhile). Side by side without a room shader of its own is browser.
   */
  async set(mode) {
    if (!MODES.includes(mode)) return;
    this.mode = mode;
    this.failure = null;
    this.resume = null;
    this.render();
    if (mode === 'server') {
      this.link.setRender('server');
      return;
    }
    try {
      await this.browser.ready();
    } catch (failure) {
      if (this.mode === mode) this.fallBack(failure);
      return;
    }
    if (this.mode !== mode) return;  // switched again meanwhile
    if (mode === 'side' && !this.shader.own) {
      this.mode = 'browser';
      this.render();
    }
    this.link.setRender('browser');
  }

  /**
   * The room's shader changed: the renderer rebuilds its programs (one that does not compile
   * here: server frames, the last programs kept); after such a failure, a shader that compiles
   * brings the mode back. Side by side ends with the room's own shader.
   */
  async shaderChanged() {
    if (this.mode === 'side' && !this.shader.own) this.mode = 'browser';
    this.render();
    if (this.mode === 'server') {
      if (this.resume) this.set(this.resume);
      return;
    }
    const mode = this.mode;
    try {
      await this.browser.ready();
    } catch (failure) {
      if (this.mode === mode) this.fallBack(failure);
    }
  }

  /** The page cannot draw: server frames again, and the status line says why. */
  fallBack(failure) {
    if (this.mode === 'server') return;  // e.g. a context lost while not in use: made anew next time
    this.resume = failure.reason === 'room-shader' ? this.mode : null;
    this.mode = 'server';
    this.failure = failure;
    this.link.setRender('server');
    this.render();
    // "auto" asked for the browser only where it can: the status line is enough.
    if (this.classSetting !== 'auto') this.onFallback(this.statusText());
  }

  /** A "class" message's `render`: the teacher's setting (see ClassRender). */
  followClass(render) {
    this.classRender.set(render);
  }

  /** The class's setting this page now follows ('browser' | 'auto'), or null. */
  showClassSetting(setting) {
    this.classSetting = setting;
    this.render();
  }

  /** The server cannot send frame states (why: 'mjpeg' or its error message). */
  refused(why) {
    this.fallBack({ reason: why === 'mjpeg' ? 'mjpeg' : 'server', message: why === 'mjpeg' ? '' : why });
  }

  statusText() {
    const f = this.failure;
    if (!f) return '';
    // The first lines of the cause (for a shader: "scene.frag:9: shader compile error:" and the
    // driver's first message); none where the sentence says it all.
    const detail = ['no-webgl2', 'lost'].includes(f.reason) ? ''
      : String(f.message ?? '').split('\n').filter(Boolean).slice(0, 2).join(' ');
    const why = `${text(`render.fallback.${f.reason}`, this.lang())}${detail ? ` (${detail})` : ''}`;
    return this.classSetting ? `${text('render.class.cannot', this.lang())}: ${why}` : why;
  }

  render() {
    for (const b of this.buttons) {
      b.setAttribute('aria-pressed', String(b.dataset.render === this.mode));
      fill(b, STRINGS[`render.${b.dataset.render}`], this.lang());
      if (b.dataset.render === 'side') b.hidden = !this.shader.own;  // only with a shader of its own
    }
    this.doc.body.dataset.render = this.mode;  // what the browser tests and the style read
    const label = this.mode === 'server' ? 'view.label' : 'view.label.browser';
    this.view.canvas.setAttribute('aria-label', text(label, this.lang()));
    fill(this.title, STRINGS[label], this.lang());
    this.status.hidden = !this.failure;
    this.status.dataset.reason = this.failure?.reason ?? '';
    this.status.textContent = this.statusText();
    this.compare.show(this.mode === 'compare');
    this.compare.renderNote();
    this.side.show(this.mode === 'side');
  }
}
