// The page's wiring: schema → controls and presets, WebSocket → live view, numbers and
// controls, controls → coalesced merge patches. Falls back to the MJPEG stream and REST when
// WebSockets do not get through.

import { Connection, backoffDelay } from './connection.js';
import { ControlPanel } from './controls.js';
import { endpoints, roomFromLocation } from './endpoints.js';
import { formatBitrate, formatBytes, formatNumber } from './format.js';
import { FrameView } from './frame-view.js';
import { STRINGS, fill, initialLanguage, safeGet, safeSet, saveLanguage, text, translatePage } from './i18n.js';
import { getPath, patchFor } from './json-path.js';
import { PatchSender } from './patch-sender.js';
import { buildPresets, presetActive } from './presets.js';
import { FrameStats, LatencyTracker } from './stats.js';

const $ = (sel) => document.querySelector(sel);
const ep = endpoints(window.location, roomFromLocation(window.location));
// A protected room's token: typed once per tab, kept in sessionStorage, sent as the WebSocket
// "auth" message (and as a Bearer header for REST writes); never put in a URL.
const tokenKey = `litstream.token.${ep.room}`;
const roomToken = () => safeGet(window.sessionStorage, tokenKey) ?? '';
function sendAuth() {
  const token = roomToken();
  if (token) connection.send({ type: 'auth', token });
}

const state = {
  lang: initialLanguage(window.localStorage, navigator.language),
  schema: null,
  params: null,
  version: NaN,
  panel: null,
  presets: [],
  mode: 'ws',            // 'ws' | 'mjpeg'
  conn: 'connecting',    // what the status pill shows
  retryAt: 0,
  serverStats: null,
  firstFrame: false,
  resolution: null,
};

const canvas = $('#view');
const frameStats = new FrameStats();
const latency = new LatencyTracker();
const view = new FrameView(canvas, onDrawn);
const connection = new Connection(ep.websocket);
const sender = new PatchSender({
  send: sendPatch,
  current: () => state.params,
  onAcknowledged: (version, sentAt) => {
    if (!Number.isFinite(version)) return;
    const measured = latency.count;
    latency.expect(version, sentAt);
    if (latency.count !== measured) renderLatency();
  },
});

// ---------------------------------------------------------------- language and text size

function setLanguage(lang) {
  state.lang = lang;
  saveLanguage(window.localStorage, lang);
  translatePage(document, lang);
  for (const b of document.querySelectorAll('[data-lang]')) b.setAttribute('aria-pressed', String(b.dataset.lang === lang));
  state.panel?.setLanguage(lang);
  renderPresets();
  renderStatus();
  renderOverlay();
  updatePlayButton();
}

function setLargeText(on) {
  document.documentElement.classList.toggle('large', on);
  $('#large-text').checked = on;
  safeSet(window.localStorage, 'litstream.large', on ? '1' : '0');
}

// ---------------------------------------------------------------- schema, controls, presets

async function loadSchema(attempt = 0) {
  try {
    const res = await fetch(ep.schema, { cache: 'no-store' });
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const schema = await res.json();
    if (!schema || typeof schema !== 'object' || !schema.properties) throw new Error('not a schema');
    state.schema = schema;
    state.panel = new ControlPanel($('#control-groups'), schema, {
      lang: state.lang,
      onEdit: (path, value) => edit(patchFor(path, value)),
      unconfirmed: () => sender.unconfirmedPaths(),
    });
    state.presets = buildPresets(schema);
    renderPresets();
    if (state.params) showParams();
    if (!state.params) fetchParams();
  } catch {
    const msg = document.createElement('p');
    msg.className = 'loading';
    msg.textContent = text('error.schema', state.lang);
    $('#control-groups').replaceChildren(msg);
    setTimeout(() => loadSchema(attempt + 1), backoffDelay(attempt));
  }
}

async function fetchParams() {
  try {
    const res = await fetch(ep.params, { cache: 'no-store' });
    if (!res.ok) return false;
    const doc = await res.json();
    const version = Number(res.headers.get('X-Litstream-Version') ?? NaN);
    // A WebSocket broadcast is newer than (or as new as) anything polled over HTTP.
    if (state.mode === 'mjpeg' || !state.params) onParams(doc, version, false);
    return true;
  } catch {
    return false;
  }
}

