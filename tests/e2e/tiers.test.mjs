// Quality per link in the page: behind a slow link (litstream-relay at 2 Mbit/s + 40 ms) the
// page gets the half-size tier, draws it at the stream's full size, says so in its language
// ("reduced quality: slow link"), and its picture keeps moving; a page on the fast link beside
// it stays on the full tier with no badge.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { spawn } from 'node:child_process';
import { createInterface } from 'node:readline';
import {
  getJson, launchBrowser, scaled, signatureDistance, startServer, until, viewPixels, waitForLive,
} from './lib/harness.mjs';

/** Starts litstream-relay in front of `port`: {url, stop()}. */
async function startRelay(port, { mbit = 2, delayMs = 40 } = {}) {
  const bin = process.env.LITSTREAM_RELAY;
  assert.ok(bin, 'LITSTREAM_RELAY must name the litstream-relay binary (ctest sets it)');
  const proc = spawn(bin, ['--to', String(port), '--mbit', String(mbit), '--delay-ms', String(delayMs)],
    { stdio: ['ignore', 'pipe', 'inherit'] });
  const lines = createInterface({ input: proc.stdout });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error('litstream-relay did not start')), scaled(10000));
    lines.on('line', (line) => {
      const m = /relaying on (http:\/\/\S+)/.exec(line);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    proc.once('exit', (code) => { clearTimeout(timer); reject(new Error(`litstream-relay exited ${code}`)); });
    // Not built, say: fail at once, with the path (an unhandled 'error' would leave the server up).
    proc.once('error', (err) => { clearTimeout(timer); reject(new Error(`cannot start litstream-relay (${bin}): ${err.message}`)); });
  });
  const exited = new Promise((resolve) => proc.once('exit', resolve));
  return { url, stop: () => { proc.kill('SIGTERM'); return exited; } };
}

const tierOf = (page) => page.evaluate(() => ({
  tier: document.querySelector('#view').dataset.tier,
  badge: !document.querySelector('#tier-badge').hidden,
  text: document.querySelector('#tier-badge').textContent,
}));

test('behind a slow link the page shows the small tier at full size and says so', { timeout: scaled(180000) }, async () => {
  const server = await startServer();
  const relay = await startRelay(server.port).catch(async (err) => {
    await server.stop();
    throw err;
  });
  const browser = await launchBrowser();
  try {
    const params = await getJson(`${server.url}/api/params`);
    const slow = await browser.newPage();
    await slow.goto(relay.url + '/');
    const fast = await browser.newPage();
    await fast.goto(server.url + '/');
    await waitForLive(slow, 'the slow page to be live', 60000);
    await slow.locator('[data-lang="en"]').click();
    const reduced = await until(async () => {
      const t = await tierOf(slow);
      return t.tier === 'small' && t.badge ? t : null;
    }, 'the slow page to step down to the small tier', 30000);
    assert.equal(reduced.text, 'Reduced quality: slow link', 'the badge says why, in English');
    await slow.locator('[data-lang="ja"]').click();
    assert.match((await tierOf(slow)).text, /回線が遅い/, 'and in Japanese');
    // Drawn at the stream's size, not at the half size it arrives in; the numbers say what came.
    const first = await viewPixels(slow);
    assert.equal(first.width, params.stream.width);
    assert.equal(first.height, params.stream.height);
    assert.ok(first.mean > 1, 'not a black picture');
    // The numbers are drawn twice a second (main.js), so they may still show the full frames.
    const half = `${params.stream.width / 2}×${params.stream.height / 2}`;
    await until(async () => (await slow.evaluate(() => document.querySelector('#stat-resolution').textContent)) === half,
      `the numbers to say ${half} came`, 5000);
    // Motion first: the picture keeps moving.
    await until(async () => signatureDistance(first, await viewPixels(slow)) > 0.5,
      'the slow page\'s picture to move', 20000);
    // The fast page beside it stays on the full tier, without the badge.
    await until(async () => (await tierOf(fast)).tier === 'full', 'the fast page to show frames');
    const f = await tierOf(fast);
    assert.equal(f.badge, false);
    for (const p of [slow, fast]) assert.deepEqual(p.errors, [], 'uncaught errors in the page');
  } finally {
    await browser.close();
    await relay.stop();
    const status = await server.stop();
    assert.equal(status.code, 0, `the server exits 0 on SIGTERM; stderr:\n${server.log().slice(-4000)}`);
  }
});
