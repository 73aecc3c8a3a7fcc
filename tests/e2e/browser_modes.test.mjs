// The Server / Browser / Compare switch against the real server: switching keeps the picture
// moving and the bytes per second fall while the page draws; a change from the page shows in
// the browser-drawn picture (latency measured on the page's own clock); the page's frame rate
// and draw time on SwiftShader; snapshot as PNG in browser mode; ?render=, keys and labels.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { decodePng, viewRgba } from './lib/pictures.mjs';
import { WEBGL_ARGS, connectionState, getJson, patchJson, until, viewPixels, withSession } from './lib/harness.mjs';

/** Records what the page's WebSocket receives: the server's "stats" and "view" messages. */
function recordSocket(page) {
  const seen = { stats: [], views: [] };
  page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    if (typeof payload !== 'string') return;
    const msg = JSON.parse(payload);
    if (msg.type === 'stats') seen.stats.push({ at: Date.now(), ...msg });
    if (msg.type === 'view') seen.views.push(msg);
  }));
  return seen;
}

/** From now on the page notes every picture drawn into #view: {t (page clock), seq, by}. */
function recordDraws(page) {
  return page.evaluate(() => {
    window.drawnLog = [];
    const view = document.querySelector('#view');
    new MutationObserver(() => {
      const d = view.dataset;
      window.drawnLog.push({ t: performance.now(), seq: Number(d.seq), version: Number(d.version), by: d.drawnBy });
    }).observe(view, { attributes: true, attributeFilter: ['data-frames'] });
  });
}

const drawnBy = (page) => page.evaluate(() => document.querySelector('#view').dataset.drawnBy);
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/** The first stats message at least `afterMs` after `since` (the server's per-viewer numbers then). */
function statsAfter(seen, since, afterMs) {
  return until(() => seen.stats.find((s) => s.at >= since + afterMs), `a stats message ${afterMs} ms after the switch`, afterMs + 5000);
}

test('server → browser → server: the picture keeps moving, bytes per second fall, nothing goes wrong', { timeout: 120000 }, async () => {
  let seen;
  await withSession(async ({ page }) => {
    await until(async () => (await connectionState(page)) === 'live', 'the page to be live');
    await until(async () => (await drawnBy(page)) === 'server', 'JPEG frames');
    await recordDraws(page);
    const t0 = Date.now();
    const onServer = await statsAfter(seen, t0, 2500);

    // To the browser, by keyboard: Tab reaches the switch's buttons, Enter presses one.
    await page.locator('#render-switch [data-render="browser"]').focus();
    await page.keyboard.press('Enter');
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the page');
    assert.equal(await page.getAttribute('#render-switch [data-render="browser"]', 'aria-pressed'), 'true');
    const t1 = Date.now();
    const inBrowser = await statsAfter(seen, t1, 2500);
    const shownBandwidth = await page.locator('#stat-bandwidth').textContent();

    // And back, with Space.
    await page.locator('#render-switch [data-render="server"]').focus();
    await page.keyboard.press('Space');
    await until(async () => (await drawnBy(page)) === 'server', 'JPEG frames again');
    await sleep(1500);

    const log = await page.evaluate(() => window.drawnLog);
    const phases = ['server', 'browser', 'server'];
    const runs = log.reduce((acc, d) => {
      if (!acc.length || acc.at(-1).by !== d.by) acc.push({ by: d.by, count: 0 });
      acc.at(-1).count += 1;
      return acc;
    }, []);
    console.log(`drawn: ${runs.map((r) => `${r.count} by ${r.by}`).join(', ')}`);
    assert.deepEqual(runs.map((r) => r.by), phases, 'server frames, then browser frames, then server frames');
    for (const r of runs) assert.ok(r.count >= 3, `the picture moves in each phase (${r.count} by ${r.by})`);
    let maxGap = 0;
    for (let i = 1; i < log.length; i++) {
      assert.ok(log[i].seq > log[i - 1].seq, `seq increases: ${log[i - 1].seq} then ${log[i].seq} (${log[i].by})`);
      maxGap = Math.max(maxGap, log[i].t - log[i - 1].t);
    }
    console.log(`longest time between two pictures across both switches: ${maxGap.toFixed(0)} ms`);
    assert.ok(maxGap < 1500, `the picture never stops: longest gap ${maxGap.toFixed(0)} ms`);
    console.log(`server's stats for this viewer: ${onServer.bytes_per_second} B/s at ${onServer.fps} fps with JPEG frames, ` +
      `${inBrowser.bytes_per_second} B/s at ${inBrowser.fps} fps with frame states (page shows ${shownBandwidth}); ` +
      `frames dropped ${seen.stats.at(-1).frames_dropped}`);
    // Per frame, so that a slow (sanitizer) server's lower JPEG frame rate does not blur it.
    const perFrame = (s) => s.bytes_per_second / Math.max(1, s.fps);
    console.log(`per frame: ${perFrame(onServer).toFixed(0)} B as JPEG, ${perFrame(inBrowser).toFixed(0)} B as a frame state`);
    assert.ok(perFrame(inBrowser) * 10 < perFrame(onServer), 'a frame state costs a fraction of a JPEG');
    assert.ok(inBrowser.bytes_per_second < onServer.bytes_per_second, 'the bytes per second fall');
    assert.ok(inBrowser.bytes_per_second > 0, 'frame states are counted');
    assert.ok(seen.views.some((v) => v.render === 'browser') && seen.views.at(-1).render === 'server', 'the server applied both switches');
    assert.equal(await page.locator('#render-status').isVisible(), false, 'no fallback message');
    assert.equal(await page.locator('#toast').isVisible(), false, 'no error');
  }, {
    browserArgs: WEBGL_ARGS,
    beforeLoad: (page) => { seen = recordSocket(page); },
  });
});

