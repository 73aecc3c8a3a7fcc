// The Shader panel against the real server, in Chromium: a typed error is marked at the
// student's own line of the right tab (lighting.glsl and deform.glsl), and the room keeps
// drawing its last good shader (the server's frame is the same bytes); a preset goes live (the
// server's frames change: toon leaves few shades); another viewer of the room follows, or is
// offered the room's version over unapplied edits; Reset and the difference; the keys; the
// layout at 1366x768 and on a phone.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  getJson, patchJson, scaled, signatureDistance, until, viewPixels, waitForLive, withSession,
} from './lib/harness.mjs';
import { decodePng } from './lib/pictures.mjs';

const ROOM = 'lab';
const english = (page) => page.addInitScript(() => localStorage.setItem('litstream.lang', 'en'));

const panel = (page) => page.evaluate(() => {
  const p = document.querySelector('#shader-panel');
  return { state: p.dataset.state, version: Number(p.dataset.version), status: document.querySelector('#shader-status').textContent };
});

async function waitForPanel(page, state, what = `the Shader panel to say "${state}"`) {
  let last;
  await until(async () => (last = await panel(page)).state === state, what, 30000)
    .catch(async (err) => {
      const errors = await page.evaluate(() => [...document.querySelectorAll('#shader-errors li')].map((li) => li.textContent));
      err.message += ` (it says ${JSON.stringify(last)}; errors listed: ${JSON.stringify(errors)})`;
      throw err;
    });
  return last;
}

const editorText = (page, file) => page.locator(`#shader-text-${file}`).inputValue();

/** Types `typed` at the end of line `line` of `file`'s editor, with the keys a student uses. */
async function typeAtEndOfLine(page, file, line, typed) {
  await page.locator(`#shader-tab-${file}`).click();
  await page.locator(`#shader-text-${file}`).focus();
  await page.keyboard.press('Control+Home');
  for (let k = 1; k < line; k++) await page.keyboard.press('ArrowDown');
  await page.keyboard.press('End');
  await page.keyboard.type(typed);
}

/** The gutter's marked lines of `file`: [{line, title}]. */
const markedLines = (page, file) => page.evaluate((f) => [...document.querySelectorAll(`#shader-file-${f} .code-line-number.has-error`)]
  .map((el) => ({ line: Number(el.dataset.line), title: el.title })), file);

/** The error list's entries: [{file, line, text}]. */
const listedErrors = (page) => page.evaluate(() => [...document.querySelectorAll('#shader-errors .shader-error')]
  .map((b) => ({ file: b.dataset.file, line: Number(b.dataset.line), text: b.textContent })));

async function framePng(server, t) {
  const res = await fetch(`${server.url}/api/rooms/${ROOM}/frame.png?t=${t}`, { signal: AbortSignal.timeout(scaled(20000)) });
  assert.equal(res.status, 200, 'frame.png');
  return Buffer.from(await res.arrayBuffer());
}

/**
 * How many colours the scene's pixels take (the background's excluded): the fewest distinct
 * RGB values that cover 90% of them, and the share of the picture they fill.
 */
function shades(png) {
  const { width, height, rgba } = decodePng(png);
  const counts = new Map();
  const background = (rgba[0] << 16) | (rgba[1] << 8) | rgba[2];
  let scene = 0;
  for (let p = 0; p < width * height; p++) {
    const c = (rgba[p * 4] << 16) | (rgba[p * 4 + 1] << 8) | rgba[p * 4 + 2];
    if (c === background) continue;
    scene += 1;
    counts.set(c, (counts.get(c) ?? 0) + 1);
  }
  const sorted = [...counts.values()].sort((a, b) => b - a);
  let covered = 0;
  let n = 0;
  while (covered < 0.9 * scene) covered += sorted[n++];
  return { colours: n, sceneShare: scene / (width * height) };
}

const shaderDoc = (server) => getJson(`${server.url}/api/rooms/${ROOM}/shader`);