const PRESET_ROWS = [
  { key: 'presets.terms', groups: ['all', 'terms'] },
  { key: 'presets.shininess', groups: ['shininess'] },
  { key: 'presets.shading', groups: ['shading'] },
];
let lastPreset = null;

function renderPresets() {
  const box = $('#presets');
  if (!box || !state.presets.length) return;
  if (!box.childElementCount) {
    for (const row of PRESET_ROWS) {
      const presets = state.presets.filter((p) => row.groups.includes(p.group));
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
      for (const preset of presets) {
        const b = document.createElement('button');
        b.type = 'button';
        b.className = `preset preset-${preset.group}`;
        b.dataset.preset = preset.id;
        b.setAttribute('aria-pressed', 'false');
        b.append(Object.assign(document.createElement('span'), { className: 'preset-title' }));
        b.addEventListener('click', () => {
          lastPreset = preset;
          edit(preset.patch);
          renderPresetHint();
        });
        chips.append(b);
      }
      line.append(head, chips);
      box.append(line);
    }
  }
  for (const el of box.querySelectorAll('[data-i18n]')) fill(el, STRINGS[el.dataset.i18n], state.lang);
  for (const preset of state.presets) {
    const b = box.querySelector(`[data-preset="${preset.id}"]`);
    if (!b) continue;
    fill(b.querySelector('.preset-title'), preset.title, state.lang);
    b.title = state.lang === 'en' ? preset.hint.en : `${preset.hint.ja}\n${preset.hint.en}`;
    b.setAttribute('aria-pressed', String(presetActive(preset, state.params)));
  }
  renderPresetHint();
}

/** Under the steps: what the last chosen step shows (its formula), else how the steps work. */
function renderPresetHint() {
  const hint = $('#preset-hint');
  if (lastPreset) {
    hint.removeAttribute('data-i18n');
    fill(hint, { ja: `${lastPreset.title.ja}: ${lastPreset.hint.ja}`, en: `${lastPreset.title.en}: ${lastPreset.hint.en}` }, state.lang);
  } else {
    fill(hint, STRINGS['presets.hint'], state.lang);
  }
}

// ---------------------------------------------------------------- params in and out

function onParams(params, version, viaSocket) {
  if (!params || typeof params !== 'object') return;
  state.params = params;
  if (Number.isFinite(version)) state.version = version;
  if (viaSocket) sender.onParams(version, params);
  showParams();
}

function showParams() {
  state.panel?.update(state.params, sender.unconfirmedPaths());
  // The formula shows which light terms are on (a light of colour 0 contributes nothing).
  for (const term of document.querySelectorAll('.formula [data-term]')) {
    const color = getPath(state.params, term.dataset.term);
    term.classList.toggle('off', Array.isArray(color) && Math.max(...color) === 0);
  }
  renderPresets();
  updatePlayButton();
  $('#stat-version').textContent = Number.isFinite(state.version) ? String(state.version) : '—';
}

function edit(patch) {
  sender.queue(patch);
}

function sendPatch(patch) {
  if (connection.state === 'open') return connection.send({ type: 'params', patch });
  if (state.mode !== 'mjpeg') return false;
  restPatch(patch);
  return true;
}

async function restPatch(patch) {
  try {
    const res = await fetch(ep.params, {
      method: 'PATCH',
      headers: {
        'Content-Type': 'application/merge-patch+json',
        ...(roomToken() ? { Authorization: `Bearer ${roomToken()}` } : {}),
      },
      body: JSON.stringify(patch),
    });
    const body = await res.json().catch(() => null);
    if (res.status === 429) {  // over the server's rate limit: sent again when it allows
      sender.onRateLimited(1000 * (Number(res.headers.get('Retry-After')) || 1));
      return;
    }
    if (!res.ok) {
      showError(body?.error ?? `HTTP ${res.status}`, body?.path);
      sender.onError();
      return;
    }
    const version = Number(res.headers.get('X-Litstream-Version') ?? NaN);
    onParams(body, version, false);
    sender.onParams(version, body);
  } catch {
    sender.onError();
  }
}

