// Without WebSockets (a browser or proxy that does not let them through) the page falls back to
// the MJPEG stream in an <img> and sends changes over REST. Also: ?room=NAME talks to that
// room only, snapshots download the current frame, full screen and the keyboard work, and the
// page fits a phone.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { connectionState, getJson, setControl, until, waitForFrames, withSession, scaled, waitForLive } from './lib/harness.mjs';

test('without WebSockets the page shows the MJPEG stream and patches over REST', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await until(async () => (await connectionState(page)) === 'mjpeg', 'the MJPEG fallback', 20000);
    const img = page.locator('#view-mjpeg');
    await until(() => img.evaluate((el) => !el.hidden && el.naturalWidth > 0), 'MJPEG frames in the <img>', 20000);
    const params = await getJson(`${server.url}/api/params`);
    const size = await img.evaluate((el) => [el.naturalWidth, el.naturalHeight]);
    assert.deepEqual(size, [params.stream.width, params.stream.height]);

    await until(() => page.locator('[data-param="material.shininess"]').count(), 'the controls');
    await setControl(page, 'material.shininess', 64);
    await until(async () => (await getJson(`${server.url}/api/params`)).material.shininess === 64,
      'a control change to reach /api/params over REST');
  }, {
    beforeLoad: (page) => page.addInitScript(() => {
      Object.defineProperty(window, 'WebSocket', { value: undefined, configurable: true, writable: true });
    }),
  });
});

test('?room=NAME watches and changes that room only', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
    await waitForFrames(page, 2);
    assert.equal((await page.locator('#room-name').textContent()).trim(), 'lab1');
    await setControl(page, 'material.shininess', 5);
    await until(async () => (await getJson(`${server.url}/api/rooms/lab1/params`)).material.shininess === 5,
      'the change to reach room lab1');
    const other = await getJson(`${server.url}/api/params`);
    assert.notEqual(other.material.shininess, 5, 'the default room is untouched');
  }, { path: '/?room=lab1' });
});

test('snapshot downloads the current frame; full screen; keyboard; the layout fits a phone', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ page }) => {
    await waitForLive(page, 'the page to be live');
    await waitForFrames(page, 2);
    const [download] = await Promise.all([
      page.waitForEvent('download', { timeout: scaled(15000) }),
      page.locator('#btn-snapshot').click(),
    ]);
    assert.match(download.suggestedFilename(), /^litstream-default-.*\.jpg$/);
    const bytes = await readFile(await download.path());
    assert.ok(bytes.length > 1000, 'a real picture');
    assert.deepEqual([...bytes.subarray(0, 3)], [0xff, 0xd8, 0xff], 'JPEG magic');
    assert.deepEqual([...bytes.subarray(-2)], [0xff, 0xd9], 'JPEG end marker');

    // Full screen: the button puts the view (with its bar) in full screen, F leaves it.
    await page.locator('#btn-fullscreen').click();
    await until(() => page.evaluate(() => document.fullscreenElement?.id === 'stage'), 'full screen', 5000);
    await until(async () => {
      const bar = await page.locator('.view-bar').boundingBox();
      const view = await page.locator('#view').boundingBox();
      const height = await page.evaluate(() => window.innerHeight);
      return bar && view && bar.y + bar.height <= height + 1 && view.height > 0.6 * height;
    }, 'the picture to fill the screen with the numbers bar on screen', 5000);
    await page.keyboard.press('f');
    await until(() => page.evaluate(() => document.fullscreenElement === null), 'leaving full screen', 5000);

    // Keyboard: the controls are reachable with Tab and show a focus ring.
    await page.keyboard.press('Tab');
    await page.keyboard.press('Tab');
    const focusRing = await page.evaluate(() => getComputedStyle(document.activeElement).outlineStyle);
    assert.notEqual(focusRing, 'none', 'a visible focus style');

    // Phone: nothing wider than the screen, the view on top and as wide as the screen.
    await page.setViewportSize({ width: 390, height: 844 });
    await page.waitForTimeout(200);
    const layout = await page.evaluate(() => ({
      scroll: document.documentElement.scrollWidth,
      view: document.querySelector('#view').getBoundingClientRect().width,
      panelTop: document.querySelector('.panel').getBoundingClientRect().top,
      viewBottom: document.querySelector('#view').getBoundingClientRect().bottom,
    }));
    assert.ok(layout.scroll <= 390, `no sideways scrolling on a phone (${layout.scroll}px)`);
    assert.ok(layout.view > 340, `the view uses the phone's width (${layout.view}px)`);
    assert.ok(layout.panelTop >= layout.viewBottom, 'the controls come below the view');
  });
});
