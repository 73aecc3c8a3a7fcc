// The Shader panel (#shader-panel): the room's lighting.glsl and deform.glsl in two editor
// tabs, the starting points, Apply, Reset to the lecture's and Show the difference. It reads
// the room's shader at start and after every reconnect (GET …/shader, into the page's store
// of it, room-shader.js), follows that store (the "shader" messages of the room's WebSocket),
// and applies over the WebSocket ({"type":"shader",…}; PUT when it does not get through). A refusal's errors go to the student's own lines; a change
// by another viewer replaces the editors' text unless the student has unapplied edits, when
// the panel offers the room's version instead.

import { CodeEditor } from './code-editor.js';
import { showDiff } from './diff-view.js';
import { safeGet, safeSet, text } from './i18n.js';
import { FromServer, shaderMessage } from './messages.js';
import { FILE_NAMES, ShaderErrorsView } from './shader-errors-view.js';
import { ShaderApi } from './shader-api.js';
import { ShaderPresetPicker, describePatch, titleOf } from './shader-preset-picker.js';
import { FILES, ShaderSession, isShaderRefusal, shaderDocument } from './shader-session.js';
import { TabStrip } from './tab-strip.js';

// An Apply unanswered this long is given up (a lost message): the server answers every one,
// after its checker's and probe's deadlines (5 s each by default) and the render thread's build.
const ANSWER_MS = 60000;
const DIFF_DELAY_MS = 150;
const FOLD_KEY = 'litstream.shader-panel';
// What the status line keeps while the student types: the answer to the last Apply that did not go live.
const KEEP_WHILE_TYPING = new Set(['shader.refused', 'shader.refused.why', 'shader.rate', 'shader.no-answer', 'shader.unreachable', 'shader.load-failed']);

export class ShaderPanel {
  /**
   * @param {Document} doc  holds #shader-panel and everything in it
   * @param {object} o
   * @param {ReturnType<import('./endpoints.js').endpoints>} o.ep  the room's paths
   * @param {() => string} o.token  the room's token (for a PUT when the WebSocket is down)
   * @param {import('./server-link.js').ServerLink} o.link  its WebSocket carries the shader,
   *        its `shader` holds the room's as last heard, its edit() sends a preset's params
   * @param {import('./preferences.js').Preferences} o.prefs  the page's language, followed
   * @param {Storage} [o.storage]  remembers whether the panel is folded
   * @param {(message: string) => boolean} [o.confirm]  asks before the room's own shader is dropped
   */
  constructor(doc, { ep, token, link, prefs, storage, confirm = (m) => window.confirm(m) }) {
    const connection = link.connection;
    const lang = () => prefs.lang;
    Object.assign(this, { connection, link, lang, storage, confirm });
    this.api = new ShaderApi(ep, { token });
    this.edit = (patch) => link.edit(patch);
    prefs.onLanguage(() => this.setLanguage());
    const $ = (sel) => doc.querySelector(sel);
    this.section = $('#shader-panel');
    this.status = $('#shader-status');
    this.fallback = $('#shader-fallback');
    this.offer = $('#shader-offer');
    this.offerText = $('#shader-offer-text');
    this.diffBox = $('#shader-diff');
    this.diffToggle = $('#shader-diff-toggle');
    this.session = new ShaderSession();
    this.state = { key: 'shader.loading' };  // what the status line says: a key and its values
    this.presetParams = null;  // the params patch of the preset in the lighting editor
    this.sentTexts = null;     // the editors' texts when the Apply in flight went out
    this.reading = false;      // a GET's answer is going into link.shader
    this.lectureReads = {};    // the lecture's files being read, by name
    this.preparing = false;    // an Apply waits for the lecture's text
    this.answerTimer = 0;
    this.diffTimer = 0;
    this.editors = Object.fromEntries(FILES.map((file) => [file, new CodeEditor($(`#shader-file-${file}`), {
      id: `shader-text-${file}`,
      labelledBy: `shader-tab-${file}`,
      describedBy: 'shader-keys shader-errors-box',
      onApply: () => this.apply(),
      onInput: () => this.edited(),
    })]));
    this.tabs = new TabStrip($('#shader-tabs'), () => this.renderDiff());
    this.errors = new ShaderErrorsView(doc, {
      editors: this.editors,
      lang,
      onJump: (file, line) => {
        this.tabs.pick(file);
        this.editors[file].jumpTo(line);
      },
    });
    this.presets = new ShaderPresetPicker(doc, { lang, onLoad: (preset) => this.loadPreset(preset) });
    $('#shader-apply').addEventListener('click', () => this.apply());
    $('#shader-reset').addEventListener('click', () => this.reset());
    $('#shader-load-room').addEventListener('click', () => this.loadRoom());
    this.diffToggle.addEventListener('click', () => this.toggleDiff());
    this.setUpFold($('#shader-fold'), $('#shader-body'));
    link.shader.onChange((msg) => {
      const doc = shaderDocument(msg);
      if (doc && !this.reading) this.receive(doc);
    });
    connection.addEventListener('message', (e) => this.onMessage(e.detail));
    connection.addEventListener('state', (e) => {
      if (e.detail.state !== 'open') return;
      this.session.reconnected();
      this.start();
    });
  }

