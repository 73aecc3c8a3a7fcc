// The teacher's page and a student's page in two browser contexts (docs/classroom.md): the grid
// shows every room of the class and its pictures move, and the watched room's worst viewer; a lecture step applied to all rooms
// reaches the student's page; a lock from the page disables the student's controls; the
// spotlight switches the student's view and ending it switches back.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, startServer, until, waitForFrames, scaled, waitForLive } from './lib/harness.mjs';

// A disabled <fieldset> (Playwright's isDisabled() does not look at fieldsets).
const editAreaOff = (page) => page.evaluate(() => document.querySelector('#edit-area').disabled);

const ADMIN = 'e2e-Teacher-Token-5d0c';

test('the teacher’s page: every room at a glance, and the class in hand', { timeout: scaled(180000) }, async () => {
  const server = await startServer({ env: { LITSTREAM_ADMIN_TOKEN: ADMIN } });
  const browsers = [];
  try {
    const made = await fetch(`${server.url}/api/class/rooms`, {
      method: 'POST',
      headers: { Authorization: `Bearer ${ADMIN}`, 'Content-Type': 'application/json' },
      body: JSON.stringify({ prefix: 'k', count: 3 }),
    });
    assert.equal(made.status, 201);

    const studentBrowser = await launchBrowser();
    browsers.push(studentBrowser);
    const student = await studentBrowser.newPage();
    await student.goto(`${server.url}/?room=k-02`);
    await waitForLive(student, 'the student page to be live');
    await waitForFrames(student, 2);

    const teacherBrowser = await launchBrowser({ viewport: { width: 1280, height: 900 } });
    browsers.push(teacherBrowser);
    const teacher = await teacherBrowser.newPage();
    await teacher.goto(`${server.url}/teacher?class=k`);
    await teacher.locator('#admin-token').fill('wrong-token');
    await teacher.locator('#sign-in-form button[type="submit"]').click();
    await until(async () => /Token|トークン/.test(await teacher.locator('#sign-in-status').textContent()), 'a refused token said so');
    await teacher.locator('#admin-token').fill(ADMIN);
    await teacher.locator('#sign-in-form button[type="submit"]').click();

    // the grid: every room of the class, pictures that move
    const tiles = teacher.locator('#grid .room-tile');
    await until(async () => (await tiles.count()) === 3, 'three tiles');
    assert.deepEqual(await tiles.evaluateAll((els) => els.map((e) => e.dataset.room)), ['k-01', 'k-02', 'k-03']);
    const frames = () => teacher.locator('#grid .room-tile[data-room="k-02"]').evaluate((e) => Number(e.dataset.frames ?? 0));
    await until(async () => (await frames()) >= 2, 'the watched room’s picture to arrive');
    const before = await frames();
    await until(async () => (await frames()) > before + 2, 'the picture to move');
    // the watched room's tile names its worst viewer's link: the student's browser answers pings
    const linkLine = (room) => teacher.locator(`#grid .room-tile[data-room="${room}"] .room-tile-link`);
    await until(async () => /RTT [\d.]+ ms/.test(await linkLine('k-02').textContent()), 'the student’s round trip on the tile');
    assert.notEqual(await teacher.locator('#grid .room-tile[data-room="k-02"]').getAttribute('data-link'), 'none');
    assert.equal(await teacher.locator('#grid .room-tile[data-room="k-03"]').getAttribute('data-link'), 'none');
    assert.equal(await linkLine('k-03').isVisible(), false, 'nobody watches k-03: no line');
    await until(() => teacher.locator('#grid .room-tile[data-room="k-03"]').evaluate((e) => Number(e.dataset.frames ?? 0) >= 1),
      'a picture of a room nobody watches');
    // naturalWidth is 0 while the next picture decodes: wait for a decoded one
    const size = await until(async () => {
      const s = await teacher.locator('#grid .room-tile[data-room="k-02"] img').evaluate((img) => [img.naturalWidth, img.naturalHeight]);
      return s[0] > 0 ? s : null;
    }, 'a decoded picture');
    assert.ok(size[0] <= 160, `a small picture (${size})`);

    // a lecture step for every room reaches the student's page
    await teacher.locator('#select-all').check();
    await teacher.locator('#preset').selectOption('ambient');
    await teacher.locator('#act-preset').click();
    await until(async () => /3/.test(await teacher.locator('#action-result').textContent()), 'the result of the step');
    await until(async () => (await student.evaluate(() => document.querySelector('#stat-version').textContent)) === '2',
      'the step on the student’s page');
    const diffuse = await (await fetch(`${server.url}/api/rooms/k-02/params`)).json();
    assert.deepEqual(diffuse.light.diffuse, [0, 0, 0], 'ambient only: no diffuse light');

    // any merge patch; one that no room takes is refused whole, and the page says why
    await teacher.locator('#patch-text').fill('{"material":{"shininess":77}}');
    await teacher.locator('#act-patch').click();
    await until(async () => (await student.evaluate(() => document.querySelector('#stat-version').textContent)) === '3',
      'the patch on the student’s page');
    await teacher.locator('#patch-text').fill('{"material":{"shininess":"shiny"}}');
    await teacher.locator('#act-patch').click();
    await until(() => teacher.locator('#toast').isVisible(), 'the refusal shown');
    assert.match(await teacher.locator('#toast').textContent(), /shininess/);
    const p = await (await fetch(`${server.url}/api/rooms/k-01/params`)).json();
    assert.equal(p.material.shininess, 77, 'nothing changed by the refused patch');

    // lock, from the page: the student's controls go off
    await teacher.locator('#act-lock').click();
    await until(() => editAreaOff(student), 'the student’s controls to be disabled');
    await until(async () => (await teacher.locator('#grid .room-tile[data-room="k-02"]').getAttribute('data-locked')) === 'true',
      'the tile to show the lock');
    await teacher.locator('#act-unlock').click();
    await until(async () => !(await editAreaOff(student)), 'the student’s controls back');
    // the whole class in one click, nothing ticked: one request (POST /api/class/lock)
    const lockRequests = [];
    teacher.on('request', (r) => { if (/\/lock\b/.test(r.url())) lockRequests.push(`${r.method()} ${new URL(r.url()).pathname}`); });
    await teacher.locator('#select-all').uncheck();
    await teacher.locator('#act-lock-all').click();
    await until(() => editAreaOff(student), 'the student’s controls disabled by “Lock all”');
    await until(async () => (await tiles.evaluateAll((els) => els.map((e) => e.dataset.locked))).every((l) => l === 'true'),
      'every tile to show the lock');
    assert.deepEqual(lockRequests, ['POST /api/class/lock'], 'one request for the class');
    await teacher.locator('#act-unlock-all').click();
    await until(async () => !(await editAreaOff(student)), 'the student’s controls back after “Unlock all”');

    // the spotlight on k-01: the student sees it; ending it gives the student their room back
    await teacher.locator('#grid .room-tile[data-room="k-01"] button.spot').click();
    await until(() => student.locator('#view-spotlight').isVisible(), 'the spotlight on the student’s page');
    assert.match(await student.locator('#class-banner-text').textContent(), /k-01/);
    await teacher.locator('#act-unspot').click();
    await until(() => student.locator('#view').isVisible(), 'the student’s own room back');

    for (const page of [student, teacher]) assert.deepEqual(page.errors, [], 'uncaught errors in the page');
  } catch (err) {
    err.message += `\n--- server stderr (tail) ---\n${server.log().slice(-4000)}`;
    throw err;
  } finally {
    for (const b of browsers) await b.close();
    const status = await server.stop();
    assert.equal(status.code, 0, `the server exits 0 on SIGTERM (got ${JSON.stringify(status)})`);
  }
});

