// The numbers under the view, measured on this page: frames drawn per second, bytes per frame
// and per second over a sliding window, and the latency from sending a change to drawing the
// first frame rendered with it (matched by params version).

export class FrameStats {
  constructor(windowMs = 2000, now = () => performance.now()) {
    this.windowMs = windowMs;
    this.now = now;
    this.samples = [];  // {t, bytes}
  }

  add(bytes) {
    const t = this.now();
    this.samples.push({ t, bytes });
    this.trim(t);
  }

  trim(t) {
    const cutoff = t - this.windowMs;
    let i = 0;
    while (i < this.samples.length && this.samples[i].t < cutoff) i += 1;
    if (i) this.samples.splice(0, i);
  }

  /** {fps, bytesPerFrame, bytesPerSecond} over the window (zeros when nothing arrived). */
  read() {
    const t = this.now();
    this.trim(t);
    const n = this.samples.length;
    if (n === 0) return { fps: 0, bytesPerFrame: NaN, bytesPerSecond: 0 };
    const bytes = this.samples.reduce((sum, s) => sum + s.bytes, 0);
    // Span: the whole window once it is full, else since the first sample (a fresh start
    // should not read as a low rate).
    const span = Math.max(250, Math.min(this.windowMs, t - this.samples[0].t));
    return { fps: (n * 1000) / span, bytesPerFrame: bytes / n, bytesPerSecond: (bytes * 1000) / span };
  }
}

/**
 * Change → frame latency. expect(version, sentAt) when the server answers a patch with the
 * version it produced; drawn(version) for each frame drawn. The first frame with a version at
 * least V completes every expectation up to V.
 */
export class LatencyTracker {
  constructor(now = () => performance.now(), keep = 15) {
    this.now = now;
    this.keep = keep;
    this.expected = [];       // {version, sentAt}
    this.lastDrawn = null;    // {version, t}
    this.results = [];        // ms, newest last
    this.count = 0;           // measurements so far
  }

  expect(version, sentAt) {
    if (this.lastDrawn && this.lastDrawn.version >= version) {
      // The frame came before the params broadcast that named its version.
      this.record(this.lastDrawn.t - sentAt);
      return;
    }
    this.expected.push({ version, sentAt });
  }

  drawn(version) {
    if (!Number.isFinite(version)) return;
    const t = this.now();
    this.lastDrawn = { version, t };
    const done = this.expected.filter((e) => e.version <= version);
    if (!done.length) return;
    this.expected = this.expected.filter((e) => e.version > version);
    for (const e of done) this.record(t - e.sentAt);
  }

  /** Versions restart when the server restarts: forget what can no longer match. */
  reset() {
    this.expected = [];
    this.lastDrawn = null;
  }

  record(ms) {
    this.count += 1;
    this.results.push(Math.max(0, ms));
    if (this.results.length > this.keep) this.results.shift();
  }

  get last() {
    return this.results.length ? this.results[this.results.length - 1] : NaN;
  }

  get median() {
    if (!this.results.length) return NaN;
    const s = [...this.results].sort((a, b) => a - b);
    const m = s.length >> 1;
    return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
  }
}
