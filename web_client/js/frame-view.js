// The live view: JPEG frames in, pixels on the #view canvas out. Decoding runs in a worker
// (createImageBitmap there), else with createImageBitmap on this thread, else through an
// <img>. At most one frame decodes at a time; a frame arriving meanwhile replaces the waiting
// one (latest-frame-wins, like the server), so a slow phone shows fresh frames, not a backlog.
// A half-size frame (tier "small", a slow link) is drawn at the full size: the picture keeps
// its place and size on the screen, only softer.

import { drawSize } from './tier-badge.js';

export class FrameView {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {(info: {meta: object|null, bytes: number, width: number, height: number}) => void} onDrawn
   * @param {(meta: object|null) => boolean} [isCurrent]  false: the canvas shows something newer, skip it
   */
  constructor(canvas, onDrawn, isCurrent = () => true) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d', { alpha: false });
    this.onDrawn = onDrawn;
    this.isCurrent = isCurrent;
    this.busy = false;
    this.waiting = null;       // the newest frame not yet started
    this.dropped = 0;          // frames replaced before being decoded
    this.lastBlob = null;      // the last JPEG drawn, for snapshots
    this.lastMeta = null;
    this.nextId = 1;
    this.callbacks = new Map();
    this.worker = startWorker((data) => this.fromWorker(data), () => this.workerFailed());
  }

  /** Queues one JPEG (Blob) with its "frame" metadata. */
  push(blob, meta) {
    if (this.busy) {
      if (this.waiting) this.dropped += 1;
      this.waiting = { blob, meta };
      return;
    }
    this.decode(blob, meta);
  }

  /** Forgets the waiting frame (e.g. after a reconnect, when seq numbers start again). */
  reset() {
    this.waiting = null;
  }

  async decode(blob, meta) {
    this.busy = true;
    try {
      const bitmap = await this.decodeBitmap(blob);
      this.draw(bitmap, blob, meta);
    } catch {
      // A broken JPEG: skip it; the next one replaces it within a frame interval.
    } finally {
      this.busy = false;
      const next = this.waiting;
      this.waiting = null;
      if (next) this.decode(next.blob, next.meta);
    }
  }

  decodeBitmap(blob) {
    if (this.worker) {
      const id = this.nextId++;
      return new Promise((resolve, reject) => {
        this.callbacks.set(id, { resolve, reject });
        this.worker.postMessage({ id, blob });
      });
    }
    if (typeof createImageBitmap === 'function') return createImageBitmap(blob);
    return decodeWithImage(blob);
  }

  fromWorker({ id, bitmap, error }) {
    const cb = this.callbacks.get(id);
    if (!cb) return;
    this.callbacks.delete(id);
    if (error) cb.reject(new Error(error));
    else cb.resolve(bitmap);
  }

  /** The worker could not start or died: decode on this thread from now on. */
  workerFailed() {
    if (this.worker) this.worker.terminate();
    this.worker = null;
    for (const cb of this.callbacks.values()) cb.reject(new Error('decoder worker failed'));
    this.callbacks.clear();
  }

  draw(bitmap, blob, meta) {
    if (!this.isCurrent(meta)) {
      if (typeof bitmap.close === 'function') bitmap.close();
      return;
    }
    const sent = { width: bitmap.width, height: bitmap.height };  // the numbers show these
    const { width, height } = drawSize(meta, sent.width, sent.height);
    if (this.canvas.width !== width || this.canvas.height !== height) {
      this.canvas.width = width;
      this.canvas.height = height;
    }
    this.ctx.drawImage(bitmap, 0, 0, width, height);
    this.canvas.dataset.tier = meta?.tier ?? 'full';  // what the browser tests read
    if (typeof bitmap.close === 'function') bitmap.close();
    this.lastBlob = blob;
    this.lastMeta = meta;
    this.onDrawn({ meta, bytes: blob.size, width: sent.width, height: sent.height });
  }
}

function startWorker(onMessage, onFailure) {
  if (typeof Worker !== 'function' || typeof createImageBitmap !== 'function') return null;
  try {
    const worker = new Worker(new URL('./decode-worker.js', import.meta.url));
    worker.onmessage = (event) => onMessage(event.data);
    worker.onerror = (event) => { event.preventDefault(); onFailure(); };
    return worker;
  } catch {
    return null;  // e.g. workers blocked by policy: decode on this thread
  }
}

function decodeWithImage(blob) {
  return new Promise((resolve, reject) => {
    const url = URL.createObjectURL(blob);
    const img = new Image();
    img.onload = () => { URL.revokeObjectURL(url); resolve(img); };
    img.onerror = () => { URL.revokeObjectURL(url); reject(new Error('bad JPEG')); };
    img.src = url;
  });
}
