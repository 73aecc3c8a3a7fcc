// The room's shader on the page, in Node: the store of GET …/shader and "shader" messages
// (room-shader.js, newest version wins), the server link feeding it, and the browser view's
// rule that a frame is never drawn with the programs of an older shader, with the renderer and
// its last programs kept when the room's new shader does not compile here.

import { test } from 'node:test';
import assert from 'node:assert/strict';

const web = new URL('../../../web_client/js/', import.meta.url);
const { RoomShader, withRoomFiles } = await import(new URL('room-shader.js', web).href);
const { BrowserView } = await import(new URL('browser-view.js', web).href);
const { RenderFailure } = await import(new URL('render/browser-renderer.js', web).href);

const doc = (version, lighting = `// v${version}\n`, origin = 'room') => ({
  lighting: { source: lighting, origin }, deform: { source: '// deform\n', origin: 'lecture' }, version,
});

test('RoomShader: the newest version wins; a malformed document is ignored; listeners hear changes only', () => {
  const shader = new RoomShader(() => Promise.reject(new Error('not asked')));
  const heard = [];
  shader.onChange((d) => heard.push(d.version));
  assert.ok(Number.isNaN(shader.version));
  assert.equal(shader.own, false);
  assert.equal(shader.set(doc(3)), true);
  assert.equal(shader.own, true);
  assert.equal(shader.set(doc(2)), false, 'an older document (a late GET) does not undo a message');
  assert.equal(shader.version, 3);
  assert.equal(shader.set(doc(3)), true, 'the same again: taken, not announced');
  assert.equal(shader.set({ ...doc(4), lighting: { origin: 'room' } }), false, 'no source');
  assert.equal(shader.set({ type: 'shader', version: 'x' }), false);
  assert.equal(shader.set(doc(5, '// lecture\n', 'lecture')), true);
  assert.equal(shader.own, false, 'back to the lecture\'s');
  assert.deepEqual(heard, [3, 5]);
  const sources = withRoomFiles({ 'scene.vert': 'v', 'lighting.glsl': 'old', 'deform.glsl': 'old' }, doc(6, 'new'));
  assert.deepEqual(sources, { 'scene.vert': 'v', 'lighting.glsl': 'new', 'deform.glsl': '// deform\n' });
});

test('RoomShader.ready(): one GET until a document comes; a refusal rejects and is asked again', async () => {
  let gets = 0;
  let answer = () => Promise.reject(new Error('HTTP 503'));
  const shader = new RoomShader(() => { gets += 1; return answer(); });
  await assert.rejects(shader.ready(), /503/);
  answer = () => Promise.resolve(doc(7));
  const [a, b] = await Promise.all([shader.ready(), shader.ready()]);
  assert.equal(a.version, 7);
  assert.equal(b, a);
  assert.equal(gets, 2, 'one GET for both');
  await shader.ready();
  assert.equal(gets, 2, 'none once it has one');
  answer = () => Promise.resolve({ error: 'nope' });
  await assert.rejects(new RoomShader(answer).ready(), /not a shader document/);
});

test('the server link puts "shader" messages in its RoomShader', async () => {
  const { ServerLink } = await import(new URL('server-link.js', web).href);
  const connection = new EventTarget();
  Object.assign(connection, { supported: true, state: 'open', send: () => true, start() {}, retryNow() {} });
  const link = new ServerLink({
    connection, api: { shader: () => Promise.resolve(doc(1)) }, store: { set() {}, params: null }, token: () => '',
    view: { push() {}, reset() {}, show() {}, last: {} }, mjpeg: { start() {}, stop() {} }, onStatus() {},
  });
  connection.dispatchEvent(Object.assign(new Event('message'), { detail: { type: 'shader', ...doc(4) } }));
  assert.equal(link.shader.version, 4);
  assert.equal(link.shader.doc.lighting.source, '// v4\n');
});

/** A renderer stand-in: useShader() as BrowserRenderer's (throws for sources marked "bad"). */
function fakeRenderer(version) {
  return {
    shaderVersion: version, canvas: {}, textureNames: [], drawn: [],
    useShader(d) {
      if (d.version === this.shaderVersion) return false;
      if (d.lighting.source.includes('bad')) throw new RenderFailure('room-shader', 'lighting.glsl:2: shader compile error');
      this.shaderVersion = d.version;
      return true;
    },
    draw(state) { this.drawn.push([state.seq, this.shaderVersion]); return true; },
  };
}

test('BrowserView: rebuilt to the newest shader before drawing; a shader that fails keeps the renderer and its programs', async () => {
  globalThis.requestAnimationFrame = undefined;
  const shader = new RoomShader(() => Promise.resolve(doc(1)));
  shader.set(doc(1));
  const renderer = fakeRenderer(1);
  const shown = [];
  const view = {
    canvas: { dataset: {} },
    isCurrent: () => true,
    showRendered: (canvas, state) => shown.push([state.seq, view.canvas.dataset.shaderVersion]),
  };
  const failures = [];
  const bv = new BrowserView({
    view, shader, paramsOf: () => ({}), create: async () => renderer,
    onFailure: (f) => failures.push(f.reason), onDrawn() {},
  });
  assert.equal(await bv.ready(), renderer);
  const state = (seq) => ({ json: { seq, version: 1, time: 0, width: 4, height: 4, texture: 't', projection: Array(16).fill(0), draws: [] } });
  const settle = () => new Promise((r) => setTimeout(r, 80));
  bv.push(state(1));
  await settle();
  assert.deepEqual(shown, [[1, '1']]);

  shader.set(doc(2, 'bad'));
  bv.push(state(2));
  await settle();
  assert.deepEqual(shown, [[1, '1']], 'not drawn with version 1\'s programs once version 2 is known');
  await assert.rejects(bv.ready(), (f) => f.reason === 'room-shader');
  assert.equal(bv.renderer, renderer, 'the renderer is kept');
  assert.equal(renderer.shaderVersion, 1, 'and its last programs');

  shader.set(doc(3, 'good'));
  assert.equal(await bv.ready(), renderer);
  assert.equal(renderer.shaderVersion, 3);
  bv.push(state(3));
  await settle();
  assert.deepEqual(shown.at(-1), [3, '3']);
  assert.deepEqual(failures, [], 'ready() rejects; the modes decide what to show');
});