test('a typed error is marked at the student\'s line of its tab; the room keeps its last good shader', { timeout: scaled(180000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page);
    await waitForPanel(page, 'live');
    const lecture = await getJson(`${server.url}/api/rooms/${ROOM}/shader`);
    assert.equal(await editorText(page, 'lighting'), lecture.lighting.source, 'the panel holds the room\'s lighting.glsl');
    assert.equal(await editorText(page, 'deform'), lecture.deform.source, 'and its deform.glsl');
    const before = await framePng(server, 1.5);

    // lighting.glsl line 20 (the lecture's `vec3 viewVectorEye = …;`) gets an undeclared name.
    await typeAtEndOfLine(page, 'lighting', 20, ' brightness = 1.0;');
    assert.equal((await panel(page)).state, 'edited');
    await page.keyboard.press('Control+Enter');
    const refused = await waitForPanel(page, 'refused');
    assert.match(refused.status, /keeps drawing the last good shader \(version 1\)/);
    assert.deepEqual((await markedLines(page, 'lighting')).map((m) => m.line), [20], 'the marker is at line 20 of lighting.glsl');
    assert.match((await markedLines(page, 'lighting'))[0].title, /brightness/, 'its tooltip has the compiler\'s message');
    assert.deepEqual(await markedLines(page, 'deform'), [], 'nothing marked in deform.glsl');
    const listed = await listedErrors(page);
    assert.ok(listed.length >= 1 && listed.every((e) => e.file === 'lighting' && e.line === 20), JSON.stringify(listed));
    assert.match(listed[0].text, /lighting\.glsl line 20.*brightness/);
    assert.match(await page.locator('#shader-tab-lighting').textContent(), /errors: \d/);

    // The room still draws the lecture's shader: its version and its frame are unchanged.
    const kept = await shaderDoc(server);
    assert.equal(kept.version, 1);
    assert.equal(kept.lighting.origin, 'lecture');
    assert.ok((await framePng(server, 1.5)).equals(before), 'frame.png at the same t is the same bytes after the refusal');

    // The listed error opens its line: the caret is on line 20.
    await page.locator('#shader-errors .shader-error').first().click();
    const caretLine = await page.evaluate(() => {
      const ta = document.activeElement;
      return ta.id === 'shader-text-lighting' ? ta.value.slice(0, ta.selectionStart).split('\n').length : null;
    });
    assert.equal(caretLine, 20);

    // deform.glsl: the lighting back as it was, then an error at line 29 of the deformation.
    await page.locator('#shader-text-lighting').fill(lecture.lighting.source);
    await typeAtEndOfLine(page, 'deform', 29, ' missingName = 1.0;');
    await page.locator('#shader-apply').click();
    await until(async () => (await markedLines(page, 'deform')).length > 0, 'a marker in deform.glsl', 30000);
    assert.equal((await panel(page)).state, 'refused');
    assert.deepEqual((await markedLines(page, 'deform')).map((m) => m.line), [29], 'the marker is at line 29 of deform.glsl');
    assert.match((await markedLines(page, 'deform'))[0].title, /missingName/);
    assert.deepEqual(await markedLines(page, 'lighting'), [], 'lighting.glsl is clean now');
    assert.ok((await listedErrors(page)).every((e) => e.file === 'deform' && e.line === 29));
    assert.equal((await shaderDoc(server)).version, 1, 'still the lecture\'s shader');
    assert.ok((await framePng(server, 1.5)).equals(before), 'and the same frame');
  }, { path: `/?room=${ROOM}`, beforeLoad: english });
});