  /** Reads the room's shader; again with every reconnect. */
  start() {
    this.read();
  }

  /**
   * The lecture's text of `file`: known from the room's document while the room draws the
   * lecture's file (the common case: no request), else read once from /shaders/ when first
   * needed (the difference, an Apply); tried again after a failure.
   */
  lectureText(file) {
    if (this.session.lecture[file] !== undefined) return Promise.resolve(this.session.lecture[file]);
    this.lectureReads[file] ??= this.api.lecture(file).then((source) => {
      this.session.lecture[file] = source;
      return source;
    }, (err) => {
      delete this.lectureReads[file];
      throw err;
    });
    return this.lectureReads[file];
  }

  async read() {
    const since = this.session.heard;
    try {
      const answer = await this.link.api.shader();
      const doc = shaderDocument(answer);
      if (!doc) throw new Error('not a shader document');
      this.receive(doc, { since });
      // The page's store takes it too (when newer than what it holds), without telling the panel again.
      this.reading = true;
      try { this.link.shader.set(answer); } finally { this.reading = false; }
    } catch (err) {
      if (!this.session.room) this.say('shader.load-failed', { error: String(err?.message ?? err) });
    }
  }

  texts() {
    return Object.fromEntries(FILES.map((file) => [file, this.editors[file].value]));
  }

  /** The room's WebSocket: the errors that refuse an Apply ("shader" messages come through link.shader). */
  onMessage(msg) {
    if (!msg || msg.type !== FromServer.error) return;
    if (this.session.sent && msg.retry_after_ms !== undefined) {
      this.session.refused();
      this.settle();
      this.say('shader.rate');
    } else if (isShaderRefusal(msg, Boolean(this.session.sent))) {
      this.refuse(msg.error, Array.isArray(msg.errors) ? msg.errors : []);
    }
  }

  /** The room's shader is `doc`: an Apply's answer, another viewer's change, or a GET. */
  receive(doc, options) {
    const unapplied = this.session.edited(this.texts());
    const outcome = this.session.received(doc, options);
    if (outcome === 'stale') return;
    this.showFallback(doc.fallback);
    if (outcome === 'applied') {
      this.settle();
      this.errors.show([]);
      this.offer.hidden = true;
      // A reset's files become the lecture's in the editors too, unless typed in meanwhile.
      for (const file of FILES) {
        if (this.editors[file].value === this.sentTexts[file]) this.loadFile(file, doc, true);
      }
      if (this.presetParams) this.edit(this.presetParams);
      this.presetParams = null;
      this.say('shader.applied', { version: doc.version });
    } else if (unapplied.length) {
      this.offerRoom(doc);
    } else {
      this.loadTexts(doc);
      this.sayLive();
    }
  }

