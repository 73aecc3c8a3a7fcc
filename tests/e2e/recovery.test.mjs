// The page recovers by itself when the server restarts on the same port: it shows that the
// connection dropped, reconnects with backoff, draws new frames and sends changes again.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { connectionState, framesDrawn, getJson, launchBrowser, setControl, startServer, until, waitForFrames, scaled, waitForLive } from './lib/harness.mjs';

async function startOnPort(port) {
  // The old listener's port may take a moment to be free again; bounded retries.
  let lastError;
  for (let i = 0; i < 20; i++) {
    try {
      return await startServer({ port });
    } catch (err) {
      lastError = err;
      await new Promise((r) => setTimeout(r, 250));
    }
  }
  throw lastError;
}

test('the page recovers after the server restarts on the same port', { timeout: scaled(180000) }, async () => {
  let server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.goto(server.url + '/');
    await waitForLive(page, 'the page to be live');
    await waitForFrames(page, 3);
    const port = server.port;

    const status = await server.stop();
    assert.equal(status.code, 0, `the server exits 0 on SIGTERM (got ${JSON.stringify(status)})`);
    await until(async () => (await connectionState(page)) !== 'live', 'the page to notice the server is gone', 10000);
    const overlayShown = await page.locator('#overlay').isVisible();
    assert.ok(overlayShown, 'the view says it is reconnecting');

    // Stay down for a little while: a few reconnect attempts fail, with backoff.
    await new Promise((r) => setTimeout(r, 2500));
    server = await startOnPort(port);
    await waitForLive(page, 'the page to be live again', 30000);
    const before = await framesDrawn(page);
    await waitForFrames(page, 3, 20000);
    assert.ok((await framesDrawn(page)) > before);
    assert.equal(await page.locator('#overlay').isVisible(), false, 'the overlay is gone');

    // Controls talk to the new server.
    await setControl(page, 'material.shininess', 99);
    await until(async () => (await getJson(`${server.url}/api/params`)).material.shininess === 99,
      'a control change to reach the restarted server');
    assert.deepEqual(page.errors, [], 'uncaught errors in the page');
  } catch (err) {
    err.message += `\n--- server stderr (tail) ---\n${server.log().slice(-4000)}`;
    throw err;
  } finally {
    await browser.close();
    await server.stop();
  }
});