test('a preset goes live: the server\'s frames change, toon leaves few shades', { timeout: scaled(180000) }, async (t) => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page);
    await waitForPanel(page, 'live');
    // A still, white, per-fragment scene without the light's marker: what is left is the lighting.
    await patchJson(`${server.url}/api/rooms/${ROOM}/params`, {
      texture: 'white', shading: 'fragment', light: { marker: false }, animation: { playing: false },
    });
    const lecture = shades(await framePng(server, 1));
    await until(async () => (await viewPixels(page)).mean > 5, 'the still scene in #view');
    await page.waitForTimeout(500);
    const viewBefore = await viewPixels(page);

    await page.locator('#shader-preset').selectOption('toon');
    await page.locator('#shader-preset-load').click();
    const { SHADER_PRESETS } = await import('../../web_client/js/shader-presets.js');
    const toon = SHADER_PRESETS.find((p) => p.id === 'toon');
    assert.equal(await editorText(page, 'lighting'), toon.lighting, 'the preset fills the lighting editor');
    await page.locator('#shader-apply').click();
    const applied = await waitForPanel(page, 'applied');
    assert.equal(applied.version, 2);
    const doc = await shaderDoc(server);
    assert.equal(doc.lighting.origin, 'room');
    assert.equal(doc.lighting.source, toon.lighting);

    const after = shades(await framePng(server, 1));
    t.diagnostic(`90% of the scene's pixels: ${lecture.colours} colours with the lecture's shader, ${after.colours} with toon`);
    assert.ok(lecture.sceneShare > 0.05, `the scene fills ${lecture.sceneShare} of the picture`);
    // Measured: 90% of the lecture's per-fragment Phong takes about 150 colours, toon's 4.
    assert.ok(after.colours <= 12, `toon: 90% of the scene's pixels in ${after.colours} colours (lecture: ${lecture.colours})`);
    assert.ok(lecture.colours >= 5 * after.colours, `the lecture's shading takes ${lecture.colours} colours, toon ${after.colours}`);
    // The page's own picture (the server's JPEG frames) changed too.
    await until(async () => signatureDistance(await viewPixels(page), viewBefore) > 2, 'the picture in #view to change', 20000);
  }, { path: `/?room=${ROOM}`, beforeLoad: english });
});

test('another viewer follows the room\'s shader, or is offered it over unapplied edits; Reset', { timeout: scaled(180000) }, async () => {
  await withSession(async ({ server, browser, page, pages }) => {
    const other = await browser.newPage();
    pages.push(other);
    await english(other);
    await other.goto(`${server.url}/?room=${ROOM}`);
    await Promise.all([waitForLive(page), waitForLive(other)]);
    await Promise.all([waitForPanel(page, 'live'), waitForPanel(other, 'live')]);
    const { SHADER_PRESETS } = await import('../../web_client/js/shader-presets.js');
    const preset = (id) => SHADER_PRESETS.find((p) => p.id === id);

    // The first tab applies rim light: the second, with no edits, shows it.
    await page.locator('#shader-preset').selectOption('rim');
    await page.locator('#shader-preset-load').click();
    await page.locator('#shader-apply').click();
    await waitForPanel(page, 'applied');
    await until(async () => (await editorText(other, 'lighting')) === preset('rim').lighting, 'the second tab to show rim light');
    const seen = await waitForPanel(other, 'live');
    assert.equal(seen.version, 2);
    assert.match(seen.status, /version 2, the room’s own/);

    // The second tab has unapplied edits when the first applies half-Lambert: they are kept,
    // and the room's version is offered.
    await typeAtEndOfLine(other, 'lighting', 1, ' (my note)');
    const mine = await editorText(other, 'lighting');
    await page.locator('#shader-preset').selectOption('half-lambert');
    await page.locator('#shader-preset-load').click();
    await page.locator('#shader-apply').click();
    await waitForPanel(page, 'applied');
    await until(() => other.locator('#shader-offer').isVisible(), 'the offer of the room\'s version');
    assert.match(await other.locator('#shader-offer').textContent(), /changed the room’s shader \(version 3\)/);
    assert.equal(await editorText(other, 'lighting'), mine, 'the edits are kept');
    await other.locator('#shader-load-room').click();
    assert.equal(await editorText(other, 'lighting'), preset('half-lambert').lighting);
    assert.ok(await other.locator('#shader-offer').isHidden());

    // Reset to the lecture's (after the confirmation): both tabs get the lecture's files.
    page.once('dialog', (dialog) => dialog.accept());
    await page.locator('#shader-reset').click();
    await waitForPanel(page, 'applied');
    const reset = await shaderDoc(server);
    assert.equal(reset.lighting.origin, 'lecture');
    assert.equal(reset.version, 4);
    assert.equal(await editorText(page, 'lighting'), reset.lighting.source);
    await until(async () => (await editorText(other, 'lighting')) === reset.lighting.source, 'the second tab back on the lecture\'s');
  }, { path: `/?room=${ROOM}`, beforeLoad: english });
});

