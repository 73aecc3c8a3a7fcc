// The student's page under the teacher's controls (docs/classroom.md): a lock disables its
// controls and the server refuses the student's REST change; a spotlight shows another room's
// scene with a banner naming it, and ending it brings the student's own room back untouched.
// And on a phone held upright the picture stays in sight while a slider near the bottom moves.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, startServer, until, waitForFrames, scaled, waitForLive } from './lib/harness.mjs';

// A disabled <fieldset> (Playwright's isDisabled() does not look at fieldsets).
const editAreaOff = (page) => page.evaluate(() => document.querySelector('#edit-area').disabled);

const ADMIN = 'e2e-Admin-Token-93b1';

async function call(server, method, path, body, token = ADMIN) {
  const headers = { Authorization: `Bearer ${token}` };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(server.url + path, {
    method, headers, body: body === undefined ? undefined : JSON.stringify(body), signal: AbortSignal.timeout(scaled(10000)),
  });
  return { status: res.status, json: await res.json().catch(() => null) };
}

/** A fresh server (admin mode), browser and page on `pagePath`; everything cleaned up after. */
async function withTeacher(body, { pagePath = '/', viewport, before } = {}) {
  const server = await startServer({ env: { LITSTREAM_ADMIN_TOKEN: ADMIN } });
  let browser;
  try {
    const context = before ? await before(server) : {};
    browser = await launchBrowser({ viewport });
    const page = await browser.newPage();
    await page.goto(server.url + pagePath);
    await waitForLive(page, 'the page to be live');
    await body({ server, page, ...context });
    assert.deepEqual(page.errors, [], 'uncaught errors in the page');
  } catch (err) {
    err.message += `\n--- server stderr (tail) ---\n${server.log().slice(-4000)}`;
    throw err;
  } finally {
    if (browser) await browser.close();
    const status = await server.stop();
    assert.equal(status.code, 0, `the server exits 0 on SIGTERM (got ${JSON.stringify(status)})`);
  }
}

const makeClass = async (server) => {
  const made = await call(server, 'POST', '/api/class/rooms', { prefix: 'lab', count: 2 });
  assert.equal(made.status, 201, JSON.stringify(made.json));
  return { tokens: Object.fromEntries(made.json.rooms.map((r) => [r.name, r.token])) };
};

test('a lock disables the student’s controls and refuses their change; unlocking gives them back', { timeout: scaled(120000) }, async () => {
  await withTeacher(async ({ server, page, tokens }) => {
    await waitForFrames(page, 2);
    const shininess = page.locator('[data-param="material.shininess"]').last();
    await until(() => shininess.isEnabled(), 'the controls to be built');
    assert.equal(await page.locator('#class-banner').isVisible(), false, 'no banner before the teacher acts');

    assert.equal((await call(server, 'POST', '/api/rooms/lab-01/lock')).status, 200);
    await until(() => editAreaOff(page), 'the controls to be disabled');
    assert.equal(await shininess.isDisabled(), true, 'a slider is off');
    assert.equal(await page.locator('#btn-play').isDisabled(), true, 'play/pause is off');
    assert.equal(await page.locator('#class-banner').isVisible(), true);
    assert.match(await page.locator('#class-banner').textContent(), /ロック|Locked by the teacher/);
    const refused = await call(server, 'PATCH', '/api/rooms/lab-01/params', { material: { shininess: 3 } }, tokens['lab-01']);
    assert.equal(refused.status, 423, 'the student’s REST change is refused');
    await waitForFrames(page, 2);  // a locked room still streams

    assert.equal((await call(server, 'DELETE', '/api/rooms/lab-01/lock')).status, 200);
    await until(async () => !(await editAreaOff(page)), 'the controls to come back');
    assert.equal(await page.locator('#class-banner').isVisible(), false);
    const ok = await call(server, 'PATCH', '/api/rooms/lab-01/params', { material: { shininess: 3 } }, tokens['lab-01']);
    assert.equal(ok.status, 200, 'and the student may change it again');
  }, { pagePath: '/?room=lab-01', before: makeClass });
});

test('a spotlight shows the named room with a banner; ending it brings the own room back untouched', { timeout: scaled(120000) }, async () => {
  await withTeacher(async ({ server, page }) => {
    await waitForFrames(page, 2);
    const spot = await call(server, 'POST', '/api/class/spotlight?class=lab', { room: 'lab-02' });
    assert.equal(spot.status, 200, JSON.stringify(spot.json));
    const shown = page.locator('#view-spotlight');
    await until(() => shown.isVisible(), 'the spotlit room’s picture');
    assert.match(await shown.getAttribute('src'), /api\/rooms\/lab-02\/stream\.mjpg$/);
    await until(() => shown.evaluate((img) => img.naturalWidth > 0), 'a picture of lab-02');
    assert.equal(await page.locator('#view').isVisible(), false, 'the own room’s view is replaced');
    assert.match(await page.locator('#class-banner-text').textContent(), /lab-02/);
    assert.equal(await editAreaOff(page), true, 'no changes to a room out of sight');

    // a student may stay on their own room
    await page.locator('#follow-class').uncheck();
    await until(() => page.locator('#view').isVisible(), 'the own view when not following');
    assert.equal(await shown.isVisible(), false);
    await page.locator('#follow-class').check();
    await until(() => shown.isVisible(), 'the spotlight again when following');

    assert.equal((await call(server, 'DELETE', '/api/class/spotlight?class=lab')).status, 200);
    await until(() => page.locator('#view').isVisible(), 'the own room back');
    assert.equal(await shown.isVisible(), false);
    assert.equal(await page.locator('#class-banner').isVisible(), false);
    assert.equal(await editAreaOff(page), false);
    const before = await page.evaluate(() => Number(document.querySelector('#stat-version').textContent));
    await waitForFrames(page, 3);
    const own = await fetch(`${server.url}/api/rooms/lab-01/params`);
    assert.equal(own.headers.get('x-litstream-version'), '1', 'the own room was untouched');
    assert.equal(before, 1);
  }, { pagePath: '/?room=lab-01', before: makeClass });
});

test('a phone held upright keeps the picture in sight while a slider near the bottom is dragged', { timeout: scaled(120000) }, async () => {
  const height = 844;
  await withTeacher(async ({ page }) => {
    await waitForFrames(page, 2);
    const sliders = page.locator('#control-groups input[type="range"]');
    await until(async () => (await sliders.count()) > 3, 'the sliders');
    const slider = sliders.last();
    // Scrolled down to it as a thumb would, to near the bottom of the screen.
    await slider.evaluate((el) => window.scrollBy(0, el.getBoundingClientRect().top - window.innerHeight * 0.85));
    const box = await slider.boundingBox();
    assert.ok(box, 'the slider is on screen');
    const inSight = async () => {
      const v = await page.locator('#view').boundingBox();
      return v && v.height > 100 && v.y >= -1 && v.y + v.height <= height + 1;
    };
    const scrolled = await page.evaluate(() => window.scrollY);
    assert.ok(scrolled > 200, `the slider is far down the page (scrolled ${scrolled} px)`);
    await page.mouse.move(box.x + 4, box.y + box.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 5; ++i) {
      await page.mouse.move(box.x + (box.width * i) / 6, box.y + box.height / 2);
      assert.equal(await inSight(), true, `#view in sight while dragging (step ${i})`);
    }
    await page.mouse.up();
    // the slider is not hidden under the picture
    const after = await slider.boundingBox();
    const view = await page.locator('#view').boundingBox();
    assert.ok(after.y >= view.y + view.height - 1, 'the slider is below the picture, not under it');
  }, { viewport: { width: 390, height } });
});
