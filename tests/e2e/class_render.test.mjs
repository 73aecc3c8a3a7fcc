// Who draws the class (docs/classroom.md#who-draws-the-class), in Chromium: the teacher's load
// panel shows the server's numbers, says when the server falls behind and offers the switch;
// switching the class to the browser makes a student's page draw the scene itself (frame
// states, drawn into #view), the student may still pick their own mode until the teacher
// changes the setting again, and back to the server gives JPEG frames. A page without WebGL 2
// keeps the server's frames and says why.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { WEBGL_ARGS, framesDrawn, until, waitForFrames, scaled, withSession, waitForLive } from './lib/harness.mjs';

const ADMIN = 'e2e-Render-Token-0e7a';

const drawnBy = (page) => page.evaluate(() => document.querySelector('#view').dataset.drawnBy);
const renderMode = (page) => page.evaluate(() => document.body.dataset.render);

async function call(server, method, path, body) {
  const headers = { Authorization: `Bearer ${ADMIN}` };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(server.url + path, {
    method, headers, body: body === undefined ? undefined : JSON.stringify(body), signal: AbortSignal.timeout(scaled(10000)),
  });
  return { status: res.status, json: await res.json().catch(() => null) };
}

/** Counts the frame states (binary "LSF1") the page's WebSocket receives. */
function countFrameStates(page) {
  const seen = { states: 0 };
  page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    if (typeof payload !== 'string' && payload.toString('latin1', 0, 4) === 'LSF1') seen.states += 1;
  }));
  return seen;
}

/**
 * A server in admin mode (`serverArgs` besides) and a student's page on the default room
 * (WebGL 2 on SwiftShader, `studentInit` before it loads), drawn by the server at first; with
 * `teacher`, the teacher's page for the whole server (/teacher), signed in, beside it.
 */
async function withClass(body, { serverArgs = [], studentInit, teacher = true } = {}) {
  let states;
  await withSession(async ({ server, browser, page: student, pages }) => {
    await waitForLive(student, 'the student page to be live');
    await waitForFrames(student, 2);
    assert.equal(await drawnBy(student), 'server', 'drawn by the server before the teacher acts');
    let teacherPage = null;
    if (teacher) {
      teacherPage = await browser.newPage();
      pages.push(teacherPage);
      await teacherPage.setViewportSize({ width: 1366, height: 900 });
      await teacherPage.goto(`${server.url}/teacher`);
      await teacherPage.locator('#admin-token').fill(ADMIN);
      await teacherPage.locator('#sign-in-form button[type="submit"]').click();
      await until(() => teacherPage.locator('#load-panel').isVisible(), 'the load panel after signing in');
    }
    await body({ server, student, teacher: teacherPage, states });
  }, {
    browserArgs: WEBGL_ARGS,
    serverArgs,
    serverEnv: { LITSTREAM_ADMIN_TOKEN: ADMIN },
    beforeLoad: async (page) => {
      states = countFrameStates(page);
      if (studentInit) await studentInit(page);
    },
  });
}

const pressed = (page, render) => page.getAttribute(`#class-render [data-class-render="${render}"]`, 'aria-pressed');

