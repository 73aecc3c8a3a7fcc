// Under the spotlit room's picture on the student's page (class-state.js): that room's shader,
// read-only, both files with line numbers, whose each is and its version, so that the class
// sees the code that draws what it is shown. Polled while the spotlight lasts (the page has no
// WebSocket to that room); drawn again only when its version changes.

import { text } from './i18n.js';
import { fetchShader, shaderSourceView } from './shader-source-view.js';

const POLL_MS = 3000;

export class SpotlightShader {
  /**
   * @param {Document} doc  the section goes after #stage
   * @param {{base: URL, lang: () => string}} o
   */
  constructor(doc, { base, lang }) {
    this.doc = doc;
    this.base = base;
    this.lang = lang;
    this.section = doc.createElement('section');
    this.section.id = 'spotlight-shader';
    this.section.className = 'spotlight-shader';
    this.section.hidden = true;
    this.section.setAttribute('aria-labelledby', 'spotlight-shader-title');
    this.title = Object.assign(doc.createElement('h2'), { id: 'spotlight-shader-title' });
    this.body = doc.createElement('div');
    this.section.append(this.title, this.body);
    doc.querySelector('#stage').after(this.section);
    this.room = null;
    this.shader = null;
    this.timer = 0;
  }

  /** The room in the spotlight now (null: none, or the page's own). */
  show(room) {
    if (room === this.room) return;
    this.room = room;
    this.shader = null;
    clearTimeout(this.timer);
    this.section.hidden = room === null;
    this.body.replaceChildren();
    this.title.textContent = '';
    if (room !== null) this.poll(room);
  }

  async poll(room) {
    try {
      const shader = await fetchShader(this.base, room);
      if (room !== this.room) return;
      if (shader.version !== this.shader?.version) {
        this.shader = shader;
        this.render();
      }
    } catch (err) {
      if (room === this.room) this.title.textContent = text('shader.view.failed', this.lang(), { error: err.message });
    }
    if (room === this.room) this.timer = setTimeout(() => this.poll(room), POLL_MS);
  }

  render() {
    if (!this.shader) return;
    this.section.dataset.version = String(this.shader.version);
    this.title.textContent = text('spotlight.shader', this.lang(), { room: this.room, v: this.shader.version });
    this.body.replaceChildren(shaderSourceView(this.doc, this.shader, this.lang()));
  }
}
