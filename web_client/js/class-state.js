// What the teacher does to this page's room, from the server's "class" messages
// (docs/classroom.md): a lock disables the controls and says so; a spotlight shows another
// room's scene (its MJPEG stream) in place of this one, with a banner naming it, until the
// teacher ends it, and that room's shader under it (spotlight-shader.js). The page's own room
// is untouched meanwhile and comes back as it was.
// "Follow the class" (on unless the student turns it off, remembered for the tab) decides
// whether a spotlight takes over the view.

import { endpoints } from './endpoints.js';
import { safeGet, safeSet, text } from './i18n.js';
import { SpotlightShader } from './spotlight-shader.js';

const FOLLOW_KEY = 'litstream.follow-class';

export class ClassState {
  /**
   * @param {Document} doc  holds #class-banner, #edit-area, #btn-play and #view-spotlight
   * @param {{room: string, location: Location, storage: Storage, prefs: import('./preferences.js').Preferences}} o
   *        prefs: the page's language (the banner follows its changes)
   */
  constructor(doc, { room, location, storage, prefs }) {
    this.room = room;
    this.location = location;
    this.storage = storage;
    this.lang = () => prefs.lang;
    prefs.onLanguage(() => this.render());
    this.banner = doc.querySelector('#class-banner');
    this.bannerText = doc.querySelector('#class-banner-text');
    this.follow = doc.querySelector('#follow-class');
    this.followLabel = doc.querySelector('#follow-class-label');
    this.editArea = doc.querySelector('#edit-area');
    this.play = doc.querySelector('#btn-play');
    this.wrap = doc.querySelector('#stage .view-wrap');
    this.spotView = doc.querySelector('#view-spotlight');
    // The spotlit room's shader, read-only, under the picture.
    this.spotShader = new SpotlightShader(doc, { base: new URL('./', location.href), lang: this.lang });
    prefs.onLanguage(() => this.spotShader.render());
    this.locked = false;
    this.spotlight = null;
    this.shown = null;  // the room whose stream #view-spotlight shows
    this.follow.checked = safeGet(storage, FOLLOW_KEY) !== 'no';
    this.follow.addEventListener('change', () => {
      safeSet(storage, FOLLOW_KEY, this.follow.checked ? 'yes' : 'no');
      this.render();
    });
  }

  /** A "class" message: {locked, spotlight}. */
  set(msg) {
    this.locked = msg.locked === true;
    this.spotlight = typeof msg.spotlight === 'string' && msg.spotlight !== '' ? msg.spotlight : null;
    this.render();
  }

  /** Another room's scene is on the view now. */
  get showingOther() {
    return this.spotlight !== null && this.spotlight !== this.room && this.follow.checked;
  }

  render() {
    const lang = this.lang();
    const other = this.spotlight !== null && this.spotlight !== this.room;
    const lines = [];
    if (this.spotlight !== null)
      lines.push(text(other ? 'class.spotlight' : 'class.spotlight.own', lang, { room: this.spotlight }));
    if (this.locked) lines.push(text('class.locked', lang));
    this.banner.hidden = lines.length === 0;
    this.banner.dataset.locked = String(this.locked);
    this.bannerText.textContent = lines.join(' · ');
    this.followLabel.hidden = !other;
    // Changes are off while locked, and while the view shows another room (they would change
    // this room, out of sight).
    const frozen = this.locked || this.showingOther;
    this.editArea.disabled = frozen;
    this.play.disabled = frozen;
    this.showSpotlight(this.showingOther ? this.spotlight : null);
  }

  showSpotlight(room) {
    if (room === this.shown) return;
    this.shown = room;
    this.spotShader.show(room);
    this.wrap.classList.toggle('spotlit', room !== null);
    if (room === null) {
      this.spotView.removeAttribute('src');  // ends the stream
      this.spotView.hidden = true;
      return;
    }
    this.spotView.src = endpoints(this.location, room).mjpeg;
    this.spotView.alt = text('class.spotlight', this.lang(), { room });
    this.spotView.hidden = false;
  }
}
