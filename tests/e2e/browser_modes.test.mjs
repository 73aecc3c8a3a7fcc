// The Server / Browser / Compare switch against the real server: switching keeps the picture
// moving and the bytes per second fall while the page draws; a change from the page shows in
// the browser-drawn picture (latency measured on the page's own clock); the page's frame rate
// and draw time on SwiftShader; scene.glb, shaders and textures loaded once (a reload
// revalidates scene.glb and the texture); snapshot as PNG in browser mode (button and S);
// ?render=, keys and labels.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { decodePng, viewRgba } from './lib/pictures.mjs';
import { WEBGL_ARGS, framesDrawn, getJson, knownVersion, patchJson, scaled, until, viewPixels, waitForCurrentFrame, withSession, waitForLive } from './lib/harness.mjs';

/**
 * Records what the page's WebSocket receives, in order: the server's "stats" and "view"
 * messages, and the seq of each frame state (binary, "LSF1": seq is the f64 at offset 8) in
 * `arrivals` beside the stats; and how many sockets the page opened and closed.
 */
function recordSocket(page) {
  const seen = { stats: [], views: [], arrivals: [], sockets: 0, closed: 0 };
  page.on('websocket', (ws) => {
    seen.sockets += 1;
    ws.on('close', () => { seen.closed += 1; });
    ws.on('framereceived', ({ payload }) => {
      if (typeof payload !== 'string') {
        if (payload.toString('latin1', 0, 4) === 'LSF1') seen.arrivals.push({ state: payload.readDoubleLE(8) });
        return;
      }
      const msg = JSON.parse(payload);
      if (msg.type === 'stats') {
        seen.stats.push({ at: Date.now(), ...msg });
        seen.arrivals.push({ stats: msg });
      }
      if (msg.type === 'view') seen.views.push(msg);
    });
  });
  return seen;
}

/**
 * The page's own numbers, read in one go (they are redrawn together): bytes per second
 * (#stat-bandwidth "1.9 Mbit/s", its title "237 kB/s") and bytes per frame (#stat-frame
 * "33.8 kB"), in bytes.
 */
