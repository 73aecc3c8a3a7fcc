// The web client's DOM-free modules, in Node: colour conversion, sliders, merge patches, the
// patch coalescer, the numbers, the backoff, the room paths, the presets, the room token, the
// REST calls, the params store, the server link (WebSocket ↔ MJPEG fallback), the status
// texts, the keys, the snapshot's name and the teacher tile's line on a room's worst viewer.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, readdir } from 'node:fs/promises';
import { fileURLToPath } from 'node:url';

const web = new URL('../../../web_client/js/', import.meta.url);
const load = (name) => import(new URL(name, web).href);

const { rgbToHex, hexToRgb, sliderScale, formatNumber, formatBytes, formatBitrate, niceStep } = await load('format.js');
const { applyMergePatch, combinePatches, reflects, patchFor, getPath, leafPaths } = await load('json-path.js');
const { PatchSender } = await load('patch-sender.js');
const { FrameStats, LatencyTracker } = await load('stats.js');
const { backoffDelay } = await load('connection.js');
const { endpoints, roomFromLocation } = await load('endpoints.js');

test('colours: [0,1] rgb ↔ #rrggbb', () => {
  assert.equal(rgbToHex([0.2, 0.2, 0.2]), '#333333');
  assert.equal(rgbToHex([1, 0.5, 0]), '#ff8000');
  assert.equal(rgbToHex([-1, 2, NaN]), '#00ff00', 'clamped');
  assert.deepEqual(hexToRgb('#ff8000'), [1, 128 / 255, 0]);
  assert.deepEqual(hexToRgb('#fff'), [1, 1, 1]);
  assert.equal(hexToRgb('red'), undefined);
  for (const hex of ['#000000', '#123456', '#abcdef', '#ffffff']) assert.equal(rgbToHex(hexToRgb(hex)), hex);
});

test('sliders: logarithmic for shininess 1…512, linear otherwise', () => {
  const shine = sliderScale(1, 512, false);
  assert.equal(shine.kind, 'log');
  assert.equal(shine.fromSlider(shine.min), 1);
  assert.equal(shine.fromSlider(shine.max), 512);
  assert.ok(Math.abs(shine.fromSlider(shine.toSlider(32)) - 32) < 0.5);
  assert.ok(shine.toSlider(32) > 400 && shine.toSlider(32) < 700, '32 sits mid-slider, not at the left end');
  const speed = sliderScale(0, 10, false);
  assert.equal(speed.kind, 'linear');
  assert.equal(speed.step, 0.02);
  assert.equal(speed.fromSlider('3.14159'), 3.14);
  const width = sliderScale(64, 1920, true);
  assert.equal(width.kind, 'linear', 'integer ranges under two decades stay linear');
  assert.equal(width.fromSlider('640.4'), 640);
  assert.equal(niceStep(0.07), 0.05);
  assert.equal(niceStep(3), 2);
});

test('number formatting', () => {
  assert.equal(formatNumber(32), '32');
  assert.equal(formatNumber(0.15), '0.15');
  assert.equal(formatNumber(1 / 3), '0.333');
  assert.equal(formatBytes(512), '512 B');
  assert.equal(formatBytes(9100), '9.1 kB');
  assert.equal(formatBytes(2.5e6), '2.5 MB');
  assert.equal(formatBitrate(125000), '1 Mbit/s');
  assert.equal(formatBitrate(1000), '8 kbit/s');
});

test('merge patches (RFC 7386) and paths', () => {
  const doc = { light: { ambient: [0.2, 0.2, 0.2], position: [3, 4, 2] }, shading: 'vertex' };
  assert.deepEqual(applyMergePatch(doc, { light: { ambient: [1, 1, 1] } }),
    { light: { ambient: [1, 1, 1], position: [3, 4, 2] }, shading: 'vertex' });
  assert.deepEqual(applyMergePatch(doc, { shading: null }), { light: doc.light });
  assert.deepEqual(doc.light.ambient, [0.2, 0.2, 0.2], 'input untouched');
  assert.deepEqual(combinePatches({ a: { b: 1 } }, { a: { c: 2 }, d: null }), { a: { b: 1, c: 2 }, d: null });
  assert.deepEqual(patchFor('material.shininess', 8), { material: { shininess: 8 } });
  assert.equal(getPath(doc, 'light.position.1'), 4);
  assert.deepEqual(leafPaths({ light: { ambient: [1, 1, 1], marker: true }, shading: 'x' }),
    ['light.ambient', 'light.marker', 'shading']);
  assert.ok(reflects(doc, { light: { ambient: [0.2, 0.2, 0.2 + 1e-9] } }));
  assert.ok(!reflects(doc, { light: { ambient: [0.2, 0.2, 0.3] } }));
  assert.ok(!reflects(doc, { camera: { fov: 45 } }));
});

