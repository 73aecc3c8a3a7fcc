// The Shader panel's starting points (shader-presets.js): a list in the lecture's order, the
// lecture's five steps, then the three beyond it, and a button that puts the chosen one in
// the lighting editor. The hint under it says what the preset does and which parameters an
// Apply of it also sets (per-fragment sets shading).

import { fill, text } from './i18n.js';
import { getPath, leafPaths } from './json-path.js';
import { SHADER_PRESETS } from './shader-presets.js';

const LECTURE_STEPS = 5;  // ambient … per-fragment; the rest go beyond the lecture

export class ShaderPresetPicker {
  /**
   * @param {Document} doc  holds #shader-preset (a select), #shader-preset-load, #shader-preset-hint
   * @param {{lang: () => string, onLoad: (preset: object) => void}} o
   */
  constructor(doc, { lang, onLoad }) {
    this.select = doc.querySelector('#shader-preset');
    this.hint = doc.querySelector('#shader-preset-hint');
    this.lang = lang;
    this.groups = [
      { key: 'shader.presets.lecture', presets: SHADER_PRESETS.slice(0, LECTURE_STEPS) },
      { key: 'shader.presets.beyond', presets: SHADER_PRESETS.slice(LECTURE_STEPS) },
    ].map(({ key, presets }) => {
      const group = document.createElement('optgroup');
      group.dataset.key = key;
      for (const preset of presets) group.append(Object.assign(document.createElement('option'), { value: preset.id }));
      this.select.append(group);
      return group;
    });
    this.select.addEventListener('change', () => this.render());
    doc.querySelector('#shader-preset-load').addEventListener('click', () => onLoad(this.chosen));
    this.render();
  }

  get chosen() {
    return SHADER_PRESETS.find((p) => p.id === this.select.value) ?? SHADER_PRESETS[0];
  }

  render() {
    const lang = this.lang();
    for (const group of this.groups) group.label = text(group.dataset.key, lang);
    SHADER_PRESETS.forEach((preset, k) => {
      const option = this.select.querySelector(`option[value="${preset.id}"]`);
      option.textContent = `${k + 1}. ${titleOf(preset, lang)}`;
    });
    const preset = this.chosen;
    fill(this.hint, preset.description, lang);
    if (preset.params) {
      this.hint.append(Object.assign(document.createElement('span'), {
        className: 'preset-params', textContent: text('shader.preset.params', lang, { patch: describePatch(preset.params) }),
      }));
    }
  }
}

/** A preset's title in `lang` ("both": Japanese / English). */
export function titleOf(preset, lang) {
  const { ja, en } = preset.title;
  return lang === 'en' ? en : lang === 'ja' ? ja : `${ja} / ${en}`;
}

/** A merge patch as "shading = fragment, …". */
export function describePatch(patch) {
  return leafPaths(patch).map((path) => `${path} = ${JSON.stringify(getPath(patch, path))}`).join(', ');
}