test('keys: Tab indents, Shift+Tab unindents, Escape then Tab leaves; the difference; a preset\'s params', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForPanel(page, 'live');
    const ta = page.locator('#shader-text-lighting');
    await ta.focus();
    await page.keyboard.press('Control+Home');
    await page.keyboard.press('Tab');
    assert.ok((await editorText(page, 'lighting')).startsWith('  // The lecture'), 'Tab put two spaces in front');
    assert.equal(await page.evaluate(() => document.activeElement.id), 'shader-text-lighting', 'and kept the focus');
    await page.keyboard.press('Shift+Tab');
    assert.ok((await editorText(page, 'lighting')).startsWith('// The lecture'), 'Shift+Tab took them off');
    await page.keyboard.press('Escape');
    await page.keyboard.press('Tab');
    assert.notEqual(await page.evaluate(() => document.activeElement.id), 'shader-text-lighting', 'Escape, Tab: out of the box');
    assert.ok((await editorText(page, 'lighting')).startsWith('// The lecture'), 'and no indent typed');

    // The gutter keeps in step with the text: scrolled, and resized as with the handle.
    const offBy = () => page.evaluate(() => {
      const ta = document.querySelector('#shader-text-lighting');
      const style = getComputedStyle(ta);
      const line = parseFloat(style.lineHeight);
      const top = ta.getBoundingClientRect().top + parseFloat(style.paddingTop) - ta.scrollTop;
      return Math.max(...[...document.querySelectorAll('#shader-file-lighting .code-line-number')]
        .map((n) => Math.abs(n.getBoundingClientRect().top - (top + (Number(n.dataset.line) - 1) * line))));
    });
    await ta.evaluate((el) => { el.scrollTop = 200; });
    await until(async () => (await offBy()) < 0.5, 'the gutter to follow the scroll');
    await ta.evaluate((el) => { el.style.height = '9rem'; el.scrollTop = el.scrollHeight; });
    await until(async () => (await offBy()) < 0.5, 'the gutter to follow a resize');
    assert.ok(await ta.evaluate((el) => el.scrollTop > 200), 'scrolled further in the smaller box');
    const heights = await page.evaluate(() => [document.querySelector('#shader-text-lighting'),
      document.querySelector('#shader-file-lighting .code-gutter-clip')].map((el) => el.getBoundingClientRect().height));
    assert.ok(Math.abs(heights[0] - heights[1]) < 1, `the gutter is as tall as the box, not as its text (${heights})`);

    // The difference: a changed line is shown removed and added, marked by sign, not only colour.
    await typeAtEndOfLine(page, 'lighting', 5, ' // mine');
    await page.locator('#shader-diff-toggle').click();
    await until(() => page.locator('#shader-diff .diff-add').count(), 'the difference');
    const diff = await page.evaluate(() => ({
      summary: document.querySelector('#shader-diff .diff-summary').textContent,
      changed: [...document.querySelectorAll('#shader-diff .diff-add, #shader-diff .diff-del')].map((l) => l.textContent),
    }));
    assert.match(diff.summary, /lines added 1, removed 1/);
    assert.deepEqual(diff.changed, ['5−removed: precision highp float;', '5+added: precision highp float; // mine']);

    // A preset that is a parameter too: per-fragment's Apply also sets shading to "fragment".
    assert.equal((await getJson(`${server.url}/api/params`)).shading, 'vertex');
    await page.locator('#shader-preset').selectOption('per-fragment');
    assert.match(await page.locator('#shader-preset-hint').textContent(), /Apply also sets shading = "fragment"/);
    await page.locator('#shader-preset-load').click();
    await page.locator('#shader-apply').click();
    await waitForPanel(page, 'applied');
    await until(async () => (await getJson(`${server.url}/api/params`)).shading === 'fragment', 'shading "fragment" after the Apply');
  }, { beforeLoad: english });
});