async function shownBytes(page) {
  const shown = await page.evaluate(() => {
    const bandwidth = document.querySelector('#stat-bandwidth');
    return { text: bandwidth.textContent, perSecond: bandwidth.title, perFrame: document.querySelector('#stat-frame').textContent };
  });
  const bytes = (label, s) => {
    const m = /^(\d+(?:\.\d+)?) (B|kB|MB)$/.exec(s);
    assert.ok(m, `the page shows ${label}: "${s}"`);
    return Number(m[1]) * { B: 1, kB: 1e3, MB: 1e6 }[m[2]];
  };
  return { text: shown.text, bytesPerSecond: bytes('bytes per second', shown.perSecond.replace(/\/s$/, '')), bytesPerFrame: bytes('bytes per frame', shown.perFrame) };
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

test('server → browser → server: the picture keeps moving, bytes per second fall, nothing goes wrong', { timeout: scaled(120000) }, async () => {
  let seen;
  await withSession(async ({ page }) => {
    await waitForLive(page, 'the page to be live');
    await until(async () => (await drawnBy(page)) === 'server', 'JPEG frames');
    await recordDraws(page);
    const t0 = Date.now();
    const onServer = await statsAfter(seen, t0, 2500);
    const pageOnServer = await shownBytes(page);

    // To the browser, by keyboard: Tab reaches the switch's buttons, Enter presses one.
    await page.locator('#render-switch [data-render="browser"]').focus();
    await page.keyboard.press('Enter');
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the page');
    assert.equal(await page.getAttribute('#render-switch [data-render="browser"]', 'aria-pressed'), 'true');
    const t1 = Date.now();
    // The page's 2-second window then holds browser frames only.
    const inBrowser = await statsAfter(seen, t1, 2500);
    const pageInBrowser = await shownBytes(page);

    // And back, with Space.
    await page.locator('#render-switch [data-render="server"]').focus();
    await page.keyboard.press('Space');
    await until(async () => (await drawnBy(page)) === 'server', 'JPEG frames again');
    await sleep(1500);
    await until(() => seen.arrivals.slice(seen.arrivals.findLastIndex((a) => a.state !== undefined) + 1).filter((a) => a.stats).length >= 2,
      'two stats messages after the last frame state', 5000);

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
    const gaps = [];
    for (let i = 1; i < log.length; i++) {
      assert.ok(log[i].seq > log[i - 1].seq, `seq increases: ${log[i - 1].seq} then ${log[i].seq} (${log[i].by})`);
      gaps.push(log[i].t - log[i - 1].t);
    }
    // The longest gap against the run's own pace: a loaded machine (or a sanitizer build) draws
    // less often and takes longer to build the page's renderer, a picture that stopped at a
    // switch would stand still for good.
    const maxGap = Math.max(...gaps);
    const medianGap = [...gaps].sort((a, b) => a - b)[Math.floor(gaps.length / 2)];
    const gapLimit = Math.max(scaled(1500), 8 * medianGap);
    console.log(`longest time between two pictures across both switches: ${maxGap.toFixed(0)} ms ` +
      `(median ${medianGap.toFixed(0)} ms; limit ${gapLimit.toFixed(0)} ms)`);
    assert.ok(maxGap < gapLimit, `the picture never stops: longest gap ${maxGap.toFixed(0)} ms, ` +
      `median ${medianGap.toFixed(0)} ms (at most ${gapLimit.toFixed(0)} ms)`);
    console.log(`server's stats for this viewer: ${onServer.bytes_per_second} B/s at ${onServer.fps} fps with JPEG frames, ` +
      `${inBrowser.bytes_per_second} B/s at ${inBrowser.fps} fps with frame states`);
    const fall = pageOnServer.bytesPerSecond / Math.max(1, pageInBrowser.bytesPerSecond);
    const fallPerFrame = pageOnServer.bytesPerFrame / pageInBrowser.bytesPerFrame;
    console.log(`the page's bandwidth figure: ${pageOnServer.text} (${pageOnServer.bytesPerSecond} B/s, ${pageOnServer.bytesPerFrame} B a frame) ` +
      `with JPEG frames, ${pageInBrowser.text} (${pageInBrowser.bytesPerSecond} B/s, ${pageInBrowser.bytesPerFrame} B a frame) drawing itself: ` +
      `${fall.toFixed(1)} times less a second, ${fallPerFrame.toFixed(1)} times less a frame`);
    assert.ok(pageInBrowser.bytesPerSecond > 0, 'the page counts the frame states it draws');
    // At the same frame rate the fall is some 37 times (33 kB against 900 B). The two phases'
    // rates are the machine's: loaded, JPEG frames come far less often than frame states (at a
    // load average of 18: 3.6 fps against 15), so a second's figure falls by less; per frame
    // it is the bytes alone.
    assert.ok(fall > 1, `the page's bytes per second fall: ${pageOnServer.text} → ${pageInBrowser.text}`);
    assert.ok(fallPerFrame >= 20, `and its bytes per frame by 20 times or more: ${fallPerFrame.toFixed(1)}`);
    // "Drops nothing". frames_dropped counts, since the viewer connected, the frames or frame
    // states the server replaced with a newer one because this viewer's socket was still busy
    // (latest-frame-wins, by design): a page busy decoding or building its renderer, or a loaded
    // machine, makes some (on this 2-core machine under load, a few in browser mode too), so it
    // need not stay at 0. What must hold: the switches keep the one connection, and every frame
    // state the page did not get is one of those counted; none vanishes on the way.
    assert.equal(seen.sockets, 1, 'one WebSocket throughout: the switches do not reconnect');
    assert.equal(seen.closed, 0, 'and it stays open');
    for (let i = 1; i < seen.stats.length; i++)
      assert.ok(seen.stats[i].frames_sent >= seen.stats[i - 1].frames_sent, 'the same viewer all along: frames_sent never starts again');
    const firstState = seen.arrivals.findIndex((a) => a.state !== undefined);
    const lastState = seen.arrivals.findLastIndex((a) => a.state !== undefined);
    const states = seen.arrivals.slice(firstState, lastState + 1).filter((a) => a.state !== undefined).map((a) => a.state);
    let missed = 0;
    for (let i = 1; i < states.length; i++) {
      assert.ok(states[i] > states[i - 1], `frame states in order: ${states[i - 1]} then ${states[i]}`);
      missed += states[i] - states[i - 1] - 1;
    }
    // Counted from the last stats before the first state to the second after the last one
    // (made after every replacement among them; a stats message may wait behind a state).
    const before = seen.arrivals.slice(0, firstState).findLast((a) => a.stats)?.stats ?? { frames_dropped: 0 };
    const after = seen.arrivals.slice(lastState + 1).filter((a) => a.stats)[1]?.stats;
    assert.ok(after, 'two stats messages after the browser phase');
    const counted = after.frames_dropped - before.frames_dropped;
    console.log(`frames dropped for this viewer: ${seen.stats.at(-1).frames_dropped} in all; in browser mode the page got ` +
      `${states.length} frame states (seq ${states[0]}…${states.at(-1)}), missed ${missed}, the server counted ${counted} around them`);
    assert.ok(states.length >= 10, 'frame states kept coming in browser mode');
    assert.ok(missed <= counted, `every frame state the page missed was counted as replaced: missed ${missed}, counted ${counted}`);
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

test('a change sent from the page shows in the browser-drawn picture; latency on the page clock', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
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
      const ms = await page.evaluate(({ value, limitMs }) => new Promise((resolve, reject) => {
        const view = document.querySelector('#view');
        const target = Number(document.querySelector('#stat-version').textContent) + 1;
        const input = document.querySelector('[data-param="light.ambient"]');
        const timer = setTimeout(() => reject(new Error(`no browser frame of version ${target}`)), limitMs);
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
      }), { value: hex, limitMs: scaled(10000) });
      latencies.push(ms);
      if (i === 0) lit = await viewPixels(page);
    }
    const shown = await page.locator('#stat-latency').textContent();
    const sorted = [...latencies].sort((a, b) => a - b);
    console.log(`change → first browser-drawn frame with it: ${latencies.map((l) => l.toFixed(0)).join(', ')} ms ` +
      `(median ${sorted[2].toFixed(0)} ms; the page's own figure: ${shown})`);
    assert.ok(lit.mean > dark.mean + 5, `the ambient light shows: mean ${dark.mean.toFixed(1)} → ${lit.mean.toFixed(1)}`);
    assert.ok(sorted[2] < scaled(2000), `a plausible latency: median ${sorted[2].toFixed(0)} ms (at most ${scaled(2000)})`);
    assert.match(shown, /^\d+ ms$/, 'the page measured it too');
    assert.deepEqual((await getJson(`${server.url}/api/params`)).light.ambient, [1, 1, 1], 'the last change reached the server');
  }, { path: '/?render=browser', browserArgs: WEBGL_ARGS });
});

test('browser mode: scene.glb, the shaders and each texture are loaded once over seconds of animation, a reload revalidates scene.glb and the texture (304); the Snapshot button saves the drawn frame as a PNG at the stream size', { timeout: scaled(120000) }, async () => {
  const requests = [];  // {path, query, request} of everything the page asked the server for
  await withSession(async ({ server, page }) => {
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the page', 30000);
    const params = await getJson(`${server.url}/api/params`);
    assert.equal(params.animation.playing, true, 'the scene moves');
    const frames0 = await framesDrawn(page);
    await sleep(5000);
    const frames1 = await framesDrawn(page);
    const loads = (pattern) => requests.filter((r) => pattern.test(r.path));
    const perPath = (pattern) => loads(pattern).reduce((m, r) => m.set(r.path, (m.get(r.path) ?? 0) + 1), new Map());
    console.log(`${frames1 - frames0} browser frames in 5 s; the page loaded: ` +
      [...perPath(/^\/(api\/scene\.glb|shaders\/|textures\/)/)].map(([p, n]) => `${p} ×${n}`).join(', '));
    assert.ok(frames1 - frames0 >= 10, `the page kept drawing the moving scene (${frames1 - frames0} frames)`);
    const glb = loads(/^\/api\/scene\.glb$/);
    assert.equal(glb.length, 1, 'scene.glb once, not per frame');
    assert.equal(glb[0].query.get('t'), '0', 'at a fixed time, so that its ETag holds while the scene moves');
    for (const [p, n] of perPath(/^\/(shaders|textures)\//)) assert.equal(n, 1, `${p} once, not per frame`);
    assert.equal(perPath(/^\/textures\//).get(`/textures/${params.texture}`), 1, "the room's texture was loaded");
    assert.ok(perPath(/^\/shaders\//).size >= 4, 'the shaders were loaded');

    // A reload asks again, and the server says "not modified": the cached bytes are still right.
    const before = (await glb[0].request.response()).headers().etag;
    const now = await fetch(glb[0].request.url(), { signal: AbortSignal.timeout(scaled(10000)) });
    assert.equal(now.headers.get('etag'), before, 'five seconds of animation later, the same URL has the same ETag');
    await page.reload();
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the reloaded page', 30000);
    const again = loads(/^\/api\/scene\.glb$/);
    assert.equal(again.length, 2, 'once more for the reloaded page');
    assert.equal(await again[1].request.headerValue('if-none-match'), before, 'the reload revalidates the cached scene.glb');
    const sizes = await again[1].request.sizes();
    assert.equal(sizes.responseBodySize, 0, `revalidated, not sent again (304): ${JSON.stringify(sizes)}`);
    const texture = loads(new RegExp(`^/textures/${params.texture}$`));
    assert.equal(texture.length, 2, 'the texture once more for the reloaded page');
    assert.ok(await texture[1].request.headerValue('if-none-match'), 'the reload revalidates the cached texture');
    assert.equal((await texture[1].request.sizes()).responseBodySize, 0, 'the texture is not sent again (304)');

    // Snapshot, the button, in plain Browser mode: paused so that #view holds still to compare.
    const version = await knownVersion(page);
    await patchJson(`${server.url}/api/params`, { animation: { playing: false } });
    await waitForCurrentFrame(page, { after: version });
    assert.equal(await drawnBy(page), 'browser');
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: scaled(15000) }), page.locator('#btn-snapshot').click()]);
    assert.match(download.suggestedFilename(), /^litstream-default-.*\.png$/);
    const png = decodePng(await readFile(await download.path()));
    assert.deepEqual([png.width, png.height], [params.stream.width, params.stream.height], 'at the stream size');
    assert.deepEqual([png.width, png.height], [640, 480]);
    const shown = await viewRgba(page);
    assert.ok(png.rgba.every((v, i) => v === shown.rgba[i]), 'the very pixels #view shows');
  }, {
    path: '/?render=browser',
    browserArgs: WEBGL_ARGS,
    beforeLoad: (page) => page.on('request', (request) => {
      const url = new URL(request.url());
      requests.push({ path: url.pathname, query: url.searchParams, request });
    }),
  });
});

test("the page's frame rate and draw time in headless Chromium (SwiftShader), animating at 640x480", { timeout: scaled(90000) }, async () => {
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

test('?room=lab1&render=compare: that room compared; labels in ja/en; snapshot (S) is the drawn frame as a PNG at the stream size', { timeout: scaled(90000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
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
    const [download] = await Promise.all([page.waitForEvent('download', { timeout: scaled(15000) }), page.keyboard.press('s')]);
    assert.match(download.suggestedFilename(), /^litstream-lab1-.*\.png$/);
    const png = decodePng(await readFile(await download.path()));
    assert.deepEqual([png.width, png.height], [800, 450], 'at the stream size');
    const shown = await viewRgba(page);
    assert.ok(png.rgba.every((v, i) => v === shown.rgba[i]), 'the very pixels #view shows');
  }, { path: '/?room=lab1&render=compare', browserArgs: WEBGL_ARGS });
});
