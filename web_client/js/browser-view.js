// Browser rendering on the #view canvas: frame states in, drawn by the page's own renderer
// (render/browser-renderer.js) with the params of each state's version, copied into #view.
// The newest state waits for the next animation frame (a newer one replaces it, like the
// server's latest-frame-wins), so a slow GPU shows fresh frames, not a backlog. The renderer
// draws the room's shader as the page last heard it (room-shader.js): ready() rebuilds its
// programs when the room's shader is newer than theirs, and no state is drawn with old ones.

import { RenderFailure } from './render/browser-renderer.js';
import { decodeBinaryState, stateFromJson } from './render/frame-state.js';

const DRAW_TIMES_KEPT = 60;

export class BrowserView {
  /**
   * @param {object} o
   * @param {import('./live-view.js').LiveView} o.view
   * @param {(version: number) => object|null} o.paramsOf  the params document of a version
   * @param {(hooks: {onLost, onTexture, onFailed}) => Promise<import('./render/browser-renderer.js').BrowserRenderer>} o.create
   *        makes the renderer with the room's shader as it is then
   * @param {import('./room-shader.js').RoomShader} o.shader  the room's shader as the page knows it
   * @param {(failure: RenderFailure) => void} o.onFailure  the renderer cannot draw (any more)
   * @param {(state: object, drawMs: number) => void} o.onDrawn  a state was drawn into #view
   */
  constructor({ view, paramsOf, create, shader, onFailure, onDrawn }) {
    Object.assign(this, { view, paramsOf, create, shader, onFailure, onDrawn });
    this.renderer = null;
    this.creating = null;   // the promise of the renderer being made
    this.waiting = null;    // the newest state not drawn yet
    this.scheduled = false;
    this.drawTimes = [];    // ms, newest last
    this.undecodable = 0;   // malformed frame states skipped
  }

  /**
   * The renderer, made on first use, with the room's newest shader; rejects with a RenderFailure
   * (made again next time; one whose room shader does not compile here is kept, and its last
   * programs with it, to be rebuilt when the room's shader changes).
   */
  ready() {
    if (this.renderer) return Promise.resolve(this.renderer).then((r) => this.upToDate(r));
    this.creating ??= this.create({
      onLost: () => this.fail(new RenderFailure('lost', 'the WebGL context was lost')),
      onTexture: () => this.schedule(),
      onFailed: (failure) => this.fail(failure),
    }).then((renderer) => {
      this.renderer = renderer;
      this.creating = null;
      return this.upToDate(renderer);  // a shader message may have come while it was made
    }, (err) => {
      this.creating = null;
      throw err instanceof RenderFailure ? err : new RenderFailure('resource', String(err?.message ?? err));
    });
    return this.creating;
  }

  /** `renderer`, its programs rebuilt first when the room's shader changed; throws a RenderFailure. */
  upToDate(renderer) {
    const doc = this.shader.doc;
    if (doc && renderer.useShader(doc)) this.schedule();  // the waiting state, with the new programs
    return renderer;
  }

  /** True when the renderer's programs are those of the room's newest shader. */
  current(renderer) {
    return !this.shader.doc || renderer.shaderVersion === this.shader.version;
  }

  /** A frame state from the link ({buffer} binary or {json}); ignored while there is no renderer. */
  push({ buffer, json, bytes }) {
    if (!this.renderer) return;
    let state;
    try {
      state = buffer ? decodeBinaryState(buffer, this.renderer.textureNames) : stateFromJson(json, bytes);
    } catch {
      this.undecodable += 1;  // a broken message: the next state replaces it
      return;
    }
    this.waiting = state;
    this.schedule();
  }

  schedule() {
    if (this.scheduled) return;
    this.scheduled = true;
    nextFrame(() => {
      this.scheduled = false;
      this.drawWaiting();
    });
  }

  drawWaiting() {
    const state = this.waiting;
    const renderer = this.renderer;
    if (!state || !renderer || !this.current(renderer)) return;  // old programs: not drawn
    if (!this.view.isCurrent(state)) {
      this.waiting = null;  // a newer JPEG is on screen already
      return;
    }
    const start = performance.now();
    try {
      if (!renderer.draw(state, this.paramsOf(state.version))) return;  // its texture loads: onTexture
    } catch (err) {
      this.fail(new RenderFailure('resource', String(err?.message ?? err)));
      return;
    }
    this.waiting = null;
    this.view.canvas.dataset.shaderVersion = String(renderer.shaderVersion);  // the tests read it
    this.view.showRendered(renderer.canvas, state);
    const ms = performance.now() - start;
    this.drawTimes.push(ms);
    if (this.drawTimes.length > DRAW_TIMES_KEPT) this.drawTimes.shift();
    this.onDrawn(state, ms);
  }

  /**
   * Median time to draw a state and copy it into #view, over the last draws (NaN before any):
   * the median, so that the first draw (the driver finishing the programs) does not count.
   */
  get drawMs() {
    const t = [...this.drawTimes].sort((a, b) => a - b);
    const m = t.length >> 1;
    return !t.length ? NaN : t.length % 2 ? t[m] : (t[m - 1] + t[m]) / 2;
  }

  /** The renderer is dead (a lost context) or cannot draw this scene: a new one next time. */
  fail(failure) {
    this.renderer = null;
    this.creating = null;
    this.waiting = null;
    this.onFailure(failure);
  }
}

function nextFrame(fn) {
  // requestAnimationFrame does not run in a hidden tab; the timer keeps frames moving there.
  let done = false;
  const once = () => { if (!done) { done = true; fn(); } };
  if (typeof requestAnimationFrame === 'function') requestAnimationFrame(once);
  setTimeout(once, 50);
}