  /** The editors take the room's files (undoable: as an edit the student may undo). */
  loadTexts(doc, { undoable = false } = {}) {
    for (const file of FILES) this.loadFile(file, doc, undoable);
    this.offer.hidden = true;
    this.renderDiff();
  }

  loadFile(file, doc, undoable) {
    if (this.editors[file].value === doc[file].source) return;
    if (undoable) this.editors[file].replaceAll(doc[file].source);
    else this.editors[file].value = doc[file].source;
  }

  offerRoom(doc) {
    this.offer.hidden = false;
    this.offerVersion = doc.version;
    this.offerText.textContent = text('shader.offer', this.lang(), { version: doc.version });
    this.renderOrigin();
  }

  /** "Load the room's version": the room's files replace the unapplied edits (Ctrl+Z undoes it). */
  loadRoom() {
    const doc = this.session.room;
    if (!doc) return;
    this.presetParams = null;
    this.loadTexts(doc, { undoable: true });
    this.sayLive();
  }

  /** The student typed: the status says whether the editors still hold the room's shader. */
  edited() {
    if (!this.session.sent && !KEEP_WHILE_TYPING.has(this.state.key)) {
      if (this.session.edited(this.texts()).length) this.say('shader.edited');
      else if (this.session.room) this.sayLive();
    }
    clearTimeout(this.diffTimer);
    this.diffTimer = setTimeout(() => this.renderDiff(), DIFF_DELAY_MS);
  }

  loadPreset(preset) {
    this.tabs.pick('lighting');
    this.editors.lighting.replaceAll(preset.lighting);
    this.presetParams = preset.params ?? null;
    this.say('shader.preset.loaded', { title: titleOf(preset, this.lang()) });
    this.renderDiff();
  }

  /** Apply: the edited files go to the room (over the WebSocket, else PUT). */
  async apply() {
    if (this.session.sent || !this.session.room || this.preparing) return;
    // Whether an edited file is the lecture's text again needs the lecture's text.
    this.preparing = true;
    const edited = this.session.edited(this.texts());
    await Promise.all(edited.map((file) => this.lectureText(file).catch(() => null)));
    this.preparing = false;
    const request = this.session.request(this.texts());
    if (request) {
      this.send(request);
    } else if (this.presetParams) {
      // A preset whose text the room draws already (per-fragment after Phong): only its params.
      this.edit(this.presetParams);
      this.say('shader.params-only', { patch: describePatch(this.presetParams) });
      this.presetParams = null;
    } else {
      this.say('shader.unchanged', { version: this.session.room.version });
    }
  }

  /** Reset to the lecture's: both files, after asking when the room has its own. */
  reset() {
    const room = this.session.room;
    if (this.session.sent || !room) return;
    const own = FILES.some((file) => room[file].origin === 'room');
    if (own && !this.confirm(text('shader.reset.confirm', this.lang()))) return;
    if (!own) {
      this.presetParams = null;
      this.loadTexts(room, { undoable: this.session.edited(this.texts()).length > 0 });
      this.sayLive();
      return;
    }
    this.presetParams = null;
    this.send({ lighting: null, deform: null });
  }

  send(request) {
    this.session.sending(request);
    this.sentTexts = this.texts();
    this.say('shader.applying');
    this.section.dataset.busy = 'true';
    clearTimeout(this.answerTimer);
    this.answerTimer = setTimeout(() => {
      this.session.refused();
      this.settle();
      this.say('shader.no-answer');
    }, ANSWER_MS);
    if (this.connection.send(shaderMessage(request))) return;
    // No WebSocket (or not yet): the same request over REST, with the same answers.
    const put = request.lighting === null && request.deform === null ? this.api.remove() : this.api.put(request);
    put.then((answer) => {
      if (!answer.ok) return this.refuse(answer.error, answer.errors);
      const doc = shaderDocument(answer.doc);
      if (doc) this.receive(doc);
    }, (err) => {
      this.session.refused();
      this.settle();
      this.say('shader.unreachable', { error: String(err?.message ?? err) });
    });
  }

