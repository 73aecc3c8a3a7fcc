// The web client's DOM-free modules, in Node: colour conversion, sliders, merge patches, the
// patch coalescer, the numbers, the backoff, the room paths, the presets.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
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
  const loc = at('https://h/lit/?room=lab-2');
  assert.equal(roomFromLocation(loc), 'lab-2');
  const r = endpoints(loc, 'lab-2');
  assert.equal(r.params, 'https://h/lit/api/rooms/lab-2/params');
  assert.equal(r.websocket, 'wss://h/lit/api/rooms/lab-2/ws');
  assert.equal(r.frame, 'https://h/lit/api/rooms/lab-2/frame.jpg');
  assert.equal(r.schema, 'https://h/lit/api/schema');
  assert.equal(roomFromLocation(at('http://h/?room=../x')), 'default', 'odd names are refused');
  assert.equal(roomFromLocation(at('http://h/?room=Lab-3')), 'lab-3', 'case folded as the server wants');
});

test('the page loads nothing from another site', async () => {
  const root = fileURLToPath(new URL('../../../web_client/', import.meta.url));
  for (const file of ['index.html', 'style.css', 'js/main.js', 'js/controls.js', 'js/frame-view.js']) {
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
