// A refused shader's errors, where the student looks: in each file's gutter at its own line
// (code-editor.js marks it, the tooltip holds the message), on each file's tab (how many),
// and as a list under the editor, one button per error that opens its tab at its line.

import { text } from './i18n.js';
import { FILES, errorsByLine } from './shader-session.js';

export const FILE_NAMES = { lighting: 'lighting.glsl', deform: 'deform.glsl' };

export class ShaderErrorsView {
  /**
   * @param {Document} doc  holds #shader-errors-box, #shader-errors and each tab's .tab-errors
   * @param {{editors: Record<string, import('./code-editor.js').CodeEditor>, lang: () => string,
   *          onJump: (file: string, line: number) => void}} o
   */
  constructor(doc, { editors, lang, onJump }) {
    this.box = doc.querySelector('#shader-errors-box');
    this.list = doc.querySelector('#shader-errors');
    this.counts = Object.fromEntries(FILES.map((f) => [f, doc.querySelector(`#shader-tab-${f} .tab-errors`)]));
    Object.assign(this, { editors, lang, onJump });
    this.errors = [];
  }

  /** Shows `errors` ({file, line, column, message}, as the server gives them); [] clears them. */
  show(errors) {
    this.errors = errors.filter((e) => FILES.includes(e?.file));
    for (const file of FILES) this.editors[file].setMarkers(errorsByLine(this.errors, file));
    this.render();
  }

  render() {
    const lang = this.lang();
    this.box.hidden = !this.errors.length;
    this.list.replaceChildren(...this.errors.map((e) => this.item(e, lang)));
    for (const file of FILES) {
      const n = this.errors.filter((e) => e.file === file).length;
      this.counts[file].textContent = n ? text('shader.tab.errors', lang, { n }) : '';
    }
  }

  item(e, lang) {
    const li = document.createElement('li');
    const file = FILE_NAMES[e.file];
    const line = Number(e.line) || 0;
    const column = Number(e.column) || 0;
    const where = line <= 0 ? text('shader.error.whole', lang, { file })
      : text(column ? 'shader.error.column' : 'shader.error.line', lang, { file, line, column });
    const button = document.createElement('button');
    button.type = 'button';
    button.className = 'shader-error';
    Object.assign(button.dataset, { file: e.file, line: String(line) });
    button.append(Object.assign(document.createElement('strong'), { textContent: where }), ' ',
      Object.assign(document.createElement('span'), { textContent: String(e.message ?? '') }));
    button.addEventListener('click', () => this.onJump(e.file, Math.max(1, line)));
    li.append(button);
    return li;
  }
}
