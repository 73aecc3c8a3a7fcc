// The side panel: the parameter controls built from the server's schema (loaded with retries),
// the exercise steps and the formula's light terms, all following the room's params.

import { backoffDelay } from './connection.js';
import { ControlPanel } from './controls.js';
import { text } from './i18n.js';
import { getPath, patchFor } from './json-path.js';
import { PresetButtons } from './preset-buttons.js';
import { buildPresets } from './presets.js';

export class ExercisePanel {
  /**
   * @param {Document} doc  holds #control-groups, #presets, #preset-hint and the .formula
   * @param {object} o
   * @param {() => Promise<object>} o.loadSchema   throws when the schema cannot be read
   * @param {() => object|null} o.params           the room's params as last heard
   * @param {() => Set<string>} o.unconfirmed      paths with local values not yet confirmed
   * @param {(patch: object) => void} o.edit
   * @param {() => string} o.lang
   * @param {() => void} o.onLoaded                the controls exist
   */
  constructor(doc, { loadSchema, params, unconfirmed, edit, lang, onLoaded }) {
    this.groups = doc.querySelector('#control-groups');
    this.terms = [...doc.querySelectorAll('.formula [data-term]')];
    Object.assign(this, { loadSchema, params, unconfirmed, edit, lang, onLoaded });
    this.controls = null;   // the ControlPanel, once the schema is in
    this.presets = [];
    this.presetButtons = new PresetButtons(doc.querySelector('#presets'), doc.querySelector('#preset-hint'), edit);
    this.groups.addEventListener('submit', (e) => e.preventDefault());
  }

  /** Builds the controls from the schema; on failure says so and tries again with backoff. */
  async load(attempt = 0) {
    try {
      const schema = await this.loadSchema();
      this.controls = new ControlPanel(this.groups, schema, {
        lang: this.lang(),
        onEdit: (path, value) => this.edit(patchFor(path, value)),
        unconfirmed: this.unconfirmed,
      });
      this.presets = buildPresets(schema);
      this.renderPresets();
      this.onLoaded();
    } catch {
      const msg = Object.assign(document.createElement('p'), { className: 'loading', textContent: text('error.schema', this.lang()) });
      this.groups.replaceChildren(msg);
      setTimeout(() => this.load(attempt + 1), backoffDelay(attempt));
    }
  }

  /** Shows the room's current params. */
  show() {
    const params = this.params();
    this.controls?.update(params, this.unconfirmed());
    // The formula shows which light terms are on (a light of colour 0 contributes nothing).
    for (const term of this.terms) {
      const color = getPath(params, term.dataset.term);
      term.classList.toggle('off', Array.isArray(color) && Math.max(...color) === 0);
    }
    this.renderPresets();
  }

  setLanguage(lang) {
    this.controls?.setLanguage(lang);
    this.renderPresets();
  }

  renderPresets() {
    this.presetButtons.render(this.presets, this.params(), this.lang());
  }
}
