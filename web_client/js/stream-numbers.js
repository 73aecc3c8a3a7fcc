// The numbers under the view (#stats): fps, change→frame latency, bytes per frame (a JPEG or a
// frame state), bandwidth, resolution, viewers, the params version and, while the page draws
// the scene itself, its draw time; from what this page drew and the server's stats.

import { formatBitrate, formatBytes, formatNumber } from './format.js';
import { FrameStats, LatencyTracker } from './stats.js';

export class StreamNumbers {
  /** @param {ParentNode} root  holds the #stat-… elements */
  constructor(root) {
    this.cell = (name) => root.querySelector(`#stat-${name}`);
    this.frameStats = new FrameStats();
    this.latency = new LatencyTracker();
    this.resolution = null;    // "W×H" of the last picture shown
    this.serverStats = null;   // the server's last "stats" message
    this.drawMs = NaN;         // the page's own (median) draw time, while it draws
  }

  /** The page's time to draw a frame state (NaN: it does not draw). */
  setDrawTime(ms) {
    this.drawMs = ms;
  }

  /** A WebSocket frame (by: 'server') or a frame state the page drew (by: 'browser') was shown. */
  frameDrawn({ meta, bytes, width, height, by }) {
    this.frameStats.add(bytes);
    if (by === 'server') this.drawMs = NaN;
    if (meta) this.measure(() => this.latency.drawn(meta.version));
    this.showedPicture(width, height);
  }

  showedPicture(width, height) {
    this.resolution = `${width}×${height}`;
  }

  /** The server answered a patch with `version`: the first frame with it ends a measurement. */
  acknowledged(version, sentAt) {
    this.measure(() => this.latency.expect(version, sentAt));
  }

  /** The server's last "stats" message (viewers). */
  setServerStats(stats) {
    this.serverStats = stats;
  }

  /** Versions restart with a restarted server: forget the measurements in progress. */
  resetLatency() {
    this.latency.reset();
  }

  showVersion(version) {
    this.cell('version').textContent = Number.isFinite(version) ? String(version) : '—';
  }

  /** Redraws the numbers; `live`: frames arrive over the WebSocket, so the page's own counts apply. */
  render(live) {
    const s = this.frameStats.read();
    this.cell('fps').textContent = live ? formatNumber(s.fps, 1) : '—';
    this.renderLatency();
    this.cell('frame').textContent = live && Number.isFinite(s.bytesPerFrame) ? formatBytes(s.bytesPerFrame) : '—';
    const bandwidth = this.cell('bandwidth');
    bandwidth.textContent = live ? formatBitrate(s.bytesPerSecond) : '—';
    bandwidth.title = live ? `${formatBytes(s.bytesPerSecond)}/s` : '';
    this.cell('resolution').textContent = this.resolution ?? '—';
    const viewers = this.serverStats?.viewers;
    this.cell('viewers').textContent = live && Number.isFinite(viewers) ? String(viewers) : '—';
    this.cell('draw').textContent = live && Number.isFinite(this.drawMs) ? `${formatNumber(this.drawMs, 1)} ms` : '—';
  }

  /** Runs a latency update and shows the latency at once when it completed a measurement. */
  measure(update) {
    const before = this.latency.count;
    update();
    if (this.latency.count !== before) this.renderLatency();
  }

  renderLatency() {
    const el = this.cell('latency');
    const last = this.latency.last;
    el.textContent = Number.isFinite(last) ? `${Math.round(last)} ms` : '—';
    const med = this.latency.median;
    el.title = Number.isFinite(med) ? `median of the last ${this.latency.results.length}: ${Math.round(med)} ms` : '';
  }
}