test('without WebSockets the panel applies and is refused over REST (PUT), the same way', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await until(async () => (await page.evaluate(() => document.body.dataset.connection)) === 'mjpeg', 'the MJPEG fallback');
    await waitForPanel(page, 'live');
    await typeAtEndOfLine(page, 'lighting', 20, ' brightness = 1.0;');
    await page.keyboard.press('Control+Enter');
    await waitForPanel(page, 'refused');
    assert.deepEqual((await markedLines(page, 'lighting')).map((m) => m.line), [20]);
    const { SHADER_PRESETS } = await import('../../web_client/js/shader-presets.js');
    const lambert = SHADER_PRESETS.find((p) => p.id === 'lambert');
    await page.locator('#shader-preset').selectOption('lambert');
    await page.locator('#shader-preset-load').click();
    await page.locator('#shader-apply').click();
    assert.equal((await waitForPanel(page, 'applied')).version, 2);
    assert.equal((await getJson(`${server.url}/api/shader`)).lighting.source, lambert.lighting);
    assert.deepEqual(await markedLines(page, 'lighting'), [], 'the markers went with the refusal');
  }, {
    beforeLoad: async (page) => {
      await english(page);
      await page.addInitScript(() => Object.defineProperty(window, 'WebSocket', { value: undefined, configurable: true, writable: true }));
    },
  });
});

test('a protected room takes the Apply with its token; locked by the teacher, the Apply is refused and says why', { timeout: scaled(120000) }, async () => {
  const ADMIN = 'e2e-Admin-Token-5c2e';
  const admin = (server, method, path, body) => fetch(server.url + path, {
    method,
    headers: { Authorization: `Bearer ${ADMIN}`, ...(body ? { 'Content-Type': 'application/json' } : {}) },
    body: body ? JSON.stringify(body) : undefined,
    signal: AbortSignal.timeout(scaled(10000)),
  });
  await withSession(async ({ server, page }) => {
    const made = await admin(server, 'POST', '/api/class/rooms', { prefix: 'lab', count: 1 });
    assert.equal(made.status, 201);
    const [{ name, token }] = (await made.json()).rooms;
    await page.evaluate(([room, t]) => sessionStorage.setItem(`litstream.token.${room}`, t), [name, token]);
    await page.goto(`${server.url}/?room=${name}`);
    await waitForLive(page);
    await waitForPanel(page, 'live');
    await page.locator('#shader-preset').selectOption('lambert');
    await page.locator('#shader-preset-load').click();
    await page.locator('#shader-apply').click();
    assert.equal((await waitForPanel(page, 'applied')).version, 2, 'the token\'s room takes it');

    assert.equal((await admin(server, 'POST', `/api/rooms/${name}/lock`)).status, 200);
    await page.locator('#shader-preset').selectOption('ambient');
    await page.locator('#shader-preset-load').click();
    await page.locator('#shader-apply').click();
    const refused = await waitForPanel(page, 'refused.why');
    assert.match(refused.status, /Not applied: .*locked by the teacher.*keeps drawing the last good shader \(version 2\)/);
    const kept = await getJson(`${server.url}/api/rooms/${name}/shader`);
    assert.equal(kept.version, 2);
    assert.equal(kept.lighting.origin, 'room');
  }, { serverEnv: { LITSTREAM_ADMIN_TOKEN: ADMIN }, beforeLoad: english });
});