// ---------------------------------------------------------------- the live view

function onDrawn({ meta, bytes, width, height }) {
  frameStats.add(bytes);
  const measured = latency.count;
  if (meta && Number.isFinite(meta.version)) latency.drawn(meta.version);
  if (latency.count !== measured) renderLatency();
  if (meta) {
    canvas.dataset.seq = String(meta.seq ?? '');
    canvas.dataset.version = String(meta.version ?? '');
  }
  canvas.dataset.frames = String(Number(canvas.dataset.frames || 0) + 1);
  state.resolution = `${width}×${height}`;
  matchLetterbox();
  if (!state.firstFrame) {
    state.firstFrame = true;
    renderOverlay();
  }
}

/**
 * When the view is wider or taller than the picture, the bars around it take the colour of
 * the picture's corner (the scene's background), so the picture seems to fill the stage.
 * One pixel, read about every two seconds.
 */
let letterboxAt = -Infinity;
let probe = null;
function matchLetterbox() {
  const now = performance.now();
  if (now - letterboxAt < 2000) return;
  letterboxAt = now;
  try {
    // A 1×1 copy to read from, so that the view's own canvas is never read back.
    probe ??= Object.assign(document.createElement('canvas'), { width: 1, height: 1 });
    const ctx = probe.getContext('2d', { willReadFrequently: true });
    ctx.drawImage(canvas, 1, 1, 1, 1, 0, 0, 1, 1);
    const [r, g, b] = ctx.getImageData(0, 0, 1, 1).data;
    $('#stage .view-wrap').style.backgroundColor = `rgb(${r} ${g} ${b})`;
  } catch {
    /* unreadable: the bars stay black */
  }
}

let mjpegAttempt = 0;
let mjpegTimer = 0;
let pollTimer = 0;

function startMjpeg() {
  if (state.mode === 'mjpeg') return;
  state.mode = 'mjpeg';
  const img = $('#view-mjpeg');
  img.onload = () => {
    mjpegAttempt = 0;
    state.firstFrame = true;
    state.resolution = `${img.naturalWidth}×${img.naturalHeight}`;
    setConn('mjpeg');
  };
  img.onerror = () => {
    if (state.mode !== 'mjpeg') return;
    setConn('offline');
    clearTimeout(mjpegTimer);
    mjpegTimer = setTimeout(() => { img.src = `${ep.mjpeg}?r=${Date.now()}`; }, backoffDelay(mjpegAttempt++));
  };
  img.src = ep.mjpeg;
  img.hidden = false;
  canvas.hidden = true;
  setConn('mjpeg');
  clearInterval(pollTimer);
  pollTimer = setInterval(() => fetchParams(), 2000);
  sender.flush();
}

function stopMjpeg() {
  if (state.mode !== 'mjpeg') return;
  state.mode = 'ws';
  clearInterval(pollTimer);
  clearTimeout(mjpegTimer);
  const img = $('#view-mjpeg');
  img.onload = img.onerror = null;
  img.removeAttribute('src');  // ends the multipart request
  img.hidden = true;
  canvas.hidden = false;
}

connection.addEventListener('state', async (event) => {
  const { state: s, retryAt, failedOpens, everOpened } = event.detail;
  if (s === 'open') {
    stopMjpeg();
    latency.reset();   // versions may restart with a restarted server
    view.reset();
    setConn('live');
    sendAuth();  // before any patch: messages arrive in order
    sender.flush();
    return;
  }
  if (s === 'connecting') {
    if (state.mode !== 'mjpeg') setConn(state.conn === 'live' || state.conn === 'waiting' ? 'reconnecting' : 'connecting');
    return;
  }
  if (s === 'waiting') {
    sender.onDisconnect();
    state.retryAt = retryAt;
    if (state.mode === 'mjpeg') return;
    setConn('waiting');
    // WebSockets that never open while HTTP answers (a proxy that drops upgrades): MJPEG.
    if (!everOpened && failedOpens >= 2 && await fetchParams()) startMjpeg();
  }
});

