// The grid of rooms on the teacher's page: one tile per room with its moving picture, name,
// viewers, fps, params version, time since its last change, and whether it is protected,
// locked or in the spotlight, a line on its worst viewer's link and what runs of its shader
// (its own files, a failed try); a checkbox selects it for the class actions, a button puts it
// in the spotlight, another shows its shader's source, and the picture opens the room large in
// a new tab.

import { text } from '../i18n.js';
import { linkLine } from './link-line.js';
import { shaderLines } from './shader-line.js';

// What of a long name's end stays in sight: a class's room number ("-07"), else 4 letters.
const nameEnd = (name) => /-\d+$/.exec(name)?.[0] ?? name.slice(-4);

/**
 * A room's name on one line: where the tile is too narrow teacher.css cuts it in the middle
 * with an ellipsis, so that its end (the number of a class's room) stays in sight. The title
 * (on hover) and a screen reader have it in full: the two cut pieces are hidden from screen
 * readers, which would read them as two words.
 */
function nameElement(name) {
  const el = Object.assign(document.createElement('strong'), { className: 'room-tile-name', title: name });
  const cut = name.length - nameEnd(name).length;
  const piece = (className, textContent) => {
    const span = Object.assign(document.createElement('span'), { className, textContent });
    span.setAttribute('aria-hidden', 'true');
    return span;
  };
  el.append(
    Object.assign(document.createElement('span'), { className: 'visually-hidden', textContent: name }),
    piece('room-tile-name-start', name.slice(0, cut)),
    piece('room-tile-name-end', name.slice(cut)),
  );
  return el;
}

export class RoomGrid {
  /**
   * @param {HTMLElement} list  the <ul>
   * @param {{lang: () => string, pageUrl: (room: string) => string,
   *          onSpotlight: (room: string) => void, onSource: (room: string) => void}} o
   */
  constructor(list, { lang, pageUrl, onSpotlight, onSource }) {
    this.list = list;
    this.lang = lang;
    this.pageUrl = pageUrl;
    this.onSpotlight = onSpotlight;
    this.onSource = onSource;
    this.tiles = new Map();  // room → {li, img, info, check, version, changedAt, url}
  }

  /** The rooms that are ticked. */
  selected() {
    return [...this.tiles].filter(([, t]) => t.check.checked).map(([name]) => name);
  }

  selectAll(on) {
    for (const t of this.tiles.values()) t.check.checked = on;
  }

  /** A "rooms" listing: tiles for new rooms, gone rooms removed, the numbers brought up to date. */
  update(listing) {
    const names = new Set();
    for (const room of listing.rooms ?? []) {
      names.add(room.name);
      const tile = this.tiles.get(room.name) ?? this.add(room.name);
      this.describe(tile, room, listing.spotlight);
    }
    for (const [name, tile] of this.tiles) {
      if (names.has(name)) continue;
      if (tile.url) URL.revokeObjectURL(tile.url);
      tile.li.remove();
      this.tiles.delete(name);
    }
  }

  /** A new picture of a room. */
  picture(meta, blob) {
    const tile = this.tiles.get(meta.room);
    if (!tile) return;
    const url = URL.createObjectURL(blob);
    tile.img.onload = () => { if (tile.url && tile.url !== url) URL.revokeObjectURL(tile.url); tile.url = url; };
    tile.img.src = url;
    tile.frames = (tile.frames ?? 0) + 1;
    tile.li.dataset.frames = String(tile.frames);
  }

  add(name) {
    const li = document.createElement('li');
    li.className = 'room-tile';
    li.dataset.room = name;
    const link = Object.assign(document.createElement('a'), { href: this.pageUrl(name), target: '_blank', rel: 'noopener' });
    const img = Object.assign(document.createElement('img'), { alt: name, width: 160, height: 120 });
    link.append(img);
    const head = document.createElement('div');
    head.className = 'room-tile-head';
    const check = Object.assign(document.createElement('input'), { type: 'checkbox' });
    check.setAttribute('aria-label', name);
    const title = nameElement(name);
    const spot = Object.assign(document.createElement('button'), { type: 'button', className: 'tool spot' });
    spot.addEventListener('click', () => this.onSpotlight(name));
    const source = Object.assign(document.createElement('button'), { type: 'button', className: 'tool source' });
    source.addEventListener('click', () => this.onSource(name));
    const buttons = Object.assign(document.createElement('div'), { className: 'room-tile-buttons' });
    buttons.append(source, spot);
    head.append(check, title, buttons);
    const info = document.createElement('p');
    info.className = 'room-tile-info';
    const viewers = document.createElement('p');
    viewers.className = 'room-tile-link';
    const shader = document.createElement('p');
    shader.className = 'room-tile-shader';
    li.append(link, head, info, viewers, shader);
    this.list.append(li);
    const tile = { li, img, info, check, spot, source, viewers, shader };
    this.tiles.set(name, tile);
    return tile;
  }

  /** Marks the rooms of a class action's results: took it, or not (with why, as a tooltip). */
  results(results) {
    for (const r of results ?? []) {
      const tile = this.tiles.get(r.room);
      if (!tile) continue;
      tile.li.dataset.result = r.ok ? 'ok' : 'refused';
      tile.li.title = r.ok ? '' : String(r.error ?? '');
    }
  }

  /** The room's worst viewer (link-line.js); empty while nobody watches. */
  describeLink(tile, link, lang) {
    const line = linkLine(link, lang);
    tile.viewers.textContent = line?.text ?? '';
    tile.viewers.hidden = !line;
    tile.li.dataset.link = line ? (line.behind ? 'behind' : 'ok') : 'none';
  }

  /** The room's own shader and its last failed try (shader-line.js); empty on the lecture's. */
  describeShader(tile, shader, lang) {
    const lines = shaderLines(shader, lang);
    tile.shader.replaceChildren(...lines.map((line) => {
      const span = Object.assign(document.createElement('span'), { textContent: line.text, title: line.text });
      span.dataset.failed = String(line.failed);
      return span;
    }));
    tile.shader.hidden = lines.length === 0;
    tile.shader.dataset.failed = String(lines.some((line) => line.failed));
    tile.li.dataset.shader = shader?.lighting === 'room' || shader?.deform === 'room' ? 'own' : 'lecture';
    tile.li.dataset.shaderFailed = String(lines.some((line) => line.failed));
    tile.source.textContent = text('teacher.tile.source', lang);
    tile.source.setAttribute('aria-label', `${text('teacher.tile.source', lang)}: ${tile.check.getAttribute('aria-label')}`);
  }

  describe(tile, room, spotlight) {
    const lang = this.lang();
    const ago = room.changed_seconds_ago;
    const parts = [
      `${text('teacher.viewers', lang)} ${room.viewers}`,
      `${room.fps} fps`,
      `v${room.version}`,
      typeof ago === 'number' ? text('teacher.changed', lang, { s: Math.round(ago) }) : text('teacher.unchanged', lang),
    ];
    if (room.protected) parts.push(text('teacher.protected', lang));
    if (room.locked) parts.push(text('teacher.locked', lang));
    tile.info.textContent = parts.join(' · ');
    this.describeLink(tile, room.link, lang);
    this.describeShader(tile, room.shader, lang);
    tile.li.dataset.locked = String(room.locked === true);
    tile.li.dataset.spotlight = String(spotlight === room.name);
    tile.spot.textContent = text('teacher.spot', lang);
    tile.spot.setAttribute('aria-pressed', String(spotlight === room.name));
  }
}
