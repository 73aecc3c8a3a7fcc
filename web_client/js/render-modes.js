// Who draws the picture: the Server / Browser / Compare switch above the view (?render= opens
// the page in one). Server: JPEG frames. Browser: frame states drawn by the page with the
// server's shaders. Compare: browser frames beside the server's lossless frame at the same
// time. When the page cannot draw (no WebGL 2, a shader error, a missing mesh or texture, a
// lost context, a server without frame states) it goes back to server frames and the status
// line under the switch says why. The teacher may set the mode for the class (class-render.js):
// the status line then says that the class draws in the browser and this page cannot.

import { BrowserRenderer } from './render/browser-renderer.js';
import { BrowserView } from './browser-view.js';
import { ClassRender } from './class-render.js';
import { CompareView } from './compare-view.js';
import { fill, STRINGS, text } from './i18n.js';
import { ParamsHistory } from './params-history.js';

export const MODES = ['server', 'browser', 'compare'];

/** The mode named by ?render=server|browser|compare (case-insensitive); "server" otherwise. */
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
   * @param {import('./live-view.js').LiveView} o.view
   * @param {{setRender(render: string): void}} o.link
   * @param {() => string} o.lang
   * @param {(message: string) => void} o.onFallback  e.g. a toast
   * @param {(ms: number) => void} o.onDrawTime  the (median) time the page takes to draw a frame
   * @param {Location} o.location  ?render= there is the student's own choice (class-render.js)
   */
  constructor(doc, { ep, schema, store, view, link, lang, onFallback, onDrawTime, location }) {
    Object.assign(this, { doc, link, lang, onFallback, view });
    this.classSetting = null;  // 'browser' | 'auto' while the page follows the teacher's setting
    this.classRender = new ClassRender({ modes: this, location });
    this.buttons = [...doc.querySelectorAll('#render-switch [data-render]')];
    this.status = doc.querySelector('#render-status');
    this.title = doc.querySelector('#view-title');
    this.mode = 'server';
    this.failure = null;  // the last RenderFailure shown
    const history = new ParamsHistory();
    store.onChange(() => history.add(store.version, store.params));
    this.compare = new CompareView(doc, { framePng: ep.framePng, view, lang });
    this.browser = new BrowserView({
      view,
      paramsOf: (version) => history.get(version) ?? store.params,
      create: async (hooks) => BrowserRenderer.create({
        urls: { shaders: ep.shaders, sceneGlb: ep.sceneGlb, texture: ep.texture },
        schema: await schema(),
        texture: store.params?.texture,
        ...hooks,
      }),
      onFailure: (failure) => this.fallBack(failure),
      onDrawn: () => {
        onDrawTime(this.browser.drawMs);
        this.compare.request();
      },
    });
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

  /** Switches to `mode`; browser and compare once the renderer is ready (server frames meanwhile). */
  async set(mode) {
    if (!MODES.includes(mode)) return;
    this.mode = mode;
    this.failure = null;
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
    this.link.setRender('browser');
  }

  /** The page cannot draw: server frames again, and the status line says why. */
  fallBack(failure) {
    if (this.mode === 'server') return;  // e.g. a context lost while not in use: made anew next time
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
  }
}