test('a change sent from the page shows in the browser-drawn picture; latency on the page clock', { timeout: 120000 }, async () => {
  await withSession(async ({ server, page }) => {
    await until(async () => (await connectionState(page)) === 'live', 'the page to be live');
    await patchJson(`${server.url}/api/params`, {
      animation: { playing: false }, light: { ambient: [0, 0, 0], diffuse: [0, 0, 0], specular: [0, 0, 0] },
    });
    await until(() => page.locator('[data-param="light.ambient"]').inputValue().then((v) => v === '#000000'), 'the dark params on the page');
    await until(() => page.evaluate(() => {
      const d = document.querySelector('#view').dataset;
      return d.drawnBy === 'browser' && Number(d.version) >= Number(document.querySelector('#stat-version').textContent);
    }), 'a browser frame of the dark params');
    const dark = await viewPixels(page);
    const latencies = [];
    let lit;
    for (const [i, hex] of ['#ffffff', '#404040', '#ffffff', '#404040', '#ffffff'].entries()) {
      // Change the ambient light with the page's own control, and wait (on the page) for the
      // first frame the page draws with the version that change made.
      const ms = await page.evaluate((value) => new Promise((resolve, reject) => {
        const view = document.querySelector('#view');
        const target = Number(document.querySelector('#stat-version').textContent) + 1;
        const input = document.querySelector('[data-param="light.ambient"]');
        const timer = setTimeout(() => reject(new Error(`no browser frame of version ${target}`)), 10000);
        const observer = new MutationObserver(() => {
          if (view.dataset.drawnBy !== 'browser' || Number(view.dataset.version) < target) return;
          observer.disconnect();
          clearTimeout(timer);
          resolve(performance.now() - start);
        });
        observer.observe(view, { attributes: true, attributeFilter: ['data-frames'] });
        const start = performance.now();
        input.value = value;
        input.dispatchEvent(new Event('input', { bubbles: true }));
      }), hex);
      latencies.push(ms);
      if (i === 0) lit = await viewPixels(page);
    }
    const shown = await page.locator('#stat-latency').textContent();
    const sorted = [...latencies].sort((a, b) => a - b);
    console.log(`change → first browser-drawn frame with it: ${latencies.map((l) => l.toFixed(0)).join(', ')} ms ` +
      `(median ${sorted[2].toFixed(0)} ms; the page's own figure: ${shown})`);
    assert.ok(lit.mean > dark.mean + 5, `the ambient light shows: mean ${dark.mean.toFixed(1)} → ${lit.mean.toFixed(1)}`);
    assert.ok(sorted[2] < 2000, 'a plausible latency');
    assert.match(shown, /^\d+ ms$/, 'the page measured it too');
    assert.deepEqual((await getJson(`${server.url}/api/params`)).light.ambient, [1, 1, 1], 'the last change reached the server');
  }, { path: '/?render=browser', browserArgs: WEBGL_ARGS });
});

