// The live view against the real server: frames arrive over the WebSocket and move, the
// numbers under the view fill in, and lighting changes show in #view's pixels.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { getJson, patchJson, signatureDistance, until, viewPixels, waitForCurrentFrame, waitForFrames, withSession, setControl, knownVersion, scaled, waitForLive } from './lib/harness.mjs';

test('frames arrive over the WebSocket and the picture moves', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
    await waitForFrames(page, 3);
    const params = await getJson(`${server.url}/api/params`);
    const first = await viewPixels(page);
    assert.equal(first.width, params.stream.width, 'canvas sized to the stream');
    assert.equal(first.height, params.stream.height, 'canvas sized to the stream');
    // The animation plays by default: within a few frames the picture must differ.
    const moved = await until(async () => {
      await waitForFrames(page, 2);
      const later = await viewPixels(page);
      return signatureDistance(first, later) > 0.5 ? later : null;
    }, 'the picture to change while the animation plays', 20000);
    assert.ok(moved.mean > 1, 'not a black picture');
    // Frames decode off the main thread, in the page's decoder worker.
    assert.ok(page.workers().some((w) => w.url().endsWith('/js/decode-worker.js')), 'the decode worker runs');
    // The numbers people want are filled in from what arrived.
    await until(() => page.evaluate(() => Number.parseFloat(document.querySelector('#stat-fps').textContent) > 0), 'fps above 0');
    const numbers = await page.evaluate(() => Object.fromEntries(
      ['fps', 'frame', 'bandwidth', 'resolution'].map((k) => [k, document.querySelector(`#stat-${k}`).textContent])));
    assert.equal(numbers.resolution, `${params.stream.width}×${params.stream.height}`);
    assert.match(numbers.frame, /\d+(\.\d+)? (B|kB|MB)/);
    assert.match(numbers.bandwidth, /\d+(\.\d+)? (kbit|Mbit)\/s/);
  });
});

test('a lighting change shows in the picture (ambient 0 → 1)', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
    // Hold the scene still and switch every light off, over REST.
    await patchJson(`${server.url}/api/params`, {
      animation: { playing: false },
      light: { ambient: [0, 0, 0], diffuse: [0, 0, 0], specular: [0, 0, 0] },
    });
    await until(() => page.locator('[data-param="light.ambient"]').inputValue().then((v) => v === '#000000'),
      'the REST change to reach the ambient control');
    await waitForCurrentFrame(page);
    const dark = await viewPixels(page);

    // Now raise the ambient light to white with the page's own control.
    const before = await knownVersion(page);
    await setControl(page, 'light.ambient', '#ffffff');
    await until(async () => {
      const p = await getJson(`${server.url}/api/params`);
      return p.light.ambient.every((c) => Math.abs(c - 1) < 1e-6);
    }, 'the control change to reach /api/params');
    await waitForCurrentFrame(page, { after: before });
    const lit = await viewPixels(page);
    assert.ok(lit.mean > dark.mean + 5, `mean brightness rises: ${dark.mean.toFixed(1)} → ${lit.mean.toFixed(1)}`);
    assert.ok(lit.p95 > dark.p95 + 40, `bright parts appear: p95 ${dark.p95} → ${lit.p95}`);

    // The change → frame latency was measured for that change.
    const latency = await until(async () => {
      const t = await page.locator('#stat-latency').textContent();
      return /^\d+ ms$/.test(t) ? t : null;
    }, 'the change → frame latency to be shown', 5000);
    assert.ok(Number.parseInt(latency, 10) < scaled(5000), `a plausible latency: ${latency} (at most ${scaled(5000)} ms)`);
  });
});

test('shininess changes the specular highlight', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
    // Specular only, still scene, per-pixel shading so the highlight is not lost between vertices.
    await patchJson(`${server.url}/api/params`, {
      animation: { playing: false },
      shading: 'fragment',
      light: { ambient: [0, 0, 0], diffuse: [0, 0, 0], specular: [1, 1, 1] },
      material: { shininess: 128 },
    });
    await until(() => page.locator('[data-param="material.shininess"]').last().inputValue().then((v) => v === '128'),
      'the REST change to reach the shininess control');
    await waitForCurrentFrame(page);
    const sharp = await viewPixels(page, 40);

    const before = await knownVersion(page);
    await setControl(page, 'material.shininess', 4);
    await until(async () => (await getJson(`${server.url}/api/params`)).material.shininess === 4,
      'the shininess control to reach /api/params');
    await waitForCurrentFrame(page, { after: before });
    const broad = await viewPixels(page, 40);
    assert.ok(broad.brightShare > sharp.brightShare * 1.5 && broad.brightShare > 0.005,
      `a lower shininess spreads the highlight: lit share ${sharp.brightShare.toFixed(4)} → ${broad.brightShare.toFixed(4)}`);
  });
});
