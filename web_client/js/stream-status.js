// What the page says about its link to the server: the status pill in the top bar (with the
// reconnect countdown) and the overlay on the view until a picture shows or while it is stale.

import { STRINGS, fill, text } from './i18n.js';

const PILL_KEYS = {
  live: 'state.live', connecting: 'state.connecting', reconnecting: 'state.reconnecting',
  waiting: 'state.retry', mjpeg: 'state.mjpeg', offline: 'state.offline',
};

/** The i18n key of the pill's text for a link state. */
export function pillKey(conn) {
  return PILL_KEYS[conn] ?? 'state.connecting';
}

/** The i18n key of the overlay's text, or null when the view shows a current picture. */
export function overlayKey(conn, pictureShown) {
  if (conn === 'offline') return 'state.offline';
  if (conn === 'waiting' || conn === 'reconnecting') return 'state.reconnecting';
  return pictureShown ? null : 'view.waiting';
}

/** Whole seconds until retryAt, at least 1 (the countdown never reads 0 s). */
export function secondsUntil(retryAt, now) {
  return Math.max(1, Math.ceil((retryAt - now) / 1000));
}

export class StreamStatus {
  /** @param {Document} doc  holds #conn, #conn-text, #overlay and #stage  @param {() => string} lang */
  constructor(doc, lang) {
    this.body = doc.body;
    this.pill = doc.querySelector('#conn');
    this.pillText = doc.querySelector('#conn-text');
    this.overlay = doc.querySelector('#overlay');
    this.stage = doc.querySelector('#stage');
    this.lang = lang;
    this.conn = 'connecting';
    this.retryAt = 0;
    this.pictureShown = false;  // a first picture was drawn (a later overlay means stale)
  }

  set(conn, retryAt = this.retryAt) {
    this.conn = conn;
    this.retryAt = retryAt;
    this.body.dataset.connection = conn;  // what the browser tests read
    this.render();
  }

  /** A picture arrived: the "waiting for frames" overlay goes. */
  showedPicture() {
    if (this.pictureShown) return;
    this.pictureShown = true;
    this.renderOverlay();
  }

  /** Called about twice a second: the countdown moves. */
  tick() {
    if (this.conn === 'waiting') this.renderPill();
  }

  render() {
    this.renderPill();
    this.renderOverlay();
  }

  renderPill() {
    this.pillText.textContent = text(pillKey(this.conn), this.lang(), { s: secondsUntil(this.retryAt, Date.now()) });
    this.pill.dataset.state = this.conn;
  }

  renderOverlay() {
    const key = overlayKey(this.conn, this.pictureShown);
    this.overlay.hidden = !key;
    if (key) fill(this.overlay.querySelector('.overlay-text'), STRINGS[key], this.lang());
    this.stage.classList.toggle('stale', Boolean(key) && this.pictureShown);
  }
}
