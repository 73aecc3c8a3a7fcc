// The teacher's "Shader" control in the class toolbar: lighting.glsl and deform.glsl in two
// text boxes (pasted, or started from the lecture's files or from a room's, shader-dialog.js),
// Push (POST /api/class/shader: every room of the class, or nothing when the source is refused,
// with the errors at their lines) and Reset (DELETE: the lecture's again), each confirmed first.

import { text } from '../i18n.js';

const FILES = ['lighting', 'deform'];

export class ClassShader {
  /**
   * @param {Document} doc  holds #act-shader, #class-shader and its parts
   * @param {{api: import('./class-api.js').ClassApi, base: URL, klass: string, lang: () => string,
   *          confirm: (message: string) => boolean, onApplied: (body: object) => string}} o
   *        onApplied: marks the rooms of a class action's answer and says what came of it
   */
  constructor(doc, { api, base, klass, lang, confirm, onApplied }) {
    this.api = api;
    this.base = base;
    this.klass = klass;
    this.lang = lang;
    this.confirm = confirm;
    this.onApplied = onApplied;
    this.toggleButton = doc.querySelector('#act-shader');
    this.panel = doc.querySelector('#class-shader');
    this.status = doc.querySelector('#class-shader-status');
    this.errors = doc.querySelector('#class-shader-errors');
    this.boxes = Object.fromEntries(FILES.map((f) => [f, doc.querySelector(`#class-shader-${f}`)]));
    this.lecture = null;  // the lecture's files, once fetched
    this.toggleButton.addEventListener('click', () => this.show(this.panel.hidden));
    doc.querySelector('#class-shader-lecture').addEventListener('click', () => this.startFromLecture());
    doc.querySelector('#class-shader-push').addEventListener('click', () => this.push());
    doc.querySelector('#class-shader-reset').addEventListener('click', () => this.reset());
  }

  async show(on) {
    this.panel.hidden = !on;
    this.toggleButton.setAttribute('aria-expanded', String(on));
    if (on && FILES.every((f) => this.boxes[f].value === '')) await this.startFromLecture();
  }

  /** The lecture's lighting.glsl and deform.glsl (GET /shaders/…). */
  async lectureFiles() {
    if (!this.lecture) {
      const texts = await Promise.all(FILES.map(async (f) => {
        const res = await fetch(new URL(`shaders/${f}.glsl`, this.base), { cache: 'no-store' });
        if (!res.ok) throw new Error(`GET /shaders/${f}.glsl: HTTP ${res.status}`);
        return res.text();
      }));
      this.lecture = Object.fromEntries(FILES.map((f, i) => [f, texts[i]]));
    }
    return this.lecture;
  }

  async startFromLecture() {
    try {
      const lecture = await this.lectureFiles();
      for (const f of FILES) this.boxes[f].value = lecture[f];
    } catch (err) {
      this.say(String(err.message ?? err));
    }
  }

  /** A room's shader document (GET …/shader) in the boxes, to start from. */
  startFrom(shader) {
    for (const f of FILES) this.boxes[f].value = shader?.[f]?.source ?? '';
    this.show(true);
    this.boxes.lighting.focus();
  }

  target() {
    return this.klass ? text('teacher.shader.target.class', this.lang(), { name: this.klass }) : text('teacher.shader.target.all', this.lang());
  }

  say(message, errors = []) {
    this.status.textContent = message;
    this.errors.replaceChildren(...errors.map((e) => Object.assign(document.createElement('li'), {
      textContent: e.line > 0
        ? text('teacher.shader.error', this.lang(), { file: `${e.file}.glsl`, line: e.line, message: e.message })
        : text('teacher.shader.error.file', this.lang(), { file: `${e.file}.glsl`, message: e.message }),
    })));
  }

  async push() {
    if (!this.confirm(text('teacher.shader.confirm-push', this.lang(), { target: this.target() }))) return;
    // A file left as the lecture's is sent as null: the rooms keep the lecture's file itself.
    let lecture = null;
    try { lecture = await this.lectureFiles(); } catch { /* then both are sent as they are */ }
    const body = Object.fromEntries(FILES.map((f) => {
      const value = this.boxes[f].value;
      return [f, lecture && value === lecture[f] ? null : value];
    }));
    this.say(text('teacher.shader.checking', this.lang()));
    await this.answer(() => this.api.pushShader(body));
  }

  async reset() {
    if (!this.confirm(text('teacher.shader.confirm-reset', this.lang(), { target: this.target() }))) return;
    await this.answer(() => this.api.resetShader());
  }

  async answer(call) {
    let res;
    try {
      res = await call();
    } catch (err) {
      this.say(String(err.message ?? err));
      return;
    }
    if (res.status === 200) this.say(this.onApplied(res.body));
    else if (res.status === 400 && Array.isArray(res.body?.errors))
      this.say(text('teacher.shader.refused', this.lang()), res.body.errors);
    else this.say(res.body?.error ?? `HTTP ${res.status}`);
  }
}
