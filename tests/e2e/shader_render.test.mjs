// A room's own shader drawn by the page (WebGL 2 on SwiftShader) equals the server's picture:
// each of the Shader panel's eight presets (shader-presets.js) PUT to the room (the server's
// checker, probe and cost check with their defaults take each one: 200), in both shading
// modes, #view as the page drew it against the lossless frame.png of the same t, compared from
// the raw pixels (lib/pictures.mjs) with the thresholds of e2e.browser_render, and a deform.glsl
// of the room's own. One server, one page, paused (a fixed t). Then: the side by side view shows the room's picture beside the
// lecture's (two different pictures, the lecture's equal to a lecture-shaded room's frame.png);
// a shader the server takes but this browser cannot compile sends the page back to server
// frames, saying so, and the next one that compiles brings it back; and a page opened on a
// room that has its own shader draws it from the first frame (GET …/shader at start), and
// its Compare view agrees.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { closeness, decodePng, viewRgba } from './lib/pictures.mjs';
import { WEBGL_ARGS, getJson, patchJson, patchVersion, until, withSession, scaled, waitForLive } from './lib/harness.mjs';

const { SHADER_PRESETS, shaderPreset } = await import(new URL('../../web_client/js/shader-presets.js', import.meta.url).href);

const MIN_WITHIN = 0.99;  // of the pixels within 3/255 in every channel (as e2e.browser_render)
const MIN_PSNR = 40;      // dB
const SIZE = { width: 640, height: 480 };

/** PUT …/shader with `body`; the answer's status and document. */
async function putShader(url, body) {
  const res = await fetch(`${url}/api/shader`, {
    method: 'PUT',
    headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify(body),
    signal: AbortSignal.timeout(scaled(30000)),
  });
  return { status: res.status, doc: await res.json() };
}

/** What #view shows: who drew it, the frame's seq, params version, time and shader version. */
function drawnFrame(page) {
  return page.evaluate(() => {
    const d = document.querySelector('#view').dataset;
    return { by: d.drawnBy, seq: Number(d.seq), version: Number(d.version), time: d.time, shader: Number(d.shaderVersion) };
  });
}

/** The first browser frame of params version >= `version` drawn with shader version `shader`. */
function browserFrame(page, version, shader) {
  return until(async () => {
    const f = await drawnFrame(page);
    return f.by === 'browser' && f.version >= version && f.shader === shader ? f : null;
  }, `a browser frame of params version ${version}, shader version ${shader}`, 60000);
}

/** frame.png of `room` ('' for default) at t = `time` (a string, exact): {version, rgba}. */
async function serverFrame(url, time, room = '') {
  const res = await fetch(`${url}/api/${room ? `rooms/${room}/` : ''}frame.png?t=${time}`, { signal: AbortSignal.timeout(scaled(20000)) });
  assert.equal(res.status, 200);
  const png = decodePng(new Uint8Array(await res.arrayBuffer()));
  assert.deepEqual([png.width, png.height], [SIZE.width, SIZE.height]);
  return { version: Number(res.headers.get('X-Litstream-Version')), rgba: png.rgba };
}

/** A canvas of the page as RGBA. */
async function canvasRgba(page, selector) {
  const base64 = await page.evaluate((sel) => {
    const c = document.querySelector(sel);
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let s = '';
    for (let i = 0; i < data.length; i += 0x8000) s += String.fromCharCode.apply(null, data.subarray(i, i + 0x8000));
    return btoa(s);
  }, selector);
  return new Uint8Array(Buffer.from(base64, 'base64'));
}

const figures = (c) => `${(100 * c.within).toFixed(3)} % within 3/255, PSNR ${c.psnr.toFixed(2)} dB, max diff ${c.maxDiff} at (${c.worst})`;

function assertAgrees(c, what) {
  assert.ok(c.within >= MIN_WITHIN, `${what}: ${(100 * c.within).toFixed(3)} % of pixels within 3/255 (at least ${100 * MIN_WITHIN} %)`);
  assert.ok(c.psnr >= MIN_PSNR, `${what}: PSNR ${c.psnr.toFixed(2)} dB (at least ${MIN_PSNR})`);
}

/** #view (browser-drawn, shader version `shader`) against frame.png at its t: the closeness. */
async function compareWithServer(page, url, version, shader) {
  const frame = await browserFrame(page, version, shader);
  const mine = await viewRgba(page);
  assert.deepEqual([mine.width, mine.height], [SIZE.width, SIZE.height], '#view at the stream size');
  const theirs = await serverFrame(url, frame.time);
  assert.equal(theirs.version, frame.version, 'frame.png with the same params');
  return { frame, mine: mine.rgba, theirs: theirs.rgba, ...closeness(mine.rgba, theirs.rgba, SIZE.width, SIZE.height) };
}