function fakeSender() {
  const sent = [];
  let doc = { material: { shininess: 32 }, light: { ambient: [0.2, 0.2, 0.2] } };
  const frames = [];
  let t = 0;
  const acks = [];
  const timers = [];
  const sender = new PatchSender({
    send: (patch) => { sent.push(patch); return true; },
    current: () => doc,
    onAcknowledged: (version, sentAt) => acks.push({ version, sentAt }),
    schedule: (fn) => frames.push(fn),
    now: () => t,
    timeoutMs: 1000,
    later: (fn, ms) => timers.push({ fn, at: t + ms }),
  });
  return {
    sender, sent, acks, timers,
    frame: () => frames.splice(0).forEach((fn) => fn()),
    setDoc: (d) => { doc = d; },
    advance: (ms) => { t += ms; },
  };
}

test('patch coalescing: one message per frame, one in flight, newest value wins', () => {
  const f = fakeSender();
  for (let v = 33; v <= 60; v++) f.sender.queue(patchFor('material.shininess', v));  // a drag within one frame
  f.frame();
  assert.deepEqual(f.sent, [{ material: { shininess: 60 } }]);
  f.sender.queue(patchFor('material.shininess', 70));
  f.sender.queue(patchFor('light.ambient', [1, 1, 1]));
  f.frame();
  assert.equal(f.sent.length, 1, 'waits for the answer to the patch in flight');
  assert.deepEqual([...f.sender.unconfirmedPaths()].sort(), ['light.ambient', 'material.shininess']);
  // Another viewer's broadcast does not count as the answer.
  f.sender.onParams(5, { material: { shininess: 32 }, light: { ambient: [0, 0, 0] } });
  f.frame();
  assert.equal(f.sent.length, 1);
  f.advance(40);
  const doc = { material: { shininess: 60 }, light: { ambient: [0.2, 0.2, 0.2] } };
  f.setDoc(doc);
  assert.equal(f.sender.onParams(6, doc), true);
  assert.deepEqual(f.acks, [{ version: 6, sentAt: 0 }]);
  f.frame();
  assert.deepEqual(f.sent[1], { material: { shininess: 70 }, light: { ambient: [1, 1, 1] } }, 'merged');
});

test('patch coalescing: a no-op is not sent; a lost answer times out; errors release', () => {
  const f = fakeSender();
  f.sender.queue(patchFor('material.shininess', 32));
  f.frame();
  assert.equal(f.sent.length, 0, 'nothing would change');
  f.sender.queue(patchFor('material.shininess', 40));
  f.frame();
  f.sender.queue(patchFor('material.shininess', 41));
  f.frame();
  assert.equal(f.sent.length, 1);
  f.advance(1001);
  f.sender.flush();
  assert.equal(f.sent.length, 2, 'sent after the timeout');
  f.sender.queue(patchFor('material.shininess', 42));
  f.sender.onError();
  f.frame();
  assert.equal(f.sent.length, 3, 'an error answer frees the next patch');
  f.sender.onDisconnect();
  assert.ok(f.sender.unconfirmedPaths().has('material.shininess'), 'kept for the next connection');
});

test('patch coalescing: a rate-limited patch goes again, merged, when the limit allows', () => {
  const f = fakeSender();
  f.sender.queue(patchFor('material.shininess', 40));
  f.frame();
  f.sender.queue(patchFor('light.ambient', [1, 1, 1]));
  f.sender.onRateLimited(250);
  f.frame();
  assert.equal(f.sent.length, 1, 'nothing goes out while the server refuses');
  assert.equal(f.timers.length, 1);
  f.advance(250);
  f.timers.splice(0).forEach((timer) => { assert.equal(timer.at, 250); timer.fn(); });
  f.frame();
  assert.deepEqual(f.sent[1], { material: { shininess: 40 }, light: { ambient: [1, 1, 1] } },
    'the refused edit is not lost');
});