connection.addEventListener('message', (event) => {
  const msg = event.detail;
  if (!msg || typeof msg !== 'object') return;
  if (msg.type === 'params') onParams(msg.params, Number(msg.version), true);
  else if (msg.type === 'stats') state.serverStats = msg;
  else if (msg.type === 'auth') { if (!msg.ok) showError(text('token.refused', state.lang)); }
  else if (msg.type === 'error' && msg.retry_after_ms !== undefined) {
    sender.onRateLimited(msg.retry_after_ms);  // not the user's mistake: no message, a retry
  } else if (msg.type === 'error') {
    showError(msg.error, msg.path);
    sender.onError();
  }
});

connection.addEventListener('frame', (event) => {
  const { blob, meta } = event.detail;
  view.push(blob, meta);
});

// ---------------------------------------------------------------- status, overlay, numbers

function setConn(conn) {
  state.conn = conn;
  document.body.dataset.connection = conn;
  renderStatus();
  renderOverlay();
}

function renderStatus() {
  const el = $('#conn-text');
  const key = { live: 'state.live', connecting: 'state.connecting', reconnecting: 'state.reconnecting', waiting: 'state.retry', mjpeg: 'state.mjpeg', offline: 'state.offline' }[state.conn];
  const seconds = Math.max(1, Math.ceil((state.retryAt - Date.now()) / 1000));
  el.textContent = text(key ?? 'state.connecting', state.lang, { s: seconds });
  $('#conn').dataset.state = state.conn;
}

function renderOverlay() {
  const overlay = $('#overlay');
  let key = null;
  if (state.conn === 'waiting' || state.conn === 'reconnecting' || state.conn === 'offline') key = state.conn === 'offline' ? 'state.offline' : 'state.reconnecting';
  else if (!state.firstFrame) key = 'view.waiting';
  overlay.hidden = !key;
  if (key) fill(overlay.querySelector('.overlay-text'), STRINGS[key], state.lang);
  $('#stage').classList.toggle('stale', Boolean(key) && state.firstFrame);
}

function renderLatency() {
  const el = $('#stat-latency');
  const last = latency.last;
  el.textContent = Number.isFinite(last) ? `${Math.round(last)} ms` : '—';
  const med = latency.median;
  el.title = Number.isFinite(med) ? `median of the last ${latency.results.length}: ${Math.round(med)} ms` : '';
}

function renderNumbers() {
  const s = frameStats.read();
  const live = state.mode === 'ws' && state.conn === 'live';
  $('#stat-fps').textContent = live ? formatNumber(s.fps, 1) : '—';
  renderLatency();
  $('#stat-frame').textContent = live && Number.isFinite(s.bytesPerFrame) ? formatBytes(s.bytesPerFrame) : '—';
  $('#stat-bandwidth').textContent = live ? formatBitrate(s.bytesPerSecond) : '—';
  $('#stat-bandwidth').title = live ? `${formatBytes(s.bytesPerSecond)}/s` : '';
  $('#stat-resolution').textContent = state.resolution ?? '—';
  const viewers = state.serverStats?.viewers;
  $('#stat-viewers').textContent = live && Number.isFinite(viewers) ? String(viewers) : '—';
  if (state.conn === 'waiting') renderStatus();
}

// ---------------------------------------------------------------- toolbar, shortcuts, errors

function updatePlayButton() {
  const b = $('#btn-play');
  const playing = getPath(state.params, 'animation.playing');
  b.hidden = typeof playing !== 'boolean';
  b.setAttribute('aria-pressed', String(playing === false));
  fill(b.querySelector('.btn-text'), STRINGS[playing === false ? 'btn.play' : 'btn.pause'], state.lang);
  // SVG elements have no .hidden property: set the attribute.
  b.querySelector('.icon-play').toggleAttribute('hidden', playing !== false);
  b.querySelector('.icon-pause').toggleAttribute('hidden', playing === false);
  $('#paused-badge').hidden = playing !== false;
}

function togglePlay() {
  const playing = getPath(state.params, 'animation.playing');
  if (typeof playing === 'boolean') edit(patchFor('animation.playing', !playing));
}