test('without admin mode the teacher’s page says how to start the server', { timeout: scaled(60000) }, async () => {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.newPage();
    await page.goto(`${server.url}/teacher`);
    await until(() => page.locator('#no-admin').isVisible(), 'the message');
    assert.match(await page.locator('#no-admin').textContent(), /LITSTREAM_ADMIN_TOKEN/);
    assert.equal(await page.locator('#sign-in-form').isVisible(), false);
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});

test('on a tablet, with the keyboard alone: sign in, tick a room, lock it', { timeout: scaled(120000) }, async () => {
  const server = await startServer({ env: { LITSTREAM_ADMIN_TOKEN: ADMIN } });
  const browser = await launchBrowser({ viewport: { width: 820, height: 1180 } });
  try {
    const made = await fetch(`${server.url}/api/class/rooms`, {
      method: 'POST',
      headers: { Authorization: `Bearer ${ADMIN}`, 'Content-Type': 'application/json' },
      body: JSON.stringify({ prefix: 't', count: 4 }),
    });
    assert.equal(made.status, 201);
    const page = await browser.newPage();
    await page.goto(`${server.url}/teacher?class=t`);
    await page.locator('#admin-token').focus();
    await page.keyboard.type(ADMIN);
    await page.keyboard.press('Enter');
    await until(async () => (await page.locator('#grid .room-tile').count()) === 4, 'four tiles');
    const width = await page.evaluate(() => document.documentElement.scrollWidth);
    assert.ok(width <= 820, `nothing wider than the tablet (${width} px)`);
    const box = await page.locator('#act-lock').boundingBox();
    assert.ok(box && box.x + box.width <= 820, 'the actions are on screen');
    // Tab from the first tile's picture to its checkbox, tick it with Space, then to Lock
    await page.locator('#grid .room-tile[data-room="t-03"] a').focus();
    await page.keyboard.press('Tab');
    assert.equal(await page.evaluate(() => document.activeElement.closest('.room-tile')?.dataset.room), 't-03');
    await page.keyboard.press('Space');
    assert.equal(await page.locator('#grid .room-tile[data-room="t-03"] input[type="checkbox"]').isChecked(), true);
    await page.locator('#act-lock').focus();
    await page.keyboard.press('Enter');
    await until(async () => (await page.locator('#grid .room-tile[data-room="t-03"]').getAttribute('data-locked')) === 'true',
      'the room locked from the keyboard');
    assert.equal(await page.locator('#grid .room-tile[data-room="t-02"]').getAttribute('data-locked'), 'false');
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});
