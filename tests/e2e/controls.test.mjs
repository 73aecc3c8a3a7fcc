// The controls against the real server: built from /api/schema (one per parameter), a control
// change reaches /api/params, REST and other viewers' changes show in the controls, presets
// apply the lecture's steps, the language switch is remembered.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import {
  getJson, getPath, patchJson, schemaLeaves, setControl, until, withSession, scaled, waitForLive,
} from './lib/harness.mjs';

const live = (page) => waitForLive(page);
const near = (a, b) => Math.abs(a - b) < 1e-6;

test('every schema parameter has a control carrying data-param', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    const schema = await getJson(`${server.url}/api/schema`);
    const leaves = schemaLeaves(schema);
    assert.ok(leaves.length >= 10, 'the schema lists the parameters');
    for (const required of ['light.position', 'light.ambient', 'light.diffuse', 'light.specular',
      'material.shininess', 'shading', 'animation.playing', 'animation.speed', 'stream.width',
      'stream.height', 'stream.fps', 'stream.quality']) {
      assert.ok(leaves.some((l) => l.path === required), `schema has ${required}`);
    }
    await until(() => page.locator('[data-param]').count(), 'controls to be built');
    const params = await page.evaluate(() => [...document.querySelectorAll('[data-param]')].map((e) => e.dataset.param));
    for (const { path, schema: s } of leaves) {
      const own = params.includes(path);
      const parts = [0, 1, 2].every((i) => params.includes(`${path}.${i}`));
      assert.ok(own || parts, `a control for ${path}`);
      const widget = s['x-widget'];
      const tag = await page.locator(`[data-param="${own ? path : `${path}.0`}"]`).first()
        .evaluate((el) => (el.tagName === 'INPUT' ? el.type : el.tagName.toLowerCase()));
      const expected = { color: ['color'], slider: ['range', 'number'], toggle: ['checkbox'], select: ['select'], vec3: ['range', 'number'] }[widget];
      if (expected) assert.ok(expected.includes(tag), `${path} (${widget}) is a ${tag}`);
    }
    // Every control has a visible label in the chosen language.
    const unlabeled = await page.evaluate(() => [...document.querySelectorAll('input[data-param], select[data-param]')]
      .filter((el) => !(el.labels?.length || el.getAttribute('aria-label') || el.getAttribute('aria-labelledby')))
      .map((el) => el.dataset.param));
    assert.deepEqual(unlabeled, [], 'controls without a label');
  });
});

test('a control change reaches /api/params; a REST change shows in the control', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await live(page);
    await until(() => page.locator('[data-param="material.shininess"]').count(), 'the shininess control');

    // Page → server: number field, colour picker, select, toggle, one vector part.
    await setControl(page, 'material.shininess', 77);
    await setControl(page, 'light.diffuse', '#ff8000');
    await setControl(page, 'shading', 'fragment');
    await setControl(page, 'light.marker', false);
    await setControl(page, 'light.position.1', 6.5);
    const api = `${server.url}/api/params`;
    await until(async () => {
      const p = await getJson(api);
      return p.material.shininess === 77 && near(p.light.diffuse[0], 1) && near(p.light.diffuse[1], 128 / 255)
        && near(p.light.diffuse[2], 0) && p.shading === 'fragment' && p.light.marker === false
        && near(p.light.position[1], 6.5);
    }, 'the control changes to reach /api/params');

    // Server → page: a REST merge patch from someone else moves the controls.
    await patchJson(api, { material: { shininess: 12 }, light: { ambient: [0.5, 0.25, 1] }, shading: 'vertex' });
    await until(async () => {
      const shininess = await page.locator('[data-param="material.shininess"]').last().inputValue();
      const ambient = await page.locator('[data-param="light.ambient"]').inputValue();
      const shading = await page.locator('[data-param="shading"]').inputValue();
      return shininess === '12' && ambient === '#8040ff' && shading === '"vertex"';
    }, 'the REST change to show in the controls');
  });
});

