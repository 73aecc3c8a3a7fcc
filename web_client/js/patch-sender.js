// Coalesces control changes into merge patches: edits merge into one pending patch, sent at
// most once per animation frame and only while no earlier patch is waiting for the server's
// answer. A drag of a slider thus costs a handful of messages, each with the newest value.
// Over the server's rate limit (--patch-rate) the refused patch goes again once it allows.

import { combinePatches, leafPaths, reflects } from './json-path.js';

export class PatchSender {
  /**
   * @param {object} o
   * @param {(patch: object) => boolean} o.send  sends one patch; false when it cannot now
   * @param {() => object|null} o.current        the latest document the server confirmed
   * @param {(version: number, sentAt: number) => void} [o.onAcknowledged]
   * @param {(fn: () => void) => void} [o.schedule]  next animation frame (or a short timer)
   * @param {() => number} [o.now]
   * @param {number} [o.timeoutMs]  give up waiting for an answer after this long
   * @param {(fn: () => void, ms: number) => void} [o.later]  runs fn after ms (setTimeout)
   */
  constructor({ send, current, onAcknowledged = () => {}, schedule = nextFrame, now = () => performance.now(), timeoutMs = 1500,
    later = (fn, ms) => setTimeout(fn, ms) }) {
    this.sendFn = send;
    this.current = current;
    this.onAcknowledged = onAcknowledged;
    this.schedule = schedule;
    this.now = now;
    this.timeoutMs = timeoutMs;
    this.later = later;
    this.holdUntil = 0;       // rate limited: nothing goes out before this time
    this.pending = null;
    this.inflight = null;     // {patch, sentAt}
    this.scheduled = false;
    this.sentCount = 0;
    this.timer = 0;
  }

  /** Adds an edit; it goes out with the next flush. */
  queue(patch) {
    this.pending = this.pending ? combinePatches(this.pending, patch) : patch;
    this.requestFlush();
  }

  requestFlush() {
    if (this.scheduled) return;
    this.scheduled = true;
    this.schedule(() => {
      this.scheduled = false;
      this.flush();
    });
  }

  flush() {
    if (!this.pending) return;
    if (this.now() < this.holdUntil) return;  // the retry timer flushes
    if (this.inflight) {
      if (this.now() - this.inflight.sentAt < this.timeoutMs) return;  // the answer will flush
      this.inflight = null;
    }
    const doc = this.current();
    if (doc && reflects(doc, this.pending)) {
      this.pending = null;  // nothing would change: no message, no version to wait for
      return;
    }
    const patch = this.pending;
    if (!this.sendFn(patch)) return;  // not connected: stays pending, flushed on reconnect
    this.pending = null;
    this.sentCount += 1;
    this.inflight = { patch, sentAt: this.now() };
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.flush(), this.timeoutMs + 10);
  }

  /**
   * A params broadcast arrived. Returns true when it answers the patch in flight (it contains
   * all of that patch's values); broadcasts of other viewers' changes leave it waiting.
   */
  onParams(version, params) {
    if (!this.inflight || !reflects(params, this.inflight.patch)) return false;
    const { sentAt } = this.inflight;
    this.inflight = null;
    clearTimeout(this.timer);
    this.onAcknowledged(version, sentAt);
    if (this.pending) this.requestFlush();
    return true;
  }

  /** The server refused the patch in flight: stop waiting for it. */
  onError() {
    this.inflight = null;
    clearTimeout(this.timer);
    if (this.pending) this.requestFlush();
  }

  /**
   * The server dropped the patch in flight for its rate limit: it goes again, merged with
   * newer edits, after `retryAfterMs`, so no edit is lost.
   */
  onRateLimited(retryAfterMs) {
    this.requeueInflight();
    const wait = Math.max(0, Number(retryAfterMs) || 0);
    this.holdUntil = this.now() + wait;
    this.later(() => this.requestFlush(), wait);
  }

  /** The connection dropped: the answer will never come. Pending edits stay for the next one. */
  onDisconnect() {
    this.requeueInflight();
  }

  requeueInflight() {
    if (this.inflight) this.pending = this.pending ? combinePatches(this.inflight.patch, this.pending) : this.inflight.patch;
    this.inflight = null;
    clearTimeout(this.timer);
  }

  /** Paths with a local value not yet confirmed: broadcasts must not overwrite those controls. */
  unconfirmedPaths() {
    const paths = new Set();
    for (const p of [this.pending, this.inflight?.patch]) {
      if (p) for (const path of leafPaths(p)) paths.add(path);
    }
    return paths;
  }
}

function nextFrame(fn) {
  // requestAnimationFrame does not run in a hidden tab; the timer keeps patches moving there.
  let done = false;
  const once = () => { if (!done) { done = true; fn(); } };
  if (typeof requestAnimationFrame === 'function') requestAnimationFrame(once);
  setTimeout(once, 50);
}
