// The view on the #view canvas: JPEG frames from the WebSocket stream (decoded and drawn
// through FrameView) and frames the page rendered itself (copied in from the renderer's
// canvas). Both share the room's seq, so a picture older than the one shown is skipped (a
// JPEG still decoding when the switch to browser rendering drew a newer frame). Each drawn
// frame is recorded on the canvas (data-seq, data-version, data-time, data-frames and
// data-drawn-by "server" or "browser", read by the browser tests) and tints the letterbox;
// the badge in `bars` (#tier-badge) says when a slow link holds the frames below full quality.

import { FrameView } from './frame-view.js';
import { createLetterbox } from './letterbox.js';
import { TierBadge } from './tier-badge.js';

export class LiveView {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {HTMLElement} bars  the element around the canvas whose background shows as bars
   * @param {(info: {meta: object|null, bytes: number, width: number, height: number, by: string}) => void} onDrawn
   */
  constructor(canvas, bars, onDrawn) {
    this.canvas = canvas;
    this.onDrawn = onDrawn;
    this.matchLetterbox = createLetterbox(canvas, bars);
    const badge = bars.querySelector('#tier-badge');
    this.tierBadge = badge ? new TierBadge(badge) : null;
    this.lastSeq = -Infinity;  // of the picture shown
    this.drawnBy = null;       // 'server' | 'browser': who drew the picture shown
    this.lastState = null;     // the frame state of the picture shown, when the page drew it
    this.frames = new FrameView(canvas, (info) => this.drawn(info, 'server'), (meta) => this.isCurrent(meta));
  }

  /** Queues one JPEG with its "frame" metadata. */
  push(blob, meta) {
    this.frames.push(blob, meta);
  }

  /** Forgets the frame waiting to decode (after a reconnect, seq numbers start again). */
  reset() {
    this.frames.reset();
    this.lastSeq = -Infinity;
  }

  show(on) {
    this.canvas.hidden = !on;
  }

  /** The last JPEG drawn, with its metadata, for snapshots. */
  get last() {
    return { blob: this.frames.lastBlob, meta: this.frames.lastMeta };
  }

  /** The frame the page drew itself, as a PNG at the stream's size; null when the server's is shown. */
  async renderedPicture() {
    if (this.drawnBy !== 'browser' || !this.lastState) return null;
    const version = this.lastState.version;
    const blob = await new Promise((resolve) => this.canvas.toBlob(resolve, 'image/png'));
    return blob ? { blob, version, ext: 'png' } : null;
  }

  /** False for a picture older (by seq) than the one shown. */
  isCurrent(meta) {
    return !(Number(meta?.seq) < this.lastSeq);
  }

  /**
   * Shows a frame the page drew (`source`: the renderer's canvas, just drawn) for frame state
   * `state`. False when the view shows a newer picture already (nothing is copied).
   */
  showRendered(source, state) {
    if (!this.isCurrent(state)) return false;
    const { width, height } = source;
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    this.frames.ctx.drawImage(source, 0, 0);
    this.lastState = state;
    this.drawn({ meta: { seq: state.seq, version: state.version, time: state.time }, bytes: state.bytes, width, height }, 'browser');
    return true;
  }

  drawn(info, by) {
    const { meta } = info;
    const data = this.canvas.dataset;
    if (meta) {
      data.seq = String(meta.seq ?? '');
      data.version = String(meta.version ?? '');
      data.time = String(meta.time ?? '');
      if (Number.isFinite(meta.seq)) this.lastSeq = meta.seq;
    }
    this.drawnBy = by;
    if (by === 'server') this.lastState = null;
    data.drawnBy = by;
    data.frames = String(Number(data.frames || 0) + 1);
    this.matchLetterbox();
    this.tierBadge?.shown({ meta, by });
    this.onDrawn({ ...info, by });
  }
}
