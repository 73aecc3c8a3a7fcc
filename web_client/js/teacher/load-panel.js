// The teacher's load panel (docs/classroom.md): what the server's drawing costs now — the
// cores it keeps busy, the rooms it draws, each watched room's fps against its target — and
// the class switch: who draws (server, browser, auto). When rooms stay under their fps the
// panel says the server cannot keep up and offers drawing in the browsers. Polls
// GET /api/class/load while shown; the switch is POST /api/class/render.

import { text } from '../i18n.js';

const POLL_MS = 2000;
// Rooms under their fps on this many polls in a row before the page says so: a room that
// just got its first viewer has no full second of frames yet.
const BEHIND_POLLS = 2;

export class LoadPanel {
  /**
   * @param {Document} doc  holds #load-panel and its parts
   * @param {{api: import('./class-api.js').ClassApi, lang: () => string,
   *          onError: (message: string) => void, pollMs?: number}} o
   */
  constructor(doc, { api, lang, onError, pollMs = POLL_MS }) {
    Object.assign(this, { api, lang, onError, pollMs });
    const $ = (sel) => doc.querySelector(sel);
    this.el = {
      panel: $('#load-panel'), cores: $('#load-cores'), rooms: $('#load-rooms'),
      warning: $('#load-warning'), warningText: $('#load-warning-text'), offer: $('#load-offer'),
      list: $('#load-room-list'), buttons: [...doc.querySelectorAll('#class-render [data-class-render]')],
    };
    this.load = null;     // the last answer
    this.behindPolls = 0;
    this.timer = 0;
    for (const b of this.el.buttons) b.addEventListener('click', () => this.switchTo(b.dataset.classRender));
    this.el.offer.addEventListener('click', () => this.switchTo('browser'));
  }

  /** Shown and polling (signed in), or hidden and quiet. */
  show(on) {
    this.el.panel.hidden = !on;
    clearTimeout(this.timer);
    if (on) this.poll();
  }

  async poll() {
    clearTimeout(this.timer);
    try {
      const answer = await this.api.call('GET', 'api/class/load');
      if (answer.status === 200) this.update(answer.body);
    } catch { /* the server is away: the next poll tries again */ }
    if (!this.el.panel.hidden) this.timer = setTimeout(() => this.poll(), this.pollMs);
  }

  async switchTo(render) {
    const answer = await this.api.call('POST', 'api/class/render', { render }).catch((err) => ({ status: 0, body: { error: String(err) } }));
    if (answer.status !== 200) {
      this.onError(answer.body?.error ?? `HTTP ${answer.status}`);
      return;
    }
    if (this.load) this.update({ ...this.load, render: answer.body.render });
    this.poll();
  }

  update(load) {
    this.behindPolls = load.keeping_up === false ? this.behindPolls + 1 : 0;
    this.load = load;
    this.render();
  }

  render() {
    const load = this.load;
    if (!load) return;
    const lang = this.lang();
    this.el.panel.dataset.render = load.render;
    for (const b of this.el.buttons) b.setAttribute('aria-pressed', String(b.dataset.classRender === load.render));
    this.el.cores.textContent = text('load.cores', lang, { busy: Number(load.cores_busy).toFixed(2), cores: load.cores });
    this.el.rooms.textContent = text('load.rooms', lang, { drawing: load.rooms_drawing, watched: load.rooms_watched });
    const behind = this.behindPolls >= BEHIND_POLLS;
    this.el.panel.dataset.keepingUp = String(!behind);
    this.el.warning.hidden = !behind;
    this.el.warningText.textContent = behind ? text('load.behind', lang, { n: load.rooms_behind }) : '';
    this.el.offer.hidden = !behind || load.render !== 'server';
    const watched = (load.rooms ?? []).filter((r) => r.viewers > 0);
    this.el.list.replaceChildren(...watched.map((r) => {
      const li = document.createElement('li');
      li.dataset.room = r.name;
      li.dataset.behind = String(r.behind === true);
      li.dataset.drawnBy = r.server_viewers > 0 ? 'server' : 'browser';
      const fps = r.target_fps > 0 ? `${r.fps} / ${r.target_fps} fps` : text('load.still', lang);
      li.textContent = `${r.name}: ${fps}`;
      li.title = text(r.server_viewers > 0 ? 'load.by-server' : 'load.by-browser', lang);
      return li;
    }));
  }
}