test('a change in one browser shows in a second one, and a drag is coalesced', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, browser, page, pages }) => {
    const second = await browser.newPage();
    pages.push(second);
    await second.goto(server.url + '/');
    await live(page);
    await live(second);

    // The drag happens in the tab in front, as a user's does: a tab behind gets its input
    // events at the throttled frame rate of a hidden page (about one a second here).
    await page.bringToFront();
    // Count the patches the first page sends while its slider is dragged across.
    await page.evaluate(() => {
      window.__patches = 0;
      const send = WebSocket.prototype.send;
      WebSocket.prototype.send = function patched(data) {
        if (typeof data === 'string' && data.includes('"params"')) window.__patches += 1;
        return send.call(this, data);
      };
    });
    const slider = page.locator('input[type="range"][data-param="material.shininess"]');
    await slider.scrollIntoViewIfNeeded();
    const box = await slider.boundingBox();
    await page.mouse.move(box.x + 2, box.y + box.height / 2);
    await page.mouse.down();
    for (let i = 1; i <= 60; i++) await page.mouse.move(box.x + 2 + (box.width - 4) * (i / 60), box.y + box.height / 2);
    await page.mouse.up();
    const sent = await page.evaluate(() => window.__patches);
    // How many a drag sends depends on how fast the steps come against the server's answers (a
    // loaded machine answers each step before the next): at most one a step.
    assert.ok(sent >= 1 && sent <= 60, `60 drag steps sent ${sent} patches`);

    const api = `${server.url}/api/params`;
    const final = await until(async () => {
      const p = await getJson(api);
      return p.material.shininess > 400 ? p.material.shininess : null;
    }, 'the drag to reach the server');
    await until(async () => Number(await second.locator('[data-param="material.shininess"]').last().inputValue()) === final,
      'the second browser to show the dragged value');
    // And the dragging page was not pulled back by its own broadcasts.
    assert.equal(Number(await page.locator('[data-param="material.shininess"]').last().inputValue()), final);

    // Coalescing, however fast the machine: 60 changes in one task (faster than any answer
    // can come) go out as one patch with the last value, or two if one was in flight.
    const burst = await page.evaluate(() => {
      window.__patches = 0;
      // The number field beside the slider (the slider's scale is not linear).
      const field = [...document.querySelectorAll('[data-param="material.shininess"]')].at(-1);
      for (let i = 1; i <= 60; i++) {
        field.value = String(100 + i);
        field.dispatchEvent(new Event('input', { bubbles: true }));
      }
      return field.value;
    });
    await until(async () => (await getJson(api)).material.shininess === Number(burst), 'the burst to reach the server');
    const burstSent = await page.evaluate(() => window.__patches);
    assert.ok(burstSent >= 1 && burstSent <= 2, `60 changes in one task sent ${burstSent} patches`);
  });
});

test('presets apply the lecture steps', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await live(page);
    const api = `${server.url}/api/params`;
    const schema = await getJson(`${server.url}/api/schema`);
    const def = (p) => getPath(schema, p.split('.').join('.properties.').replace(/^/, 'properties.')).default;
    const press = async (id) => {
      await page.locator(`[data-preset="${id}"]`).click();
      await until(() => page.locator(`[data-preset="${id}"]`).getAttribute('aria-pressed').then((v) => v === 'true'),
        `preset ${id} to show as active`);
      return getJson(api);
    };
    let p = await press('specular');
    assert.deepEqual(p.light.ambient, [0, 0, 0]);
    assert.deepEqual(p.light.diffuse, [0, 0, 0]);
    assert.deepEqual(p.light.specular, def('light.specular'));
    p = await press('shiny-high');
    assert.ok(p.material.shininess > def('material.shininess'));
    assert.deepEqual(p.light.diffuse, [0, 0, 0], 'shininess presets leave the lights alone');
    p = await press('fragment');
    assert.equal(p.shading, 'fragment');
    p = await press('ambient');
    assert.deepEqual(p.light.diffuse, [0, 0, 0]);
    assert.deepEqual(p.light.specular, [0, 0, 0]);
    assert.ok(Math.max(...p.light.ambient) > 0);
    p = await press('defaults');
    for (const path of ['light.ambient', 'light.diffuse', 'light.specular', 'material.shininess', 'shading']) {
      assert.deepEqual(getPath(p, path), def(path), `defaults restore ${path}`);
    }
  });
});

test('labels switch between Japanese and English and the choice is remembered', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ page }) => {
    const label = page.locator('.control[data-path="light.ambient"] .control-label');
    await until(() => label.count(), 'the ambient control');
    await page.locator('[data-lang="ja"]').click();
    assert.equal((await label.textContent()).trim(), '環境光');
    await page.locator('[data-lang="en"]').click();
    assert.equal((await label.textContent()).trim(), 'Ambient light');
    await page.reload();
    await until(() => label.count(), 'the ambient control after a reload');
    assert.equal((await label.textContent()).trim(), 'Ambient light');
    assert.equal(await page.locator('[data-lang="en"]').getAttribute('aria-pressed'), 'true');
  });
});

test('the play/pause button and the Space key pause and resume the animation', { timeout: scaled(120000) }, async () => {
  await withSession(async ({ server, page }) => {
    await live(page);
    const api = `${server.url}/api/params`;
    const button = page.locator('#btn-play');
    await until(() => button.isVisible(), 'the play/pause button');
    await button.click();
    await until(async () => (await getJson(api)).animation.playing === false, 'the button to pause the animation');
    await until(() => page.locator('#paused-badge').isVisible(), 'the paused badge');
    assert.equal(await button.getAttribute('aria-pressed'), 'true');
    assert.equal(await page.locator('#btn-play .icon-play').isVisible(), true, 'the play icon shows while paused');
    assert.equal(await page.locator('[data-param="animation.playing"]').isChecked(), false, 'the toggle follows');
    await page.locator('#view').focus();
    await page.keyboard.press('Space');
    await until(async () => (await getJson(api)).animation.playing === true, 'Space on the view to resume');
    await until(() => page.locator('#paused-badge').isHidden(), 'the paused badge to go');
  });
});