  /** The Apply was refused: the errors at their lines; the room keeps its last good shader. */
  refuse(error, errors) {
    this.session.refused();
    this.settle();
    this.errors.show(errors);
    const version = this.session.room?.version ?? '';
    if (errors.length) this.say('shader.refused', { n: errors.length, version });
    else this.say('shader.refused.why', { why: error, version });
  }

  settle() {
    clearTimeout(this.answerTimer);
    delete this.section.dataset.busy;
  }

  showFallback(why) {
    this.fallback.hidden = !why;
    this.fallback.textContent = why ? text('shader.fallback', this.lang(), { why }) : '';
  }

  sayLive() {
    const room = this.session.room;
    if (!room) return;
    const own = FILES.some((file) => room[file].origin === 'room');
    this.say('shader.live', { version: room.version, origin: own ? 'shader.origin.room' : 'shader.origin.lecture' });
  }

  /** The status line: `key` with `values` (a value naming a string key is translated too). */
  say(key, values = {}) {
    this.state = { key, values };
    this.renderStatus();
  }

  renderStatus() {
    const { key, values = {} } = this.state;
    // A value naming a string (the origin) is said in the sentence's own language.
    const say = (lang) => text(key, lang, Object.fromEntries(Object.entries(values)
      .map(([k, v]) => [k, typeof v === 'string' && v.startsWith('shader.') ? text(v, lang) : v])));
    this.status.textContent = this.lang() === 'both' ? `${say('ja')} / ${say('en')}` : say(this.lang());
    this.section.dataset.state = key.replace(/^shader\./, '');
    this.section.dataset.version = String(this.session.room?.version ?? '');
    this.renderOrigin();
  }

  /** Each tab says whether its file is the lecture's or the room's own. */
  renderOrigin() {
    for (const file of FILES) {
      const origin = this.session.room?.[file].origin;
      const el = this.section.querySelector(`#shader-tab-${file} .tab-origin`);
      if (el) el.textContent = origin ? text(`shader.origin.${origin}`, this.lang()) : '';
    }
  }

  toggleDiff() {
    const open = this.diffToggle.getAttribute('aria-expanded') !== 'true';
    this.diffToggle.setAttribute('aria-expanded', String(open));
    this.diffBox.hidden = !open;
    this.renderDiff();
  }

  /** The open diff follows the text of the file whose tab is shown. */
  renderDiff() {
    if (this.diffBox.hidden) return;
    const file = this.tabs.current;
    const lecture = this.session.lecture[file];
    const lang = this.lang();
    if (lecture === undefined) {
      this.diffBox.textContent = text('shader.diff.loading', lang, { file: FILE_NAMES[file] });
      this.lectureText(file).then(() => this.renderDiff(), () => {
        if (this.tabs.current === file) this.diffBox.textContent = text('shader.diff.failed', this.lang(), { file: FILE_NAMES[file] });
      });
      return;
    }
    showDiff(this.diffBox, { lecture, mine: this.editors[file].value, name: FILE_NAMES[file], lang });
  }

  setUpFold(button, body) {
    const apply = (open) => {
      button.setAttribute('aria-expanded', String(open));
      body.hidden = !open;
    };
    apply(safeGet(this.storage, FOLD_KEY) !== 'folded');
    button.addEventListener('click', () => {
      const open = button.getAttribute('aria-expanded') !== 'true';
      safeSet(this.storage, FOLD_KEY, open ? 'open' : 'folded');
      apply(open);
    });
  }

  /** The page's language changed. */
  setLanguage() {
    this.renderStatus();
    this.showFallback(this.session.room?.fallback);
    if (!this.offer.hidden) this.offerText.textContent = text('shader.offer', this.lang(), { version: this.offerVersion });
    this.presets.render();
    this.errors.render();
    this.renderDiff();
  }
}
