// The play/pause button and the "paused" badge on the view, following the room's
// animation.playing (hidden when the schema has no such switch).

import { STRINGS, fill } from './i18n.js';
import { getPath, patchFor } from './json-path.js';

export class PlayButton {
  /**
   * @param {Document} doc  holds #btn-play and #paused-badge
   * @param {{params: () => object|null, edit: (patch: object) => void, lang: () => string}} o
   */
  constructor(doc, { params, edit, lang }) {
    this.button = doc.querySelector('#btn-play');
    this.badge = doc.querySelector('#paused-badge');
    this.params = params;
    this.edit = edit;
    this.lang = lang;
    this.button.addEventListener('click', () => this.toggle());
  }

  /** true / false, or undefined while the params (or the switch) are missing. */
  get playing() {
    return getPath(this.params(), 'animation.playing');
  }

  toggle() {
    const playing = this.playing;
    if (typeof playing === 'boolean') this.edit(patchFor('animation.playing', !playing));
  }

  update() {
    const b = this.button;
    const playing = this.playing;
    b.hidden = typeof playing !== 'boolean';
    b.setAttribute('aria-pressed', String(playing === false));
    fill(b.querySelector('.btn-text'), STRINGS[playing === false ? 'btn.play' : 'btn.pause'], this.lang());
    // SVG elements have no .hidden property: set the attribute.
    b.querySelector('.icon-play').toggleAttribute('hidden', playing !== false);
    b.querySelector('.icon-pause').toggleAttribute('hidden', playing === false);
    this.badge.hidden = playing !== false;
  }
}
