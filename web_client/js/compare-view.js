// Compare mode's panel (#compare): the server's lossless frame at the time of the frame the page
// drew (GET …/frame.png?t=), beside the page's own frame, with the difference image, the PSNR
// and the share of pixels off by more than 3/255. Refreshed at most every MIN_INTERVAL_MS, one
// comparison at a time, and only with a server frame of the same params version, drawn while
// the page's programs are those of the room's newest shader (frame.png names no shader
// version: right after a change the server may be one step ahead of the page for a frame).

import { compareRgba, formatPsnr, formatShare } from './image-compare.js';
import { fill, STRINGS } from './i18n.js';

const MIN_INTERVAL_MS = 400;

export class CompareView {
  /**
   * @param {Document} doc  holds #compare and its canvases and numbers
   * @param {object} o
   * @param {string} o.framePng  the room's frame.png address
   * @param {import('./live-view.js').LiveView} o.view
   * @param {() => string} o.lang
   * @param {() => boolean} [o.current]  false while the page's programs are not the room's newest shader
   * @param {typeof fetch} [o.fetch]
   */
  constructor(doc, { framePng, view, lang, current = () => true, fetch = (...a) => globalThis.fetch(...a) }) {
    Object.assign(this, { framePng, view, lang, current, fetch });
    const $ = (sel) => doc.querySelector(sel);
    this.section = $('#compare');
    this.canvases = { server: $('#compare-server'), browser: $('#compare-browser'), diff: $('#compare-diff') };
    this.cells = { psnr: $('#compare-psnr'), off: $('#compare-off'), time: $('#compare-time'), note: $('#compare-note') };
    this.on = false;
    this.busy = false;
    this.again = false;     // a request came while busy
    this.lastStart = -Infinity;
    this.timer = 0;
    this.noteKey = null;
  }

  show(on) {
    this.on = on;
    this.section.hidden = !on;
    if (on) this.request();
  }

  /** The page drew a new frame: compare it when the last comparison is old enough. */
  request() {
    if (!this.on) return;
    if (this.busy) {
      this.again = true;
      return;
    }
    const wait = this.lastStart + MIN_INTERVAL_MS - performance.now();
    clearTimeout(this.timer);
    if (wait > 0) {
      this.timer = setTimeout(() => this.request(), wait);
      return;
    }
    this.run();
  }

  async run() {
    const state = this.view.lastState;
    if (!state || this.view.drawnBy !== 'browser') return;
    if (!this.current()) {
      this.note('compare.shader');  // the next frame, drawn with the new programs, tries again
      return;
    }
    this.busy = true;
    this.lastStart = performance.now();
    try {
      const { width, height } = this.view.canvas;
      const browser = this.canvases.browser;
      Object.assign(browser, { width, height });
      const bctx = browser.getContext('2d', { willReadFrequently: true });
      bctx.drawImage(this.view.canvas, 0, 0);  // now, before the next frame replaces it
      const mine = bctx.getImageData(0, 0, width, height).data;
      const res = await this.fetch(`${this.framePng}?t=${state.time}`, { cache: 'no-store' });
      if (!res.ok) throw new Error(`frame.png: HTTP ${res.status}`);
      if (Number(res.headers.get('X-Litstream-Version')) !== state.version) {
        this.note('compare.changed');  // the params changed meanwhile: the next frame tries again
        return;
      }
      const bitmap = await createImageBitmap(await res.blob(), { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
      const server = this.canvases.server;
      Object.assign(server, { width: bitmap.width, height: bitmap.height });
      const sctx = server.getContext('2d', { willReadFrequently: true });
      sctx.drawImage(bitmap, 0, 0);
      bitmap.close();
      if (server.width !== width || server.height !== height) {
        this.note('compare.size');
        return;
      }
      const theirs = sctx.getImageData(0, 0, width, height).data;
      const result = compareRgba(mine, theirs, width, height);
      const diff = this.canvases.diff;
      Object.assign(diff, { width, height });
      diff.getContext('2d').putImageData(new ImageData(result.diff, width, height), 0, 0);
      this.showResult(result, state);
    } catch (err) {
      this.note('compare.failed', String(err?.message ?? err));
    } finally {
      this.busy = false;
      if (this.again) {
        this.again = false;
        this.request();
      }
    }
  }

  showResult({ psnr, offShare }, state) {
    this.cells.psnr.textContent = formatPsnr(psnr);
    this.cells.off.textContent = formatShare(offShare);
    this.cells.time.textContent = `t = ${state.time.toFixed(3)} s · seq ${state.seq}`;
    // The exact figures, for the browser tests.
    Object.assign(this.section.dataset, {
      psnr: String(psnr), offShare: String(offShare), time: String(state.time), seq: String(state.seq),
      count: String(Number(this.section.dataset.count || 0) + 1),
    });
    this.note(null);
  }

  note(key, detail = '') {
    this.noteKey = key;
    this.noteDetail = detail;
    this.renderNote();
  }

  /** Re-translates the note (the language changed). */
  renderNote() {
    const el = this.cells.note;
    el.hidden = !this.noteKey;
    if (this.noteKey) fill(el, STRINGS[this.noteKey], this.lang());
    if (this.noteKey && this.noteDetail) el.append(' ', this.noteDetail);
  }
}
