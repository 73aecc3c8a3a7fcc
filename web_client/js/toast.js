// The #toast box: shows what the server refused (a message and the parameter's path), or why
// the page went back to server frames, for a few seconds, in the page's language.

import { text } from './i18n.js';

const SHOW_MS = 6000;

export class Toast {
  /** @param {HTMLElement} el  @param {() => string} lang */
  constructor(el, lang) {
    this.el = el;
    this.lang = lang;
    this.hideTimer = 0;
  }

  /** titleKey: whose message it is (default: the server refused something). */
  show(message, path, titleKey = 'error.server') {
    const el = this.el;
    el.replaceChildren(
      Object.assign(document.createElement('strong'), { textContent: text(titleKey, this.lang()) }),
      ' ',
      document.createTextNode(String(message ?? '')),
    );
    if (path) el.append(' ', Object.assign(document.createElement('code'), { textContent: path }));
    el.hidden = false;
    clearTimeout(this.hideTimer);
    this.hideTimer = setTimeout(() => { el.hidden = true; }, SHOW_MS);
  }
}
