// "Save as a page" (GET /api/rooms/{room}/page.html): the file a student hands in. Saved from a
// room with its own shader (a toon lighting.glsl PUT here), written to a temporary file and
// opened from file:// in Chromium with every request that is not file:, data: or blob:
// aborted (and none made to the server): at a frozen t its picture equals the server's
// frame.png of the same t (>= 99 % of pixels within 3/255, PSNR >= 40 dB, from raw pixels in
// lib/pictures.mjs), and so does a per-fragment Blinn torus saved with ?t=; unfrozen it
// animates; a shader this browser cannot compile is said in the body. The frame states the
// page computes itself (render/scene-layout.js) are the server's, for every model. And the
// student page's button downloads it under the server's name.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { closeness, decodePng, viewRgba } from './lib/pictures.mjs';
import { WEBGL_ARGS, launchBrowser, patchJson, scaled, startServer, until, waitForLive } from './lib/harness.mjs';

const web = new URL('../../web_client/js/', import.meta.url);
const { Glb } = await import(new URL('render/glb.js', web).href);
const { frameStateAt, meshRadii } = await import(new URL('render/scene-layout.js', web).href);
const { stateFromJson } = await import(new URL('render/frame-state.js', web).href);

const MIN_WITHIN = 0.99;  // of the pixels within 3/255 in every channel (browser_render's figures)
const MIN_PSNR = 40;      // dB
const ROOM = 'report';

// Toon shading: the diffuse term quantised to three bands, a source of the test's own.
const TOON = `precision highp float;
uniform vec3 uLightPosition;
uniform vec3 uAmbientLightColor;
uniform vec3 uDiffuseLightColor;
uniform vec3 uAmbientReflection;
uniform vec3 uDiffuseReflection;

// toon: the diffuse light in three flat bands (save_page test)
vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {
  vec3 toLight = normalize(uLightPosition - positionEye);
  float band = floor(max(dot(normalEye, toLight), 0.0) * 3.0) / 3.0;
  return uAmbientLightColor * uAmbientReflection + uDiffuseLightColor * uDiffuseReflection * band;
}
`;

async function put(url, body) {
  const res = await fetch(url, { method: 'PUT', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body), signal: AbortSignal.timeout(scaled(30000)) });
  const text = await res.text();
  assert.equal(res.status, 200, `PUT ${url}: ${text}`);
  return JSON.parse(text);
}

/** The page's inlined data (the JSON in #litstream-page) and a copy of the file with it replaced. */
function pageData(html) {
  const m = /(<script type="application\/json" id="litstream-page">)([^<]*)(<\/script>)/.exec(html);
  assert.ok(m, 'page.html has its data script');
  return {
    data: JSON.parse(m[2]),
    withData: (data) => html.replace(m[0], () => m[1] + JSON.stringify(data).replace(/</g, '\\u003c') + m[3]),
  };
}

/**
 * Opens `file` (a path) in a fresh context where only file:, data: and blob: may load; returns
 * {page, blocked: every other URL asked for, close()}.
 */
async function openOffline(file, hash = '') {
  const browser = await launchBrowser({ args: WEBGL_ARGS });
  const blocked = [];
  await browser.context.route('**/*', (route) => {
    const url = route.request().url();
    if (/^(file|data|blob):/.test(url)) return route.continue();
    blocked.push(url);
    return route.abort();
  });
  await browser.context.setOffline(true);
  const page = await browser.newPage();
  await page.goto(pathToFileURL(file).href + hash);
  return { page, blocked, close: () => browser.close() };
}

const pageState = (page) => page.evaluate(() => ({
  state: document.body.dataset.state ?? '',
  drawn: Number(document.querySelector('#view').dataset.drawn ?? 0),
  time: Number(document.querySelector('#view').dataset.time),
  status: document.querySelector('#status').hidden ? '' : document.querySelector('#status').textContent,
}));

/** The page's canvas, held to the server's frame.png at `frameUrl` (the same t); its pixels. */
async function sameAsFrame(page, frameUrl, what) {
  const mine = await viewRgba(page);
  const png = await fetch(frameUrl, { signal: AbortSignal.timeout(scaled(30000)) });
  assert.equal(png.status, 200);
  const theirs = decodePng(new Uint8Array(await png.arrayBuffer()));
  assert.deepEqual([mine.width, mine.height], [theirs.width, theirs.height], 'the canvas at the frame\'s size');
  const c = closeness(mine.rgba, theirs.rgba, theirs.width, theirs.height);
  console.log(`${what}: saved page vs ${new URL(frameUrl).pathname}${new URL(frameUrl).search}: ${(100 * c.within).toFixed(3)} % within 3/255, ` +
    `PSNR ${c.psnr.toFixed(2)} dB, max diff ${c.maxDiff} at (${c.worst})`);
  assert.ok(c.within >= MIN_WITHIN, `${what}: ${(100 * c.within).toFixed(3)} % of pixels within 3/255 (at least ${100 * MIN_WITHIN} %)`);
  assert.ok(c.psnr >= MIN_PSNR, `${what}: PSNR ${c.psnr.toFixed(2)} dB (at least ${MIN_PSNR})`);
  return mine;
}

