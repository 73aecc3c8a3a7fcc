// The teacher's page (/teacher[?class=NAME]; docs/classroom.md): sign in with the admin token
// (kept in the tab's sessionStorage), then every room of the class at a glance — one stream of
// small pictures and numbers — and the class in hand: a lecture step, any merge patch or the
// defaults for the selected rooms, lock and unlock, the spotlight, the class's shader (and each
// room's, read-only), and a new class with its printable sheet.

import { safeGet, safeSet, text } from '../i18n.js';
import { buildPresets } from '../presets.js';
import { Preferences } from '../preferences.js';
import { Toast } from '../toast.js';
import { ClassApi } from './class-api.js';
import { ClassShader } from './class-shader.js';
import { LoadPanel } from './load-panel.js';
import { RoomGrid } from './room-grid.js';
import { ShaderDialog } from './shader-dialog.js';
import { TeacherLink } from './teacher-link.js';

const TOKEN_KEY = 'litstream.admin-token';
const $ = (sel) => document.querySelector(sel);
const base = new URL('../', window.location.href);
const klass = (new URLSearchParams(window.location.search).get('class') ?? '').trim().toLowerCase();
const prefs = new Preferences(document, window.localStorage, navigator.language);
const lang = () => prefs.lang;
const toast = new Toast($('#toast'), lang);
const token = () => safeGet(window.sessionStorage, TOKEN_KEY) ?? '';
const api = new ClassApi(base, { token, klass });
// What the page learned from the server: the lecture's steps, and the room in the spotlight.
const known = { presets: [], spotlight: null };

const grid = new RoomGrid($('#grid'), {
  lang,
  pageUrl: (room) => new URL(`./?room=${encodeURIComponent(room)}`, base).href,
  onSpotlight: (room) => act(() => (known.spotlight === room ? api.endSpotlight() : api.spotlight(room))),
  onSource: (room) => shaderDialog.open(room),
});

const wsUrl = new URL('api/class/ws', base);
wsUrl.protocol = wsUrl.protocol === 'https:' ? 'wss:' : 'ws:';
if (klass) wsUrl.searchParams.set('class', klass);
const load = new LoadPanel(document, { api, lang, onError: (message) => toast.show(message) });
prefs.onLanguage(() => load.render());

const link = new TeacherLink(wsUrl.href, {
  token,
  onAuth: (ok, retryAfterMs) => {
    $('#sign-in').hidden = ok;
    for (const id of ['#class-tools', '#grid-section', '#make-class']) $(id).hidden = !ok;
    load.show(ok);
    if (ok) return;
    $('#sign-in-status').textContent = retryAfterMs
      ? text('teacher.slowed', lang(), { s: Math.ceil(retryAfterMs / 1000) })
      : text('teacher.refused', lang());
  },
  onRooms: (listing) => {
    known.spotlight = listing.spotlight ?? null;
    $('#act-unspot').hidden = known.spotlight === null;
    grid.update(listing);
  },
  onTile: (meta, blob) => grid.picture(meta, blob),
  onState: (state) => {
    $('#conn').dataset.state = state;
    $('#conn-text').textContent = text(state === 'live' ? 'state.live' : 'state.connecting', lang());
  },
});

/** Runs one class action and says what came of it. */
async function act(call, describe = (body) => text('teacher.done', lang())) {
  let answer;
  try {
    answer = await call();
  } catch (err) {
    toast.show(String(err));
    return;
  }
  if (answer.status >= 400) {
    toast.show(answer.body?.error ?? `HTTP ${answer.status}`);
    return;
  }
  $('#action-result').textContent = describe(answer.body);
}

const chosen = () => {
  const rooms = grid.selected();
  if (!rooms.length) $('#action-result').textContent = text('teacher.none-selected', lang());
  return rooms;
};
// "Applied to 3 of 4 rooms; not: k-04 (why)", and each tile marked.
const appliedText = (body) => {
  grid.results(body.results);
  const refused = (body.results ?? []).filter((r) => !r.ok).map((r) => `${r.room} (${r.error})`);
  const line = text('teacher.applied', lang(), { n: body.applied, m: body.applied + body.refused });
  return refused.length ? `${line}; ${text('teacher.refused-rooms', lang())}: ${refused.join(', ')}` : line;
};

