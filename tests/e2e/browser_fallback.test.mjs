// When the page cannot draw the scene itself it goes back to the server's frames and says why:
// no WebGL 2 (an init script makes getContext('webgl2') answer null), a lost context
// (WEBGL_lose_context; Browser works again afterwards, with a new context), and a shader that
// does not compile (scene.frag broken on its way to the page: the message names file and line).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { WEBGL_ARGS, until, waitForFrames, withSession, scaled, waitForLive } from './lib/harness.mjs';

const drawnBy = (page) => page.evaluate(() => document.querySelector('#view').dataset.drawnBy);

/** The page is back on server frames, its switch on Server, the status line saying `reason`. */
async function expectFallback(page, reason, pattern) {
  await until(() => page.evaluate((r) => document.querySelector('#render-status').dataset.reason === r, reason),
    `the fallback message (${reason})`);
  const status = page.locator('#render-status');
  assert.equal(await status.isVisible(), true, 'the message shows');
  const message = await status.textContent();
  assert.match(message, pattern);
  assert.equal(await page.evaluate(() => document.body.dataset.render), 'server');
  assert.equal(await page.getAttribute('#render-switch [data-render="server"]', 'aria-pressed'), 'true');
  await waitForFrames(page, 3);
  assert.equal(await drawnBy(page), 'server', 'JPEG frames from the server');
  return message;
}

test('no WebGL 2: server frames, and the page says why', { timeout: scaled(90000) }, async () => {
  await withSession(async ({ page }) => {
    await waitForLive(page, 'the page to be live');
    const message = await expectFallback(page, 'no-webgl2', /WebGL 2/);
    console.log(`no WebGL 2: "${message}"`);
    assert.match(await page.locator('#toast').textContent(), /WebGL 2/, 'a toast says it too');
  }, {
    path: '/?render=browser',
    browserArgs: WEBGL_ARGS,
    beforeLoad: (page) => page.addInitScript(() => {
      const getContext = HTMLCanvasElement.prototype.getContext;
      HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
        return type === 'webgl2' ? null : getContext.call(this, type, ...rest);
      };
    }),
  });
});

test('a lost WebGL context: server frames and a message; Browser works again afterwards', { timeout: scaled(90000) }, async () => {
  await withSession(async ({ page }) => {
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the page', 30000);
    await page.evaluate(() => window.webgl2Contexts.at(-1).getExtension('WEBGL_lose_context').loseContext());
    const message = await expectFallback(page, 'lost', /WebGL|context/i);
    console.log(`context lost: "${message}"`);
    await page.locator('#render-switch [data-render="browser"]').click();
    await until(async () => (await drawnBy(page)) === 'browser', 'frames drawn by the page again, in a new context');
    assert.equal(await page.locator('#render-status').isVisible(), false, 'the message goes');
    assert.equal(await page.evaluate(() => window.webgl2Contexts.length), 2, 'a second context');
  }, {
    path: '/?render=browser',
    browserArgs: WEBGL_ARGS,
    beforeLoad: (page) => page.addInitScript(() => {
      window.webgl2Contexts = [];
      const getContext = HTMLCanvasElement.prototype.getContext;
      HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
        const ctx = getContext.call(this, type, ...rest);
        if (type === 'webgl2' && ctx && !window.webgl2Contexts.includes(ctx)) window.webgl2Contexts.push(ctx);
        return ctx;
      };
    }),
  });
});

test('a shader that does not compile: server frames, and the message names the file and line', { timeout: scaled(90000) }, async () => {
  await withSession(async ({ page }) => {
    await waitForLive(page, 'the page to be live');
    const message = await expectFallback(page, 'shader', /scene\.frag:9: shader compile error/);
    console.log(`broken scene.frag: "${message}"`);
  }, {
    path: '/?render=compare',
    browserArgs: WEBGL_ARGS,
    beforeLoad: (page) => page.route('**/shaders/scene.frag', async (route) => {
      const res = await route.fetch();
      const lines = (await res.text()).split('\n');
      lines[8] = 'this is not GLSL;';  // line 9, as the server's own test breaks it
      await route.fulfill({ response: res, body: lines.join('\n') });
    }),
  });
});