test('the eight presets drawn by the page equal frame.png, per vertex and per fragment; side by side; a shader this browser refuses', { timeout: scaled(300000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
    await patchVersion(server.url, { animation: { playing: false }, stream: SIZE, render: { samples: 0 } });
    await until(async () => (await drawnFrame(page)).by === 'browser', 'a frame drawn by the page', 30000);

    const results = [];
    const pictures = new Map();  // shading → the server's picture of each preset
    for (const preset of SHADER_PRESETS) {
      const put = await putShader(server.url, { lighting: preset.lighting });
      assert.equal(put.status, 200, `PUT ${preset.id}: ${JSON.stringify(put.doc)}`);
      assert.equal(put.doc.lighting.origin, 'room');
      for (const shading of ['vertex', 'fragment']) {
        const version = await patchVersion(server.url, { shading });
        const c = await compareWithServer(page, server.url, version, put.doc.version);
        const name = `${preset.id} ${shading}`;
        console.log(`${name.padEnd(24)} ${figures(c)}, t = ${Number(c.frame.time).toFixed(3)} s`);
        results.push({ name, ...c });
        if (!pictures.has(shading)) pictures.set(shading, []);
        pictures.get(shading).push({ name, rgba: c.theirs });
      }
    }
    const worst = results.reduce((w, r) => (r.within < w.within ? r : w));
    const lowest = results.reduce((w, r) => (r.psnr < w.psnr ? r : w));
    console.log(`over ${results.length} pictures: worst ${(100 * (1 - worst.within)).toFixed(3)} % of pixels off (${worst.name}), ` +
      `lowest PSNR ${lowest.psnr.toFixed(2)} dB (${lowest.name})`);
    for (const r of results) assertAgrees(r, r.name);
    // Each preset is a picture of its own (the server drew the PUT's text, not the last one),
    // but per-fragment, which is Phong's text: the same picture as Phong in the same mode.
    for (const list of pictures.values()) {
      for (let i = 0; i < list.length; i++) {
        for (let j = i + 1; j < list.length; j++) {
          const same = closeness(list[i].rgba, list[j].rgba, SIZE.width, SIZE.height, 0).within === 1;
          const twins = [list[i].name, list[j].name].every((n) => /^(phong|per-fragment) /.test(n));
          assert.equal(same, twins, `${list[i].name} and ${list[j].name}: ${twins ? 'the same' : 'different'} pictures`);
        }
      }
    }
    // And each shading mode one of its own, but for ambient only, which has no direction.
    pictures.get('vertex').forEach(({ name, rgba }, k) => {
      const same = closeness(rgba, pictures.get('fragment')[k].rgba, SIZE.width, SIZE.height, 0).within === 1;
      assert.equal(same, name.startsWith('ambient '), `${name} and its per-fragment picture`);
    });

    // A deform.glsl of the room's own too (the wave twice as high, on top of the rim light): the
    // page splices it where the server does.
    const lectureDeform = await (await fetch(`${server.url}/shaders/deform.glsl`)).text();
    const higher = lectureDeform.replace('float h = uDeform * weight.x * s;', 'float h = 2.0 * uDeform * weight.x * s;');
    assert.notEqual(higher, lectureDeform);
    const deformed = await putShader(server.url, { deform: higher });
    assert.equal(deformed.status, 200, JSON.stringify(deformed.doc));
    assert.deepEqual([deformed.doc.lighting.origin, deformed.doc.deform.origin], ['room', 'room']);
    const waves = await compareWithServer(page, server.url, await patchVersion(server.url, { shading: 'vertex' }), deformed.doc.version);
    console.log(`rim + a wave twice as high, per vertex: ${figures(waves)}`);
    assertAgrees(waves, 'the room\'s deform.glsl');
    assert.ok(closeness(waves.theirs, pictures.get('vertex').at(-1).rgba, SIZE.width, SIZE.height).within < 0.99, 'the wave moved the surface');
    assert.equal((await putShader(server.url, { deform: null })).status, 200);

    // Side by side: offered only now that the room has a shader of its own (toon, per vertex).
    const toon = await putShader(server.url, { lighting: shaderPreset('toon').lighting });
    assert.equal(toon.status, 200);
    const version = await patchVersion(server.url, { shading: 'vertex' });
    await until(() => page.locator('#render-switch [data-render="side"]').isVisible(), 'the side by side switch');
    await page.click('#render-switch [data-render="side"]');
    const side = await until(() => page.evaluate(([v]) => {
      const d = document.querySelector('#side').dataset;
      const state = document.querySelector('#view').dataset;
      return Number(d.shaderVersion) === v && d.seq === state.seq ? { seq: d.seq, time: d.time } : null;
    }, [toon.doc.version]), 'the side by side pictures of the toon shader');
    assert.equal(await page.locator('#side').isVisible(), true);
    const room = await canvasRgba(page, '#side-room');
    const lecture = await canvasRgba(page, '#side-lecture');
    const differ = closeness(room, lecture, SIZE.width, SIZE.height);
    console.log(`side by side, toon against the lecture's: ${figures(differ)}`);
    assert.ok(differ.within < 0.9, 'the two pictures differ');
    // The room's half is the server's toon frame; the lecture's half is the server's picture of a
    // room with the same params and the lecture's shader.
    const params = await getJson(`${server.url}/api/params`);
    await patchJson(`${server.url}/api/rooms/lecture/params`, params);
    const own = await serverFrame(server.url, side.time);
    assert.equal(own.version, version);
    const reference = await serverFrame(server.url, side.time, 'lecture');
    const roomSide = closeness(room, own.rgba, SIZE.width, SIZE.height);
    const lectureSide = closeness(lecture, reference.rgba, SIZE.width, SIZE.height);
    console.log(`side by side: the room's half against frame.png ${figures(roomSide)}; the lecture's against the lecture room's ${figures(lectureSide)}`);
    assertAgrees(roomSide, 'the room\'s half');
    assertAgrees(lectureSide, 'the lecture\'s half');
    const captions = await page.locator('#side figcaption').allTextContents();
    assert.match(captions[0], new RegExp(`${toon.doc.version}`), 'the room\'s caption names its version');

    // Back to the lecture's: the side by side switch goes and the page draws in the browser.
    const reset = await fetch(`${server.url}/api/shader`, { method: 'DELETE' });
    assert.equal(reset.status, 200);
    const lectureDoc = await reset.json();
    await until(() => page.locator('#render-switch [data-render="side"]').isHidden(), 'the side by side switch hidden');
    assert.equal(await page.evaluate(() => document.body.dataset.render), 'browser');
    const back = await compareWithServer(page, server.url, version, lectureDoc.version);
    assertAgrees(back, 'the lecture\'s shader again');

    // A shader the server takes but ANGLE refuses (WebGL reserves names that begin with webgl_):
    // server frames, the status says why; the next preset brings the browser back.
    const refused = await putShader(server.url, {
      lighting: shaderPreset('lambert').lighting.replace(/diffuseLightWeighting/g, 'webgl_diffuse'),
    });
    assert.equal(refused.status, 200, `the server takes webgl_ names: ${JSON.stringify(refused.doc)}`);
    await until(() => page.evaluate(() => document.querySelector('#render-status').dataset.reason === 'room-shader'), 'the room shader fallback');
    const status = await page.locator('#render-status').textContent();
    assert.match(status, /lighting\.glsl:\d+/, `the status names the file and line: ${status}`);
    assert.equal(await page.evaluate(() => document.body.dataset.render), 'server');
    await until(async () => (await drawnFrame(page)).by === 'server', 'server frames');
    const rim = await putShader(server.url, { lighting: shaderPreset('rim').lighting });
    assert.equal(rim.status, 200);
    const again = await compareWithServer(page, server.url, version, rim.doc.version);
    assertAgrees(again, 'rim after the refused shader');
    assert.equal(await page.evaluate(() => document.body.dataset.render), 'browser', 'the browser mode came back');
    assert.equal(await page.locator('#render-status').isHidden(), true);

    // A page opened on a room with its own shader draws it from its first browser frame.
    await page.goto(`${server.url}/?render=browser`);
    const first = await compareWithServer(page, server.url, version, rim.doc.version);
    console.log(`a page opened with the rim shader in place: ${figures(first)}`);
    assertAgrees(first, 'the first frame of a new page');
    // Compare works for a room's own shader too: the page's own figures, within the thresholds.
    await page.click('#render-switch [data-render="compare"]');
    const shown = await until(() => page.evaluate(() => {
      const d = document.querySelector('#compare').dataset;
      return d.count ? { psnr: Number(d.psnr), offShare: Number(d.offShare) } : null;
    }), 'the Compare figures of the rim shader');
    console.log(`Compare on the page: PSNR ${shown.psnr.toFixed(2)} dB, ${(100 * shown.offShare).toFixed(3)} % off`);
    assert.ok(shown.psnr >= MIN_PSNR && shown.offShare <= 1 - MIN_WITHIN, JSON.stringify(shown));
  }, { path: '/?render=browser', browserArgs: WEBGL_ARGS });
});