async function drawnOnce(page, what) {
  return until(async () => {
    const s = await pageState(page);
    if (s.state === 'failed') throw new Error(`the page says: ${s.status}`);
    return s.drawn > 0 ? s : null;
  }, what, 60000);
}

test('page.html from file:// with no network draws frame.png of the same t, and animates', { timeout: scaled(240000) }, async () => {
  const server = await startServer();
  const dir = mkdtempSync(join(tmpdir(), 'litstream-page-'));
  const room = `${server.url}/api/rooms/${ROOM}`;
  try {
    await patchJson(`${room}/params`, { stream: { width: 640, height: 480 } });
    const shader = await put(`${room}/shader`, { lighting: TOON });
    assert.equal(shader.lighting.origin, 'room');

    const res = await fetch(`${room}/page.html`, { signal: AbortSignal.timeout(scaled(30000)) });
    assert.equal(res.status, 200);
    assert.match(res.headers.get('content-disposition'), new RegExp(`attachment; filename="litstream-${ROOM}-v${shader.version}\\.html"`));
    const html = await res.text();
    console.log(`page.html: ${(Buffer.byteLength(html) / 1e6).toFixed(2)} MB`);
    const { data, withData } = pageData(html);
    assert.equal(data.shader.lighting.source, TOON, 'the room\'s own shader, as PUT');
    const file = join(dir, `litstream-${ROOM}.html`);
    writeFileSync(file, html);

    // Frozen: #t= in the address. The server's picture of the same room at the same t.
    const T = 2.75;
    const frozen = await openOffline(file, `#t=${T}`);
    try {
      const drawn = await drawnOnce(frozen.page, 'the saved page to draw');
      assert.equal(drawn.time, T, 'drawn at the frozen t');
      const mine = await sameAsFrame(frozen.page, `${room}/frame.png?t=${T}`, 'the spiral, per vertex');
      // The toon shader drew it, not the lecture's: the lecture's picture is another one.
      const lecture = decodePng(new Uint8Array(await (await fetch(`${server.url}/api/frame.png?t=${T}`)).arrayBuffer()));
      assert.ok(closeness(mine.rgba, lecture.rgba, lecture.width, lecture.height).within < 0.9, 'unlike the lecture\'s shader');
      const caption = await frozen.page.locator('#caption').textContent();
      assert.match(caption, new RegExp(`${ROOM}.*own.*version ${shader.version}`), caption);
      assert.deepEqual(frozen.blocked, [], 'no request left the file');
      assert.deepEqual(frozen.page.errors, [], 'no uncaught error');
    } finally {
      await frozen.close();
    }

    // Not frozen: the time moves on and so does the picture.
    const live = await openOffline(file);
    try {
      const first = await drawnOnce(live.page, 'the saved page to draw');
      const a = await viewRgba(live.page);
      const later = await until(async () => {
        const s = await pageState(live.page);
        return s.drawn > first.drawn + 5 && s.time > first.time + 0.3 ? s : null;
      }, 'the animation to go on', 30000);
      const b = await viewRgba(live.page);
      assert.ok(closeness(a.rgba, b.rgba, a.width, a.height, 0).within < 0.999, `the picture moved from t = ${first.time} to ${later.time}`);
      assert.deepEqual(live.blocked, [], 'no request left the file');
      assert.deepEqual(live.page.errors, [], 'no uncaught error');
    } finally {
      await live.close();
    }

    // A shader this browser cannot compile (the server would refuse it, so the file is edited):
    // the body says so, with the compiler's words.
    const broken = structuredClone(data);
    broken.shader.lighting.source = TOON.replace('float band', 'float band = missingName;\n  float band2');
    const brokenFile = join(dir, 'broken.html');
    writeFileSync(brokenFile, withData(broken));
    const bad = await openOffline(brokenFile, `#t=${T}`);
    try {
      await until(async () => (await pageState(bad.page)).state === 'failed', 'the failure to show', 60000);
      const status = bad.page.locator('#status');
      assert.equal(await status.isVisible(), true, 'visible in the body');
      const said = await status.textContent();
      assert.match(said, /cannot draw/);
      assert.match(said, /lighting\.glsl:\d+/, 'the file and line the compiler names');
      assert.match(said, /missingName/);
    } finally {
      await bad.close();
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
    const status = await server.stop();
    assert.equal(status.code, 0, `the server exits 0 (got ${JSON.stringify(status)}); stderr:\n${server.log().slice(-3000)}`);
  }
});

test('page.html?t= of a per-fragment Blinn torus with its own shader stays at that t, as frame.png draws it', { timeout: scaled(120000) }, async () => {
  const server = await startServer();
  const dir = mkdtempSync(join(tmpdir(), 'litstream-page-'));
  const room = `${server.url}/api/rooms/${ROOM}`;
  try {
    await patchJson(`${room}/params`, { model: 'torus', shading: 'fragment', material: { specular_model: 'blinn' }, texture: 'seigaiha' });
    await put(`${room}/shader`, { lighting: TOON });
    const T = 1.25;
    const res = await fetch(`${room}/page.html?t=${T}`, { signal: AbortSignal.timeout(scaled(30000)) });
    assert.equal(res.status, 200);
    const file = join(dir, 'still.html');
    writeFileSync(file, await res.text());
    const still = await openOffline(file);
    try {
      const first = await drawnOnce(still.page, 'the saved page to draw');
      assert.equal(first.time, T, 'frozen by the request\'s ?t=');
      await sameAsFrame(still.page, `${room}/frame.png?t=${T}`, 'the torus, per fragment, Blinn, a JPEG texture');
      assert.deepEqual(still.blocked, [], 'no request left the file');
      assert.deepEqual(still.page.errors, [], 'no uncaught error');
    } finally {
      await still.close();
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
    const status = await server.stop();
    assert.equal(status.code, 0, `the server exits 0 (got ${JSON.stringify(status)}); stderr:\n${server.log().slice(-3000)}`);
  }
});

test('the student page\'s "Save as a page" downloads litstream-ROOM-vN.html', { timeout: scaled(120000) }, async () => {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.goto(`${server.url}/?room=${ROOM}`);
    await waitForLive(page);
    const link = page.locator('#btn-save-page');
    assert.equal(await link.getAttribute('href'), `${server.url}/api/rooms/${ROOM}/page.html`);
    assert.match(await link.textContent(), /ページとして保存/);
    const [download] = await Promise.all([page.waitForEvent('download'), link.click()]);
    assert.equal(download.suggestedFilename(), `litstream-${ROOM}-v1.html`);
    const saved = await download.path();
    assert.ok(saved, 'the download finished');
    assert.deepEqual(page.errors, [], 'no uncaught error');
  } finally {
    await browser.close();
    await server.stop();
  }
});

test('scene-layout.js computes the server\'s frame state: every model, its draws and matrices', { timeout: scaled(120000) }, async () => {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.goto(`${server.url}/healthz`);  // a page of the server's origin, for its WebSocket
    const radii = meshRadii(new Glb(await (await fetch(`${server.url}/api/scene.glb?t=0`)).arrayBuffer()));
    for (const [model, patch] of [['sphere', {}], ['cube', { camera: { azimuth: 30 } }], ['torus', { animation: { speed: 2.5 } }],
      ['spiral', { animation: { deform: 0.4 } }], ['spiral', { camera: { distance: 2.5, fov: 70 } }]]) {
      const params = await patchJson(`${server.url}/api/params`, { ...patch, model, animation: { playing: false, ...patch.animation } });
      const text = await page.evaluate((limitMs) => new Promise((resolve, reject) => {
        const ws = new WebSocket(new URL('/ws', location.href).href.replace(/^http/, 'ws'));
        const timer = setTimeout(() => reject(new Error('no JSON frame state')), limitMs);
        let applied = false;
        ws.onopen = () => ws.send(JSON.stringify({ type: 'view', render: 'browser', format: 'json' }));
        ws.onmessage = ({ data }) => {
          if (typeof data !== 'string') return;
          const msg = JSON.parse(data);
          if (msg.type === 'view') applied = true;
          if (!applied || msg.type !== 'state') return;
          clearTimeout(timer);
          ws.close();
          resolve(data);
        };
      }), scaled(15000));
      const theirs = stateFromJson(JSON.parse(text));
      const mine = frameStateAt(params, theirs.time, radii);
      const what = `${model} ${JSON.stringify(patch)} at t = ${theirs.time}`;
      const near = (a, b, tol, name) => Array.from(a).forEach((v, i) => assert.ok(Math.abs(v - b[i]) <= tol, `${what}: ${name}[${i}] ${v} vs ${b[i]}`));
      for (const key of ['width', 'height', 'texture']) assert.equal(mine[key], theirs[key], `${what}: ${key}`);
      near([mine.phase, mine.deform], [theirs.phase, theirs.deform], 1e-6, 'phase, deform');
      near(mine.projection, theirs.projection, 1e-6, 'projection');
      near(mine.background, theirs.background, 1e-6, 'background');
      near(mine.markerColour, theirs.markerColour, 1e-6, 'marker colour');
      assert.deepEqual(mine.draws.map((d) => `${d.mesh}/${d.program}`), theirs.draws.map((d) => `${d.mesh}/${d.program}`), `${what}: the same draws in the same order`);
      mine.draws.forEach((d, k) => near(d.mv, theirs.draws[k].mv, 1e-4, `draws[${k}].mv`));
      console.log(`${what}: ${mine.draws.length} draws, the server's`);
    }
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});
