// The dialog that shows one room's shader read-only on the teacher's page: both files with
// line numbers, whose each is (the room's own or the lecture's) and the shader's version,
// as GET /api/rooms/{room}/shader has them; and a button that starts the class's shader
// (class-shader.js) from it.

import { text } from '../i18n.js';
import { fetchShader, shaderSourceView } from '../shader-source-view.js';

export class ShaderDialog {
  /**
   * @param {Document} doc  holds #shader-dialog and its parts
   * @param {{base: URL, lang: () => string, onUse: (shader: object) => void}} o
   */
  constructor(doc, { base, lang, onUse }) {
    this.doc = doc;
    this.base = base;
    this.lang = lang;
    this.dialog = doc.querySelector('#shader-dialog');
    this.title = doc.querySelector('#shader-dialog-title');
    this.body = doc.querySelector('#shader-dialog-body');
    this.status = doc.querySelector('#shader-dialog-status');
    this.shader = null;
    this.room = null;
    doc.querySelector('#shader-dialog-close').addEventListener('click', () => this.dialog.close());
    doc.querySelector('#shader-dialog-use').addEventListener('click', () => {
      if (this.shader) onUse(this.shader);
      this.dialog.close();
    });
  }

  /** Opens the dialog on `room`'s shader as it is now. */
  async open(room) {
    this.room = room;
    this.shader = null;
    this.dialog.dataset.room = room;
    this.title.textContent = text('shader.view.title', this.lang(), { room, v: '…' });
    this.body.replaceChildren();
    this.status.textContent = '';
    if (!this.dialog.open) this.dialog.showModal();
    try {
      const shader = await fetchShader(this.base, room);
      if (this.room !== room) return;  // another room was opened meanwhile
      this.shader = shader;
      this.render();
    } catch (err) {
      this.status.textContent = text('shader.view.failed', this.lang(), { error: err.message });
    }
  }

  /** Again in the page's language. */
  render() {
    if (!this.shader) return;
    this.dialog.dataset.version = String(this.shader.version);
    this.title.textContent = text('shader.view.title', this.lang(), { room: this.room, v: this.shader.version });
    this.body.replaceChildren(shaderSourceView(this.doc, this.shader, this.lang()));
  }
}
