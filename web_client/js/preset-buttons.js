// The exercise steps as buttons (#presets), one row per kind of step, pressed while the room's
// params match; the hint under them (#preset-hint) explains the step chosen last.

import { STRINGS, fill } from './i18n.js';
import { presetActive } from './presets.js';

const ROWS = [
  { key: 'presets.terms', groups: ['all', 'terms'] },
  { key: 'presets.shininess', groups: ['shininess'] },
  { key: 'presets.shading', groups: ['shading'] },
];

export class PresetButtons {
  /**
   * @param {HTMLElement} box  @param {HTMLElement} hint
   * @param {(patch: object) => void} onChoose  applies a step's merge patch
   */
  constructor(box, hint, onChoose) {
    this.box = box;
    this.hint = hint;
    this.onChoose = onChoose;
    this.presets = [];
    this.lastChosen = null;
    this.lang = 'ja';
  }

  /** Shows `presets` (from buildPresets) against the room's `params`, in `lang`. */
  render(presets, params, lang) {
    this.presets = presets;
    this.lang = lang;
    if (!presets.length) return;
    if (!this.box.childElementCount) this.build();
    for (const el of this.box.querySelectorAll('[data-i18n]')) fill(el, STRINGS[el.dataset.i18n], lang);
    for (const preset of presets) {
      const b = this.box.querySelector(`[data-preset="${preset.id}"]`);
      if (!b) continue;
      fill(b.querySelector('.preset-title'), preset.title, lang);
      b.title = lang === 'en' ? preset.hint.en : `${preset.hint.ja}\n${preset.hint.en}`;
      b.setAttribute('aria-pressed', String(presetActive(preset, params)));
    }
    this.renderHint();
  }

  build() {
    for (const row of ROWS) {
      const presets = this.presets.filter((p) => row.groups.includes(p.group));
      if (!presets.length) continue;
      const line = document.createElement('div');
      line.className = 'preset-row';
      line.setAttribute('role', 'group');
      const head = document.createElement('span');
      head.className = 'preset-row-title';
      head.id = `preset-row-${row.groups[0]}`;
      head.dataset.i18n = row.key;
      line.setAttribute('aria-labelledby', head.id);
      const chips = document.createElement('div');
      chips.className = 'preset-chips';
      for (const preset of presets) chips.append(this.button(preset));
      line.append(head, chips);
      this.box.append(line);
    }
  }

  button(preset) {
    const b = document.createElement('button');
    b.type = 'button';
    b.className = `preset preset-${preset.group}`;
    b.dataset.preset = preset.id;
    b.setAttribute('aria-pressed', 'false');
    b.append(Object.assign(document.createElement('span'), { className: 'preset-title' }));
    b.addEventListener('click', () => {
      this.lastChosen = preset;
      this.onChoose(preset.patch);
      this.renderHint();
    });
    return b;
  }

  /** What the last chosen step shows (its formula), else how the steps work. */
  renderHint() {
    const chosen = this.lastChosen;
    if (chosen) {
      this.hint.removeAttribute('data-i18n');
      fill(this.hint, { ja: `${chosen.title.ja}: ${chosen.hint.ja}`, en: `${chosen.title.en}: ${chosen.hint.en}` }, this.lang);
    } else {
      fill(this.hint, STRINGS['presets.hint'], this.lang);
    }
  }
}
