// The side by side view (#side, the render switch's "Side by side", offered while the room has a
// shader of its own): the room's picture with its shader beside the same frame drawn with the
// lecture's lighting.glsl and deform.glsl. Both are drawn by the page's renderer from the very
// frame state #view shows, one right after the other: the same time, params, camera and
// texture by construction, no server round trip, one extra draw a frame. (The server's frame
// beside a browser-drawn lecture frame would cost a frame.png a picture and could only match
// the time, not be the same state; e2e.shader_render holds the browser's room picture to the
// server's.)

import { fill, STRINGS } from './i18n.js';

export class SideBySideView {
  /**
   * @param {Document} doc  holds #side, its canvases and captions
   * @param {object} o
   * @param {import('./room-shader.js').RoomShader} o.shader  the room's shader (its version for the caption)
   * @param {() => string} o.lang
   */
  constructor(doc, { shader, lang }) {
    Object.assign(this, { shader, lang });
    const $ = (sel) => doc.querySelector(sel);
    this.section = $('#side');
    this.canvases = { room: $('#side-room'), lecture: $('#side-lecture') };
    this.captions = { room: $('#side-room-caption'), lecture: $('#side-lecture-caption'), time: $('#side-time') };
    this.on = false;
  }

  show(on) {
    this.on = on;
    this.section.hidden = !on;
    this.render();
  }

  /**
   * The page's renderer just drew `state` with the room's shader (its canvas still holds that
   * picture): copy it, then draw the same state with the lecture's shader. Throws a
   * RenderFailure when the lecture's programs cannot be made.
   * @param {import('./render/browser-renderer.js').BrowserRenderer} renderer
   */
  drawn(renderer, state, params) {
    if (!this.on) return;
    copy(renderer.canvas, this.canvases.room);
    if (!renderer.drawLecture(state, params)) return;  // its texture loads: the next frame
    copy(renderer.canvas, this.canvases.lecture);
    this.captions.time.textContent = `t = ${state.time.toFixed(3)} s · seq ${state.seq}`;
    // What the browser tests read: both pictures are of this state.
    Object.assign(this.section.dataset, {
      seq: String(state.seq), time: String(state.time), shaderVersion: String(renderer.shaderVersion),
      count: String(Number(this.section.dataset.count || 0) + 1),
    });
    this.render();
  }

  /** The captions in the page's language. */
  render() {
    const version = Number.isFinite(this.shader.version) ? String(this.shader.version) : '?';
    const room = STRINGS['side.room'];
    fill(this.captions.room, { ja: room.ja.replace('{version}', version), en: room.en.replace('{version}', version) }, this.lang());
    fill(this.captions.lecture, STRINGS['side.lecture'], this.lang());
  }
}

function copy(from, to) {
  if (to.width !== from.width || to.height !== from.height) Object.assign(to, { width: from.width, height: from.height });
  to.getContext('2d').drawImage(from, 0, 0);
}