test('frame numbers: fps, bytes per frame, bandwidth over a window', () => {
  let t = 0;
  const s = new FrameStats(2000, () => t);
  assert.equal(s.read().fps, 0);
  for (let i = 0; i < 60; i++) { s.add(10000); t += 1000 / 30; }
  const r = s.read();
  assert.ok(Math.abs(r.fps - 30) < 1.5, `fps ${r.fps}`);
  assert.equal(r.bytesPerFrame, 10000);
  assert.ok(Math.abs(r.bytesPerSecond - 300000) < 15000);
  t += 5000;
  assert.equal(s.read().fps, 0, 'nothing recent: 0 fps');
});

test('latency: from sending a change to the first frame with its version', () => {
  let t = 0;
  const l = new LatencyTracker(() => t);
  l.expect(7, 0);
  t = 10; l.drawn(6);
  assert.ok(Number.isNaN(l.last), 'an older frame does not count');
  t = 42; l.drawn(8);
  assert.equal(l.last, 42, 'a newer version counts');
  t = 100; l.drawn(9);
  t = 100; l.expect(9, 90);
  assert.equal(l.last, 10, 'the frame came before the version was known');
  assert.equal(l.median, 26);
});

test('reconnect backoff grows, is capped and jittered', () => {
  const mid = () => 0.5;
  assert.equal(backoffDelay(0, { random: mid }), 500);
  assert.equal(backoffDelay(1, { random: mid }), 1000);
  assert.equal(backoffDelay(3, { random: mid }), 4000);
  assert.equal(backoffDelay(10, { random: mid }), 8000);
  assert.equal(backoffDelay(2, { random: () => 0 }), 1600);
  assert.ok(backoffDelay(2, { random: () => 0.999 }) < 2400);
});

test('rooms: bare paths for default, /api/rooms/NAME/... otherwise', () => {
  const at = (href) => ({ href, search: new URL(href).search });
  const d = endpoints(at('http://h:8080/'), 'default');
  assert.equal(d.params, 'http://h:8080/api/params');
  assert.equal(d.websocket, 'ws://h:8080/ws');
  assert.equal(d.mjpeg, 'http://h:8080/stream.mjpg');
  assert.equal(d.savedPage, 'http://h:8080/api/page.html');
  const loc = at('https://h/lit/?room=lab-2');
  assert.equal(roomFromLocation(loc), 'lab-2');
  const r = endpoints(loc, 'lab-2');
  assert.equal(r.params, 'https://h/lit/api/rooms/lab-2/params');
  assert.equal(r.websocket, 'wss://h/lit/api/rooms/lab-2/ws');
  assert.equal(r.frame, 'https://h/lit/api/rooms/lab-2/frame.jpg');
  assert.equal(r.savedPage, 'https://h/lit/api/rooms/lab-2/page.html');
  assert.equal(r.schema, 'https://h/lit/api/schema');
  assert.equal(roomFromLocation(at('http://h/?room=../x')), 'default', 'odd names are refused');
  assert.equal(roomFromLocation(at('http://h/?room=Lab-3')), 'lab-3', 'case folded as the server wants');
});

