// The reader's display settings: the language (ja / en / both, from the top bar's buttons) and
// large text (the switch), remembered in localStorage; other modules follow via onLanguage.

import { initialLanguage, safeGet, safeSet, saveLanguage, translatePage } from './i18n.js';

const LARGE_KEY = 'litstream.large';

export class Preferences {
  /** @param {Document} doc  @param {Storage} storage  @param {string} navigatorLanguage */
  constructor(doc, storage, navigatorLanguage) {
    this.doc = doc;
    this.storage = storage;
    this.lang = initialLanguage(storage, navigatorLanguage);
    this.listeners = [];
    this.langButtons = [...doc.querySelectorAll('[data-lang]')];
    this.largeSwitch = doc.querySelector('#large-text');
    for (const b of this.langButtons) b.addEventListener('click', () => this.setLanguage(b.dataset.lang));
    this.largeSwitch.addEventListener('change', (e) => this.setLargeText(e.target.checked));
  }

  /** Runs fn(lang) after every language change, the first one included. */
  onLanguage(fn) {
    this.listeners.push(fn);
  }

  /** Applies the remembered settings to the page. */
  apply() {
    this.setLargeText(safeGet(this.storage, LARGE_KEY) === '1');
    this.setLanguage(this.lang);
  }

  setLanguage(lang) {
    this.lang = lang;
    saveLanguage(this.storage, lang);
    translatePage(this.doc, lang);
    for (const b of this.langButtons) b.setAttribute('aria-pressed', String(b.dataset.lang === lang));
    for (const fn of this.listeners) fn(lang);
  }

  setLargeText(on) {
    this.doc.documentElement.classList.toggle('large', on);
    this.largeSwitch.checked = on;
    safeSet(this.storage, LARGE_KEY, on ? '1' : '0');
  }
}