const classShader = new ClassShader(document, {
  api, base, klass, lang, confirm: (message) => window.confirm(message), onApplied: appliedText,
});
const shaderDialog = new ShaderDialog(document, { base, lang, onUse: (shader) => classShader.startFrom(shader) });
prefs.onLanguage(() => shaderDialog.render());

$('#select-all').addEventListener('change', (e) => grid.selectAll(e.target.checked));
$('#act-preset').addEventListener('click', () => {
  const rooms = chosen();
  const preset = known.presets.find((p) => p.id === $('#preset').value);
  if (rooms.length && preset) act(() => api.patch(rooms, preset.patch), appliedText);
});
$('#act-patch').addEventListener('click', () => {
  let patch;
  try {
    patch = JSON.parse($('#patch-text').value);
  } catch {
    toast.show(text('teacher.patch.bad', lang()));
    return;
  }
  const rooms = chosen();
  if (rooms.length) act(() => api.patch(rooms, patch), appliedText);
});
$('#act-reset').addEventListener('click', () => {
  const rooms = chosen();
  if (rooms.length) act(() => api.reset(rooms), appliedText);
});
for (const [id, on] of [['#act-lock', true], ['#act-unlock', false]]) {
  $(id).addEventListener('click', () => {
    const rooms = chosen();
    if (rooms.length) act(() => api.lock(rooms, on), appliedText);
  });
}
// The whole class in one click, whatever is ticked.
for (const [id, on] of [['#act-lock-all', true], ['#act-unlock-all', false]]) {
  $(id).addEventListener('click', () => act(() => api.lock('*', on), appliedText));
}
$('#act-unspot').addEventListener('click', () => act(() => api.endSpotlight()));

// A sign-in on this page: init() then leaves the link to it (a sign-in while init() still
// waited for the server opened a second class WebSocket beside the first).
const signIn = { done: false };
$('#sign-in-form').addEventListener('submit', (e) => {
  e.preventDefault();
  signIn.done = true;
  safeSet(window.sessionStorage, TOKEN_KEY, $('#admin-token').value);
  $('#sign-in-status').textContent = '';
  link.start();
});

$('#make-form').addEventListener('submit', async (e) => {
  e.preventDefault();
  const prefix = $('#make-prefix').value.trim();
  const answer = await api.makeClass(prefix, Number($('#make-count').value));
  if (answer.status !== 201) {
    $('#make-status').textContent = answer.body?.error ?? `HTTP ${answer.status}`;
    return;
  }
  $('#make-status').textContent = '';
  showSheet(answer.body);
});

/** The class sheet: URL and token per student, shown this once; printable. */
function showSheet(made) {
  $('#sheet-title').textContent = text('teacher.sheet', lang(), { name: made.class });
  const rows = made.rooms.map((r) => {
    const tr = document.createElement('tr');
    for (const value of [r.name, new URL(r.url.replace(/^\//, ''), base).href, r.token]) {
      tr.append(Object.assign(document.createElement('td'), { textContent: value }));
    }
    return tr;
  });
  $('#sheet-rows').replaceChildren(...rows);
  $('#sheet').hidden = false;
  $('#sheet').scrollIntoView();
}
$('#sheet-print').addEventListener('click', () => window.print());

prefs.onLanguage(() => {
  const current = $('#preset').value;
  $('#preset').replaceChildren(...known.presets.filter((p) => p.patch).map((p) =>
    Object.assign(document.createElement('option'), { value: p.id, textContent: p.title[lang() === 'en' ? 'en' : 'ja'] })));
  if (current) $('#preset').value = current;
});

async function init() {
  $('#class-name').textContent = klass ? text('teacher.class', lang(), { name: klass }) : text('teacher.all', lang());
  const [listing, schema] = await Promise.all([
    api.listing(),
    fetch(new URL('api/schema', base), { cache: 'no-store' }).then((r) => r.json()),
  ]);
  known.presets = buildPresets(schema);
  prefs.apply();
  if (!listing.admin_mode) {
    $('#no-admin').hidden = false;
    $('#sign-in-form').hidden = true;
    return;
  }
  if (token() && !signIn.done) link.start();  // a token kept from earlier in this tab
}
init().catch((err) => toast.show(String(err)));