test('the watchdog\'s fallback shows in the panel, and the editors go back to the lecture\'s', { timeout: scaled(180000) }, async () => {
  // With the cost check off (and the probe's deadline far off: a loaded machine), a legal
  // shader of many times the lecture's cost per pixel goes live (as in
  // tests/integration/shader_probe_test.cpp); its per-fragment frames at 60 fps take far over
  // 4x the room's budget, and the watchdog puts the room back on the lecture's.
  const round = '    c = sin(c * 1.7 + vec3(float(i))) * cos(c.yzx * 2.3) + pow(abs(c), vec3(1.3));\n'
    + '    c = normalize(c + exp(-c * c)) * inversesqrt(dot(c, c) + 1.0);\n';
  const expensive = 'precision highp float;\nuniform vec3 uAmbientLightColor;\n'
    + 'vec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n  vec3 c = normalEye;\n'
    + `  for (int i = 0; i < 64; i++) {\n${round.repeat(2)}  }\n  return uAmbientLightColor + 0.1 * c;\n}\n`;
  await withSession(async ({ server, page }) => {
    await waitForLive(page);
    await waitForPanel(page, 'live');
    const lecture = await editorText(page, 'lighting');
    await patchJson(`${server.url}/api/rooms/${ROOM}/params`, { shading: 'fragment', stream: { fps: 60, width: 640, height: 480 } });
    await page.locator('#shader-text-lighting').fill(expensive);
    await page.locator('#shader-apply').click();
    await waitForPanel(page, 'applied', 'the expensive shader to go live');
    await until(() => page.locator('#shader-fallback').isVisible(), 'the watchdog\'s note', 60000);
    assert.match(await page.locator('#shader-fallback').textContent(),
      /The watchdog put the room back on the lecture’s shader: the room's shader made 3 frames in a row take \d+ ms or more/);
    const back = await waitForPanel(page, 'live');
    assert.equal(back.version, 3);
    assert.match(back.status, /the lecture’s/);
    assert.equal(await editorText(page, 'lighting'), lecture, 'the editor holds the lecture\'s file again');
  }, { path: `/?room=${ROOM}`, serverArgs: ['--shader-cost-factor', '0', '--shader-probe-timeout', String(Math.round(scaled(20)))], beforeLoad: english });
});

// typing: the viewport while the editor has the caret (a phone's keyboard takes the rest).
for (const { name, viewport, typing } of [
  { name: '1366x768', viewport: { width: 1366, height: 768 }, typing: { width: 1366, height: 768 } },
  { name: 'a phone (390x844)', viewport: { width: 390, height: 844 }, typing: { width: 390, height: 520 } },
]) {
  test(`layout at ${name}: the panel beside or under the picture, never over it`, { timeout: scaled(90000) }, async () => {
    await withSession(async ({ page }) => {
      await waitForPanel(page, 'live');
      const box = (sel) => page.locator(sel).boundingBox();
      const [view, shader] = [await box('#view'), await box('#shader-panel')];
      const overlap = !(shader.x >= view.x + view.width || shader.x + shader.width <= view.x
        || shader.y >= view.y + view.height || shader.y + shader.height <= view.y);
      assert.ok(!overlap, `the panel ${JSON.stringify(shader)} and the picture ${JSON.stringify(view)} do not overlap`);
      const editor = await box('#shader-text-lighting');
      assert.ok(editor.width >= Math.min(300, 0.7 * viewport.width), `the editor is ${editor.width} px wide`);
      assert.equal(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), true, 'no sideways scrolling of the page');
      // In use (the caret in it, a phone's keyboard up), the whole editor is in sight below the
      // picture, which stays in sight too (smaller, on a phone).
      await page.locator('#shader-text-lighting').focus();
      await page.setViewportSize(typing);
      await page.locator('#shader-text-lighting').evaluate((el) => el.scrollIntoView({ block: 'end' }));
      const seen = await page.evaluate(() => {
        const r = document.querySelector('#shader-text-lighting').getBoundingClientRect();
        const at = (y) => document.elementFromPoint(r.left + r.width / 2, y)?.id;
        return { top: at(r.top + 4), bottom: at(Math.min(window.innerHeight, r.bottom) - 4), fits: r.top >= -1 && r.bottom <= window.innerHeight + 1 };
      });
      assert.deepEqual(seen, { top: 'shader-text-lighting', bottom: 'shader-text-lighting', fits: true },
        'the editor shows whole, nothing over it');
      const picture = await page.evaluate(() => {
        const r = document.querySelector('#view').getBoundingClientRect();
        return { height: r.height, inSight: r.top >= -1 && r.bottom <= window.innerHeight + 1 };
      });
      assert.ok(picture.inSight && picture.height > 80, `and the picture is in sight (${JSON.stringify(picture)})`);
    }, { viewport, beforeLoad: english });
  });
}
