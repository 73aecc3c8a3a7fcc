// The fallback view: the room's MJPEG stream in the #view-mjpeg <img>, for browsers and
// proxies that do not let WebSockets through; reloads with backoff when the stream breaks.

import { backoffDelay } from './connection.js';

export class MjpegView {
  /** @param {HTMLImageElement} img  @param {string} url  the room's stream.mjpg */
  constructor(img, url) {
    this.img = img;
    this.url = url;
    this.active = false;
    this.attempt = 0;       // failed loads since the last picture
    this.retryTimer = 0;
  }

  /**
   * Shows the stream. shown(width, height) runs when a picture arrives, failed() when the
   * stream breaks (it is requested again after a backoff).
   */
  start({ shown, failed }) {
    const img = this.img;
    this.active = true;
    img.onload = () => {
      this.attempt = 0;
      shown(img.naturalWidth, img.naturalHeight);
    };
    img.onerror = () => {
      if (!this.active) return;
      failed();
      clearTimeout(this.retryTimer);
      // A new query string, so that the browser asks again instead of reusing the failure.
      this.retryTimer = setTimeout(() => { img.src = `${this.url}?r=${Date.now()}`; }, backoffDelay(this.attempt++));
    };
    img.src = this.url;
    img.hidden = false;
  }

  stop() {
    this.active = false;
    clearTimeout(this.retryTimer);
    const img = this.img;
    img.onload = img.onerror = null;
    img.removeAttribute('src');  // ends the multipart request
    img.hidden = true;
  }
}