async function snapshot() {
  let blob = state.mode === 'ws' ? view.lastBlob : null;
  if (!blob) {
    try {
      const res = await fetch(ep.frame, { cache: 'no-store' });
      if (!res.ok) throw new Error(`HTTP ${res.status}`);
      blob = await res.blob();
    } catch (err) {
      showError(String(err.message || err));
      return;
    }
  }
  const stamp = new Date().toISOString().replace(/[-:]/g, '').replace(/\..*/, '').replace('T', '-');
  const version = view.lastMeta?.version;
  const a = document.createElement('a');
  a.href = URL.createObjectURL(blob);
  a.download = `litstream-${ep.room}-${stamp}${Number.isFinite(version) ? `-v${version}` : ''}.jpg`;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

function fullscreenElement() {
  return document.fullscreenElement ?? document.webkitFullscreenElement ?? null;
}

async function toggleFullscreen() {
  const stage = $('#stage');
  try {
    if (fullscreenElement()) await (document.exitFullscreen ?? document.webkitExitFullscreen).call(document);
    else await (stage.requestFullscreen ?? stage.webkitRequestFullscreen).call(stage);
  } catch {
    /* refused (e.g. not from a user gesture): nothing to do */
  }
}

let toastTimer = 0;
function showError(message, path) {
  const toast = $('#toast');
  const head = text('error.server', state.lang);
  toast.replaceChildren(
    Object.assign(document.createElement('strong'), { textContent: head }),
    ' ',
    document.createTextNode(String(message ?? '')),
  );
  if (path) toast.append(' ', Object.assign(document.createElement('code'), { textContent: path }));
  toast.hidden = false;
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => { toast.hidden = true; }, 6000);
}

function wire() {
  for (const b of document.querySelectorAll('[data-lang]')) b.addEventListener('click', () => setLanguage(b.dataset.lang));
  $('#large-text').addEventListener('change', (e) => setLargeText(e.target.checked));
  $('#btn-play').addEventListener('click', togglePlay);
  $('#btn-snapshot').addEventListener('click', snapshot);
  const fsButton = $('#btn-fullscreen');
  if (!(document.fullscreenEnabled || document.webkitFullscreenEnabled)) fsButton.hidden = true;
  fsButton.addEventListener('click', toggleFullscreen);
  const onFs = () => {
    const on = Boolean(fullscreenElement());
    fsButton.setAttribute('aria-pressed', String(on));
    $('#stage').classList.toggle('fullscreen', on);
  };
  document.addEventListener('fullscreenchange', onFs);
  document.addEventListener('webkitfullscreenchange', onFs);
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey || e.defaultPrevented) return;
    const t = e.target;
    const typing = t instanceof HTMLElement && (t.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA'].includes(t.tagName));
    if (typing) return;
    const key = e.key.toLowerCase();
    if (key === 'f') { e.preventDefault(); toggleFullscreen(); }
    else if (key === 's') { e.preventDefault(); snapshot(); }
    else if (key === ' ' && (t === document.body || t === canvas || t.id === 'stage')) { e.preventDefault(); togglePlay(); }
  });
  $('#control-groups').addEventListener('submit', (e) => e.preventDefault());
  $('#room-name').textContent = ep.room;
  const tokenInput = $('#room-token');
  tokenInput.value = roomToken();
  tokenInput.addEventListener('change', () => {
    safeSet(window.sessionStorage, tokenKey, tokenInput.value.trim());
    sendAuth();
  });
  const share = $('#share-url');
  share.textContent = window.location.href;
  share.href = window.location.href;
  document.addEventListener('visibilitychange', () => {
    if (document.visibilityState === 'visible') connection.retryNow();
  });
}

// ---------------------------------------------------------------- start

function boot() {
  wire();
  setLargeText(safeGet(window.localStorage, 'litstream.large') === '1');
  setLanguage(state.lang);
  setConn('connecting');
  loadSchema();
  if (connection.supported) connection.start();
  else fetchParams().then(() => startMjpeg());
  setInterval(renderNumbers, 500);
  renderNumbers();
}

boot();
