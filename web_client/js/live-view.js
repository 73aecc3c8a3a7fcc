// The WebSocket stream's view on the #view canvas: frames decode and draw through FrameView;
// each drawn frame is recorded on the canvas (data-seq, data-version, data-frames, read by the
// browser tests) and tints the letterbox.

import { FrameView } from './frame-view.js';
import { createLetterbox } from './letterbox.js';

export class LiveView {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {HTMLElement} bars  the element around the canvas whose background shows as bars
   * @param {(info: {meta: object|null, bytes: number, width: number, height: number}) => void} onDrawn
   */
  constructor(canvas, bars, onDrawn) {
    this.canvas = canvas;
    this.matchLetterbox = createLetterbox(canvas, bars);
    this.frames = new FrameView(canvas, (info) => this.drawn(info, onDrawn));
  }

  /** Queues one JPEG with its "frame" metadata. */
  push(blob, meta) {
    this.frames.push(blob, meta);
  }

  /** Forgets the frame waiting to decode (after a reconnect, seq numbers start again). */
  reset() {
    this.frames.reset();
  }

  show(on) {
    this.canvas.hidden = !on;
  }

  /** The last JPEG drawn, with its metadata, for snapshots. */
  get last() {
    return { blob: this.frames.lastBlob, meta: this.frames.lastMeta };
  }

  drawn(info, onDrawn) {
    const { meta } = info;
    if (meta) {
      this.canvas.dataset.seq = String(meta.seq ?? '');
      this.canvas.dataset.version = String(meta.version ?? '');
    }
    this.canvas.dataset.frames = String(Number(this.canvas.dataset.frames || 0) + 1);
    this.matchLetterbox();
    onDrawn(info);
  }
}