test("the page's frame rate and draw time in headless Chromium (SwiftShader), animating at 640x480", { timeout: 90000 }, async () => {
  await withSession(async ({ server, page }) => {
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the page', 30000);
    await sleep(1000);  // past the first frames (shader and texture warm-up)
    const count = () => page.evaluate(() => Number(document.querySelector('#view').dataset.frames));
    const [n0, t0] = [await count(), Date.now()];
    await sleep(4000);
    const [n1, t1] = [await count(), Date.now()];
    const fps = ((n1 - n0) * 1000) / (t1 - t0);
    const shown = await page.evaluate(() => ({
      fps: document.querySelector('#stat-fps').textContent, draw: document.querySelector('#stat-draw').textContent,
    }));
    const params = await getJson(`${server.url}/api/params`);
    const { rooms } = await getJson(`${server.url}/api/rooms`);
    console.log(`page: ${fps.toFixed(1)} frames drawn a second (stream.fps ${params.stream.fps}, the room's ${rooms[0].fps}; ` +
      `the page shows ${shown.fps} fps), median draw time ${shown.draw} a frame (draw + copy into #view)`);
    assert.ok(fps > 2, `the page keeps drawing: ${fps.toFixed(1)} fps`);
    assert.match(shown.draw, /^\d+(\.\d+)? ms$/);
  }, { path: '/?render=browser', browserArgs: WEBGL_ARGS });
});

test('?room=lab1&render=compare: that room compared; labels in ja/en; snapshot (S) is the drawn frame as a PNG at the stream size', { timeout: 90000 }, async () => {
  await withSession(async ({ server, page }) => {
    await until(async () => (await connectionState(page)) === 'live', 'the page to be live');
    assert.equal(await page.evaluate(() => document.body.dataset.render), 'compare');
    assert.equal(await page.getAttribute('#render-switch [data-render="compare"]', 'aria-pressed'), 'true');
    await patchJson(`${server.url}/api/rooms/lab1/params`, { animation: { playing: false }, stream: { width: 800, height: 450 } });
    await until(() => page.evaluate(() => {
      const v = document.querySelector('#view');
      return v.dataset.drawnBy === 'browser' && v.width === 800 && v.height === 450;
    }), 'an 800x450 frame drawn by the page');
    // Compare fetched room lab1's frame.png: the same picture, so close.
    const compared = await until(() => page.evaluate(() => {
      const d = document.querySelector('#compare').dataset;
      return document.querySelector('#compare-server').width === 800 && d.psnr ? { psnr: Number(d.psnr), off: Number(d.offShare) } : null;
    }), 'the comparison of the 800x450 frame');
    console.log(`room lab1, 800x450: the page's Compare shows PSNR ${compared.psnr.toFixed(2)} dB, ${(100 * compared.off).toFixed(3)} % off`);
    assert.ok(compared.psnr >= 40 && compared.off <= 0.01, "the room's own server frame");

    await page.locator('[data-lang="en"]').click();
    assert.deepEqual(await page.locator('#render-switch button').allTextContents(), ['Server', 'Browser', 'Compare']);
    assert.equal(await page.getAttribute('#view', 'aria-label'), 'The scene, rendered in this browser');
    assert.match(await page.locator('#compare h2').textContent(), /Server and browser compared/);
    await page.locator('[data-lang="ja"]').click();
    assert.deepEqual(await page.locator('#render-switch button').allTextContents(), ['サーバー', 'ブラウザー', '比較']);

    await page.locator('#view').focus();
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: 15000 }), page.keyboard.press('s')]);
    assert.match(download.suggestedFilename(), /^litstream-lab1-.*\.png$/);
    const png = decodePng(await readFile(await download.path()));
    assert.deepEqual([png.width, png.height], [800, 450], 'at the stream size');
    const shown = await viewRgba(page);
    assert.ok(png.rgba.every((v, i) => v === shown.rgba[i]), 'the very pixels #view shows');
  }, { path: '/?room=lab1&render=compare', browserArgs: WEBGL_ARGS });
});