test('the load panel says the server is behind and offers the browser; the student’s page then draws it', { timeout: scaled(180000) }, async () => {
  // --frame-budget 8: the one watched room renders 8 of its 30 fps, so the server is behind.
  await withClass(async ({ server, student, teacher, states }) => {
    // the numbers: cores busy, rooms the server draws, the room's fps against its target
    await until(async () => /\d\.\d\d/.test(await teacher.locator('#load-cores').textContent()), 'the cores busy');
    await until(async () => /default: \d+(\.\d)? \/ 30 fps/.test(await teacher.locator('#load-room-list').textContent()),
      'the watched room’s fps against its target');
    assert.match(await teacher.locator('#load-rooms').textContent(), /1/);
    assert.equal(await pressed(teacher, 'server'), 'true', 'drawn by the server');
    await until(() => teacher.locator('#load-warning').isVisible(), 'the warning that the server cannot keep up');
    assert.match(await teacher.locator('#load-warning-text').textContent(), /keep up|追いついて/);
    assert.equal(await teacher.locator('#load-room-list li[data-room="default"]').getAttribute('data-behind'), 'true');
    const cores = Number(/(\d+\.\d\d)/.exec(await teacher.locator('#load-cores').textContent())[1]);
    assert.ok(cores > 0, `the server is busy drawing (${cores} cores)`);

    // the offer: the class is drawn in the browsers now
    await teacher.locator('#load-offer').click();
    await until(async () => (await pressed(teacher, 'browser')) === 'true', 'the switch on Browser');
    await until(async () => (await drawnBy(student)) === 'browser', 'the student’s page drawing the scene', 30000);
    assert.equal(await renderMode(student), 'browser');
    assert.equal(await student.getAttribute('#render-switch [data-render="browser"]', 'aria-pressed'), 'true');
    const before = states.states;
    await waitForFrames(student, 3);
    assert.ok(states.states > before, 'frame states arrive');
    assert.equal(await teacher.locator('#load-offer').isVisible(), false, 'nothing more to offer');
    const load = await call(server, 'GET', '/api/class/load');
    assert.equal(load.json.rooms_drawing, 0, 'the server draws no JPEG frames for the class');
    assert.equal(load.json.render, 'browser');
    await until(async () => (await teacher.locator('#load-room-list li[data-room="default"]').getAttribute('data-drawn-by')) === 'browser',
      'the panel shows the room drawn in the browser');
  }, { serverArgs: ['--frame-budget', '8'] });
});

test('the class switch: server, browser, auto; the student’s own choice holds until it changes', { timeout: scaled(180000) }, async () => {
  await withClass(async ({ server, student, teacher }) => {
    await teacher.locator('#class-render [data-class-render="browser"]').click();
    await until(async () => (await drawnBy(student)) === 'browser', 'drawn by the student’s page', 30000);
    assert.equal((await call(server, 'GET', '/api/class/render')).json.render, 'browser');

    // the student picks Server for their own page: it stays so...
    await student.locator('#render-switch [data-render="server"]').click();
    await until(async () => (await drawnBy(student)) === 'server', 'the student’s own choice');
    await waitForFrames(student, 3);
    assert.equal(await drawnBy(student), 'server', 'the class setting does not take it back');
    // ...until the teacher changes the setting again
    await teacher.locator('#class-render [data-class-render="auto"]').click();
    await until(async () => (await drawnBy(student)) === 'browser', 'auto: the browser, where it can', 30000);
    assert.equal(await student.locator('#render-status').isVisible(), false, 'nothing to say: it draws');

    await teacher.locator('#class-render [data-class-render="server"]').click();
    await until(async () => (await drawnBy(student)) === 'server', 'back to the server’s frames');
    assert.equal(await renderMode(student), 'server');
    const drawn = await framesDrawn(student);
    await until(async () => (await framesDrawn(student)) > drawn + 2, 'JPEG frames keep coming');
    assert.equal((await call(server, 'GET', '/api/class/render')).json.render, 'server');
  });
});

test('a page without WebGL 2 keeps the server’s frames and says the class is drawn in the browsers', { timeout: scaled(120000) }, async () => {
  await withClass(async ({ server, student }) => {
    assert.equal((await call(server, 'POST', '/api/class/render', { render: 'browser' })).status, 200);
    await until(() => student.evaluate(() => document.querySelector('#render-status').dataset.reason === 'no-webgl2'),
      'the fallback message');
    const message = await student.locator('#render-status').textContent();
    assert.match(message, /The class is drawn in the browsers|クラスはブラウザー/);
    assert.match(message, /WebGL 2/);
    console.log(`the class on browser, no WebGL 2: "${message}"`);
    assert.equal(await renderMode(student), 'server');
    await waitForFrames(student, 3);
    assert.equal(await drawnBy(student), 'server', 'JPEG frames from the server');
  }, {
    teacher: false,
    studentInit: (page) => page.addInitScript(() => {
      const getContext = HTMLCanvasElement.prototype.getContext;
      HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
        return type === 'webgl2' ? null : getContext.call(this, type, ...rest);
      };
    }),
  });
});