test('the page loads nothing from another site', async () => {
  const root = fileURLToPath(new URL('../../../web_client/', import.meta.url));
  const scripts = (await readdir(root + 'js', { recursive: true })).filter((f) => f.endsWith('.js')).map((f) => `js/${f}`);
  assert.ok(scripts.includes('js/main.js'));
  for (const file of ['index.html', 'style.css', ...scripts]) {
    const body = await readFile(root + file, 'utf8');
    const external = body.match(/(src|href)\s*=\s*["']?(https?:)?\/\/[^"'\s>]+/gi) ?? [];
    const cssUrls = (body.match(/url\(\s*["']?(https?:)?\/\//gi) ?? []);
    const imports = body.match(/import[^'"]*['"](https?:)?\/\/[^'"]+['"]/g) ?? [];
    assert.deepEqual([...external, ...cssUrls, ...imports], [], `${file} refers to another site`);
  }
});

test('presets follow the schema defaults and skip what the schema lacks', async () => {
  const { buildPresets, presetActive } = await load('presets.js');
  const color = (d) => ({ type: 'array', 'x-widget': 'color', default: d });
  const schema = {
    type: 'object',
    properties: {
      light: { type: 'object', properties: { ambient: color([0.2, 0.2, 0.2]), diffuse: color([0.8, 0.8, 0.8]), specular: color([1, 1, 1]) } },
      material: { type: 'object', properties: { shininess: { type: 'number', minimum: 1, maximum: 100, default: 32 } } },
    },
  };
  const presets = buildPresets(schema);
  const byId = Object.fromEntries(presets.map((p) => [p.id, p]));
  assert.equal(byId.vertex, undefined, 'no shading in this schema: no shading presets');
  assert.deepEqual(byId.specular.patch, { light: { ambient: [0, 0, 0], diffuse: [0, 0, 0], specular: [1, 1, 1] } });
  assert.deepEqual(byId.diffuse.patch.light.diffuse, [0.8, 0.8, 0.8]);
  assert.equal(byId['shiny-high'].patch.material.shininess, 100, 'clamped to the schema maximum');
  assert.deepEqual(byId.defaults.patch, { light: { ambient: [0.2, 0.2, 0.2], diffuse: [0.8, 0.8, 0.8], specular: [1, 1, 1] }, material: { shininess: 32 } });
  assert.ok(presetActive(byId.defaults, { light: { ambient: [0.2, 0.2, 0.2], diffuse: [0.8, 0.8, 0.8], specular: [1, 1, 1] }, material: { shininess: 32 } }));
  assert.ok(!presetActive(byId.specular, { light: { ambient: [0.2, 0.2, 0.2], diffuse: [0, 0, 0], specular: [1, 1, 1] } }));
});

test('each module keeps its state inside it: no module-level let or var', async () => {
  const root = fileURLToPath(web);
  // controls.js: one counter for element ids, unique on the page across panels.
  const allowed = new Set(['controls.js:let uid = 0;']);
  const found = [];
  for (const file of (await readdir(root, { recursive: true })).filter((f) => f.endsWith('.js'))) {
    const body = await readFile(root + file, 'utf8');
    for (const line of body.split('\n')) {
      if (/^(let|var)\s/.test(line) && !allowed.has(`${file}:${line.trim()}`)) found.push(`${file}: ${line}`);
    }
  }
  assert.deepEqual(found, []);
  const main = await readFile(root + 'main.js', 'utf8');
  // 118 lines until the Shader panel's two (its import and its one statement).
  assert.ok(main.split('\n').length < 125, 'main.js stays a short wiring module');
});

function memoryStorage(initial = {}) {
  const items = new Map(Object.entries(initial));
  return { getItem: (k) => (items.has(k) ? items.get(k) : null), setItem: (k, v) => items.set(k, String(v)), items };
}

test('room token: per room, trimmed, empty when none or when storage throws', async () => {
  const { createRoomToken } = await load('room-token.js');
  const storage = memoryStorage();
  const lab = createRoomToken(storage, 'lab1');
  assert.equal(lab.get(), '');
  lab.set('  s3cret \n');
  assert.equal(lab.get(), 's3cret');
  assert.equal(storage.items.get('litstream.token.lab1'), 's3cret');
  assert.equal(createRoomToken(storage, 'default').get(), '', 'another room has its own token');
  const broken = { getItem: () => { throw new Error('denied'); }, setItem: () => { throw new Error('denied'); } };
  const t = createRoomToken(broken, 'lab1');
  t.set('x');
  assert.equal(t.get(), '');
});

/** A fetch that answers from `routes` ("METHOD url" → {status, body, headers}) and records calls. */
function fakeFetch(routes) {
  const calls = [];
  const fetch = async (url, init = {}) => {
    const method = init.method ?? 'GET';
    calls.push({ url, method, headers: init.headers ?? {}, body: init.body });
    const route = routes[`${method} ${url}`];
    if (!route) throw new TypeError('Failed to fetch');
    const headers = new Map(Object.entries(route.headers ?? {}).map(([k, v]) => [k.toLowerCase(), String(v)]));
    return {
      ok: route.status >= 200 && route.status < 300,
      status: route.status,
      headers: { get: (k) => headers.get(k.toLowerCase()) ?? null },
      json: async () => (typeof route.body === 'string' ? JSON.parse(route.body) : route.body),
      blob: async () => route.body,
    };
  };
  return { fetch, calls };
}

test('REST calls: schema, params with version, merge patches with the token, frame', async () => {
  const { RestApi } = await load('rest-api.js');
  const ep = endpoints({ href: 'http://h/', search: '' }, 'default');
  const schema = { type: 'object', properties: { shading: { type: 'string' } } };
  const { fetch, calls } = fakeFetch({
    [`GET ${ep.schema}`]: { status: 200, body: schema },
    [`GET ${ep.params}`]: { status: 200, body: { shading: 'vertex' }, headers: { 'X-Litstream-Version': 7 } },
    [`PATCH ${ep.params}`]: { status: 200, body: { shading: 'fragment' }, headers: { 'X-Litstream-Version': 8 } },
    [`GET ${ep.frame}`]: { status: 503, body: null },
  });
  let token = '';
  const api = new RestApi(ep, { token: () => token, fetch });
  assert.deepEqual(await api.schema(), schema);
  assert.deepEqual(await api.params(), { doc: { shading: 'vertex' }, version: 7 });
  assert.deepEqual(await api.patch({ shading: 'fragment' }), { outcome: 'applied', doc: { shading: 'fragment' }, version: 8 });
  const sent = calls.at(-1);
  assert.equal(sent.headers['Content-Type'], 'application/merge-patch+json');
  assert.equal(sent.headers.Authorization, undefined, 'no token: no header');
  assert.equal(sent.body, '{"shading":"fragment"}');
  token = 'abc';
  await api.patch({ shading: 'vertex' });
  assert.equal(calls.at(-1).headers.Authorization, 'Bearer abc');
  await assert.rejects(api.frame(), /HTTP 503/);

  const down = new RestApi(ep, { fetch: fakeFetch({ [`GET ${ep.schema}`]: { status: 200, body: { type: 'object' } } }).fetch });
  await assert.rejects(down.schema(), /not a schema/);
  assert.equal(await down.params(), null, 'unreachable: null');
  await assert.rejects(down.patch({}), TypeError, 'unreachable: throws');
});

test('REST calls: a refused patch names the error and path; the rate limit names the wait', async () => {
  const { RestApi } = await load('rest-api.js');
  const ep = endpoints({ href: 'http://h/', search: '' }, 'default');
  const answer = (route) => new RestApi(ep, { fetch: fakeFetch({ [`PATCH ${ep.params}`]: route }).fetch }).patch({});
  assert.deepEqual(await answer({ status: 422, body: { error: 'out of range', path: 'material.shininess' } }),
    { outcome: 'refused', error: 'out of range', path: 'material.shininess' });
  assert.deepEqual(await answer({ status: 500, body: 'not json {' }), { outcome: 'refused', error: 'HTTP 500', path: undefined });
  assert.deepEqual(await answer({ status: 429, body: {}, headers: { 'Retry-After': 3 } }), { outcome: 'rate-limited', retryAfterMs: 3000 });
  assert.deepEqual(await answer({ status: 429, body: {} }), { outcome: 'rate-limited', retryAfterMs: 1000 });
});

test('params store: takes documents, keeps a known version, tells its listeners', async () => {
  const { ParamsStore } = await load('params-store.js');
  const store = new ParamsStore();
  let told = 0;
  store.onChange(() => { told += 1; });
  assert.equal(store.set(null, 3), false);
  assert.equal(store.set('x', 3), false);
  assert.equal(told, 0);
  assert.equal(store.params, null);
  assert.ok(Number.isNaN(store.version));
  store.set({ a: 1 }, 4);
  store.set({ a: 2 }, NaN);
  assert.deepEqual([store.params, store.version, told], [{ a: 2 }, 4, 2]);
});

/** A ServerLink with a fake socket, REST calls, views and handlers, all recorded. */
async function fakeLink({ supported = true, http = true } = {}) {
  const { ServerLink } = await load('server-link.js');
  const { ParamsStore } = await load('params-store.js');
  const log = [];
  const socket = new EventTarget();
  Object.assign(socket, {
    supported,
    state: 'idle',
    sent: [],
    start() { log.push('socket.start'); },
    send(message) { if (this.state !== 'open') return false; this.sent.push(message); return true; },
    retryNow() { log.push('socket.retryNow'); },
    emit(type, detail) {
      if (type === 'state') this.state = detail.state;
      this.dispatchEvent(Object.assign(new Event(type), { detail }));
    },
  });
  const api = {
    patches: [],
    answer: { outcome: 'applied', doc: { material: { shininess: 64 } }, version: 12 },
    async params() { return http ? { doc: { material: { shininess: 32 } }, version: 10 } : null; },
    async patch(patch) { this.patches.push(patch); return this.answer; },
  };
  const view = {
    shown: true, pushed: [], resets: 0, last: { blob: 'jpeg', meta: { version: 9 } },
    push(blob, meta) { this.pushed.push({ blob, meta }); }, reset() { this.resets += 1; }, show(on) { this.shown = on; },
  };
  const mjpeg = {
    running: false, handlers: null,
    start(handlers) { this.running = true; this.handlers = handlers; }, stop() { this.running = false; },
  };
  const store = new ParamsStore();
  const statuses = [];
  const errors = [];
  const acks = [];
  const link = new ServerLink({
    connection: socket, api, store, token: () => 'tok', view, mjpeg,
    onStatus: (conn) => statuses.push(conn),
    onOpen: () => log.push('open'),
    onError: (message, path) => errors.push([message, path]),
    onAcknowledged: (version) => acks.push(version),
    senderOptions: { schedule: (fn) => fn() },
  });
  const settle = () => new Promise((resolve) => setTimeout(resolve, 0));
  return { link, socket, api, view, mjpeg, store, statuses, errors, acks, log, settle };
}

test('server link: over the WebSocket, auth goes first, then patches; broadcasts answer them', async () => {
  const f = await fakeLink();
  f.link.start();
  assert.deepEqual(f.statuses, ['connecting']);
  f.link.edit({ material: { shininess: 50 } });
  assert.equal(f.socket.sent.length, 0, 'not connected: the edit waits');
  f.socket.emit('state', { state: 'open' });
  assert.deepEqual(f.socket.sent, [{ type: 'auth', token: 'tok' }, { type: 'params', patch: { material: { shininess: 50 } } }]);
  assert.equal(f.statuses.at(-1), 'live');
  assert.ok(f.link.live);
  assert.equal(f.view.resets, 1, 'a new connection forgets the waiting frame');
  f.socket.emit('message', { type: 'params', version: 11, params: { material: { shininess: 50 } } });
  assert.deepEqual([f.store.params, f.store.version, f.acks], [{ material: { shininess: 50 } }, 11, [11]]);
  f.socket.emit('frame', { blob: 'b', meta: { seq: 1 } });
  assert.deepEqual(f.view.pushed, [{ blob: 'b', meta: { seq: 1 } }]);
  assert.deepEqual(f.link.latestFrame(), { blob: 'jpeg', version: 9 });
  f.socket.emit('message', { type: 'error', retry_after_ms: 100 });
  assert.deepEqual(f.errors, [], 'the rate limit is not shown as an error');
  f.socket.emit('message', { type: 'error', error: 'out of range', path: 'material.shininess' });
  assert.deepEqual(f.errors, [['out of range', 'material.shininess']]);
  // Dropped after being live: "reconnecting", never MJPEG.
  f.socket.emit('state', { state: 'waiting', retryAt: 0, failedOpens: 5, everOpened: true });
  f.socket.emit('state', { state: 'connecting' });
  await f.settle();
  assert.deepEqual(f.statuses.slice(-2), ['waiting', 'reconnecting']);
  assert.equal(f.mjpeg.running, false);
});

test('server link: WebSockets that never open while HTTP answers fall back to MJPEG and REST', async () => {
  const f = await fakeLink();
  f.link.start();
  f.socket.emit('state', { state: 'waiting', retryAt: 0, failedOpens: 1, everOpened: false });
  await f.settle();
  assert.equal(f.mjpeg.running, false, 'one failed open is not enough');
  f.socket.emit('state', { state: 'waiting', retryAt: 0, failedOpens: 2, everOpened: false });
  await f.settle();
  assert.ok(f.mjpeg.running, 'the MJPEG stream shows');
  assert.equal(f.view.shown, false, 'in place of the WebSocket view');
  assert.equal(f.statuses.at(-1), 'mjpeg');
  assert.equal(f.link.live, false);
  assert.deepEqual(f.store.params, { material: { shininess: 32 } }, 'params read over REST');
  assert.equal(f.link.latestFrame().blob, null, 'snapshots fetch the server frame');
  f.link.edit({ material: { shininess: 64 } });
  await f.settle();
  assert.deepEqual(f.api.patches, [{ material: { shininess: 64 } }], 'the patch goes over REST');
  assert.deepEqual([f.store.params, f.store.version, f.acks], [{ material: { shininess: 64 } }, 12, [12]]);
  f.mjpeg.handlers.failed();
  assert.equal(f.statuses.at(-1), 'offline');
  // The socket gets through after all: back to it.
  f.socket.emit('state', { state: 'open' });
  assert.equal(f.mjpeg.running, false);
  assert.equal(f.view.shown, true);
  assert.equal(f.link.mode, 'ws');
});

test('server link: without WebSockets it starts on MJPEG; polled params never overwrite a broadcast', async () => {
  const none = await fakeLink({ supported: false });
  none.link.start();
  await none.settle();
  assert.ok(none.mjpeg.running);
  assert.ok(!none.log.includes('socket.start'));
  none.socket.emit('state', { state: 'open' });  // ends the poll timer

  const f = await fakeLink({ http: false });
  f.link.start();
  f.socket.emit('state', { state: 'waiting', retryAt: 0, failedOpens: 3, everOpened: false });
  await f.settle();
  assert.equal(f.mjpeg.running, false, 'HTTP does not answer either: keep retrying the socket');
  const g = await fakeLink();
  g.store.set({ material: { shininess: 99 } }, 20);
  assert.equal(await g.link.fetchParams(), true);
  assert.deepEqual(g.store.params, { material: { shininess: 99 } }, 'on the WebSocket, a poll does not replace params');
});

test('status texts, keys and snapshot names', async () => {
  const { pillKey, overlayKey, secondsUntil } = await load('stream-status.js');
  assert.equal(pillKey('waiting'), 'state.retry');
  assert.equal(pillKey('mjpeg'), 'state.mjpeg');
  assert.equal(pillKey('nonsense'), 'state.connecting');
  assert.equal(overlayKey('live', false), 'view.waiting');
  assert.equal(overlayKey('live', true), null);
  assert.equal(overlayKey('mjpeg', true), null);
  assert.equal(overlayKey('reconnecting', true), 'state.reconnecting');
  assert.equal(overlayKey('waiting', false), 'state.reconnecting');
  assert.equal(overlayKey('offline', true), 'state.offline');
  assert.equal(secondsUntil(10_500, 10_000), 1);
  assert.equal(secondsUntil(12_001, 10_000), 3);
  assert.equal(secondsUntil(0, 10_000), 1, 'never 0 s');

  const { shortcutFor } = await load('shortcuts.js');
  const free = { typing: false, onView: false };
  assert.equal(shortcutFor({ key: 'F' }, free), 'fullscreen');
  assert.equal(shortcutFor({ key: 's' }, free), 'snapshot');
  assert.equal(shortcutFor({ key: ' ' }, free), null, 'Space off the view keeps its usual meaning');
  assert.equal(shortcutFor({ key: ' ' }, { typing: false, onView: true }), 'play');
  assert.equal(shortcutFor({ key: 's', ctrlKey: true }, free), null);
  assert.equal(shortcutFor({ key: 'f' }, { typing: true, onView: true }), null);
  assert.equal(shortcutFor({ key: 'f', defaultPrevented: true }, free), null);

  const { snapshotName } = await load('snapshot.js');
  const at = new Date('2024-05-06T07:08:09.123Z');
  assert.equal(snapshotName('default', at, 42), 'litstream-default-20240506-070809-v42.jpg');
  assert.equal(snapshotName('lab-2', at, undefined), 'litstream-lab-2-20240506-070809.jpg');
});

test('teacher link: a second sign-in replaces the class WebSocket, never adds one', async () => {
  const { TeacherLink } = await load('teacher/teacher-link.js');
  const sockets = [];
  class Socket {
    constructor(url) { this.url = url; this.sent = []; this.closed = false; sockets.push(this); }
    send(text) { this.sent.push(JSON.parse(text)); }
    close() { this.closed = true; }
  }
  const listings = [];
  let token = 'first';
  const link = new TeacherLink('ws://h/api/class/ws', {
    token: () => token, onAuth: () => {}, onRooms: (l) => listings.push(l), onTile: () => {}, onState: () => {},
    WebSocketImpl: Socket,
  });
  link.start();
  sockets[0].onopen();
  token = 'second';
  link.start();
  assert.equal(sockets.length, 2);
  assert.equal(sockets[0].closed, true, 'the first socket is closed');
  assert.equal(sockets[0].onmessage, null, 'and heard no more');
  sockets[1].onopen();
  assert.deepEqual(sockets[1].sent, [{ type: 'auth', token: 'second' }]);
  sockets[1].onmessage({ data: JSON.stringify({ type: 'rooms', rooms: [] }) });
  assert.equal(listings.length, 1);
  sockets[0].onclose();  // the old socket's close, late: no reconnect
  assert.equal(sockets.length, 2);
  link.stop();
});

test("teacher tile: the room's worst viewer, in ja and en", async () => {
  const { linkLine } = await load('teacher/link-line.js');
  assert.equal(linkLine(null, 'en'), null, 'no viewers: no line');
  assert.equal(linkLine({ viewers: 0, behind: 0, fps: 0, rtt_ms: null }, 'en'), null);
  const bad = { viewers: 2, behind: 1, fps: 6.2, rtt_ms: 180.4 };
  assert.deepEqual(linkLine(bad, 'en'), { text: '1 of 2 viewers at 6 fps, RTT 180 ms', behind: true });
  assert.deepEqual(linkLine(bad, 'ja'), { text: '視聴者 2 人中 1 人が遅れています (6 fps, RTT 180 ms)', behind: true });
  assert.equal(linkLine(bad, 'both').text, '視聴者 2 人中 1 人が遅れています (6 fps, RTT 180 ms) / 1 of 2 viewers at 6 fps, RTT 180 ms');
  assert.deepEqual(linkLine({ viewers: 3, behind: 0, fps: 29.7, rtt_ms: 0.42 }, 'en'),
    { text: 'every viewer keeps up: slowest 30 fps, RTT 0.4 ms', behind: false });
  assert.equal(linkLine({ viewers: 1, behind: 1, fps: 3, rtt_ms: null }, 'en').text, '1 of 1 viewers at 3 fps',
    'MJPEG (or no pong yet): no RTT');
});

test('teacher tile: the room’s own shader, then its failed try or the watchdog’s fallback', async () => {
  const { shaderLines } = await load('teacher/shader-line.js');
  const lecture = { lighting: 'lecture', deform: 'lecture', version: 1, fallback: null, refused: null };
  assert.deepEqual(shaderLines(lecture, 'en'), [], 'the lecture’s, nothing wrong: no line');
  assert.deepEqual(shaderLines(undefined, 'en'), [], 'an older server');
  assert.deepEqual(shaderLines({ ...lecture, lighting: 'room', deform: 'room', version: 4 }, 'en'),
    [{ text: 'own shader: lighting + deform · v4', failed: false }]);
  const refused = { at: '2026-12-20T08:31:07Z', seconds_ago: 12.4, error: 'lighting.glsl line 4: x' };
  assert.deepEqual(shaderLines({ ...lecture, deform: 'room', version: 2, refused }, 'en'), [
    { text: 'own shader: deform · v2', failed: false },
    { text: 'last try failed 12 s ago: lighting.glsl line 4: x', failed: true },
  ]);
  assert.deepEqual(shaderLines({ ...lecture, version: 3, fallback: 'too slow' }, 'ja'),
    [{ text: '講義のシェーダーに戻りました: too slow', failed: true }]);
});

test('tier badge: reduced only for live frames below full; small frames drawn at twice their size', async () => {
  const { isReduced, drawSize } = await load('tier-badge.js');
  assert.equal(isReduced({ tier: 'full', role: 'live' }), false);
  assert.equal(isReduced({ tier: 'small', role: 'live' }), true);
  assert.equal(isReduced({ tier: 'lighter' }), true, 'no role: a live frame');
  assert.equal(isReduced({ tier: 'lighter', role: 'interactive' }), false, 'a drag is lighter on purpose');
  assert.equal(isReduced({ tier: 'small', role: 'live' }, 'browser'), false);
  assert.equal(isReduced({}), false, 'an older server: no tier, full');
  assert.deepEqual(drawSize({ tier: 'small' }, 320, 240), { width: 640, height: 480 });
  assert.deepEqual(drawSize({ tier: 'lighter' }, 640, 480), { width: 640, height: 480 });
  assert.deepEqual(drawSize(null, 640, 480), { width: 640, height: 480 });
});
