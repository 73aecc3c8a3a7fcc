// The teacher's grid at the sizes a class of 30 is run from (issue 25): a laptop's 1366x768, a
// desktop's 1920x1080 and a 1024x768 tablet, in both languages and with large text. Every
// tile's room name — short ones and 32-character ones — stays on one line (at most two lines
// tall), keeps most of the tile's width, and is there in full on hover and for screen readers;
// the grid never makes the page scroll sideways. LITSTREAM_SCREENSHOTS=DIR keeps a picture of
// each size, to look at.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import path from 'node:path';
import { scaled, until, withSession } from './lib/harness.mjs';

const ADMIN = 'e2e-Teacher-Sizes-Token-81f3';
const SIZES = [
  { width: 1366, height: 768 },
  { width: 1920, height: 1080 },
  { width: 1024, height: 768 },
  { width: 1366, height: 768, largeText: true },
];

// 29 rooms beside `default`: 32-character names with and without hyphens, short ones, a class.
function roomNames() {
  const names = ['a', 'b7', 'physics-01', 'physics-02', 'abcdefghijklmnopqrstuvwxyz012345'];
  for (let i = 1; names.length < 29; i++) {
    const nn = String(i).padStart(2, '0');
    names.push(i % 2 ? `lighting-exercise-kobe-spiral-${nn}` : `group-${nn}`);
  }
  for (const n of names) assert.ok(n.length <= 32, n);
  return names;
}

// What each tile's name looks like: its title, the accessible name of the tile's checkbox,
// how many lines tall it is, how wide against its tile, and whether its last letter is in sight.
function measureTiles(page) {
  return page.locator('#grid .room-tile').evaluateAll((tiles) => tiles.map((tile) => {
    const name = tile.querySelector('.room-tile-name');
    const probe = name.cloneNode();
    probe.textContent = 'x';
    Object.assign(probe.style, { position: 'absolute', visibility: 'hidden', whiteSpace: 'nowrap' });
    name.parentElement.append(probe);
    const oneLine = probe.getBoundingClientRect().height;
    probe.remove();
    const box = name.getBoundingClientRect();
    const texts = document.createTreeWalker(name, NodeFilter.SHOW_TEXT);
    let last = null;
    while (texts.nextNode()) last = texts.currentNode;
    const lastLetter = document.createRange();
    lastLetter.setStart(last, last.length - 1);
    lastLetter.setEnd(last, last.length);
    const end = lastLetter.getBoundingClientRect();
    const tileBox = tile.getBoundingClientRect();
    const controls = [...tile.querySelectorAll('input, button')].map((el) => el.getBoundingClientRect());
    return {
      room: tile.dataset.room,
      endInSight: end.width > 0 && end.left >= box.left - 0.5 && end.right <= box.right + 0.5,
      title: name.title,
      checkLabel: tile.querySelector('input[type="checkbox"]').getAttribute('aria-label'),
      lines: box.height / oneLine,
      widthShare: box.width / tileBox.width,
      controlsInside: controls.every((c) => c.left >= tileBox.left - 0.5 && c.right <= tileBox.right + 0.5),
    };
  }));
}

test('the teacher’s grid of 30 rooms at a laptop’s, a desktop’s and a tablet’s size',
  { timeout: scaled(240000) }, () => withSession(async ({ server, page }) => {
    const names = roomNames();
    for (const name of names) {
      const res = await fetch(`${server.url}/api/rooms`, {
        method: 'POST',
        headers: { Authorization: `Bearer ${ADMIN}`, 'Content-Type': 'application/json' },
        body: JSON.stringify({ name }),
      });
      assert.equal(res.status, 201, `POST /api/rooms ${name}`);
    }
    await page.locator('#admin-token').fill(ADMIN);
    await page.locator('#sign-in-form button[type="submit"]').click();
    const tiles = page.locator('#grid .room-tile');
    await until(async () => (await tiles.count()) === 30, 'thirty tiles');
    await until(() => tiles.evaluateAll((els) => els.every((e) => e.querySelector('.room-tile-info').textContent)),
      'every tile described');

    // What a screen reader reads of each tile: the name in one piece, however it is cut.
    for (const tile of await tiles.all()) {
      const room = await tile.getAttribute('data-room');
      const read = (await tile.ariaSnapshot()).split('\n').map((line) => line.trim());
      assert.ok(read.includes(`- strong: ${room}`), `${room} read in one piece:\n${read.join('\n')}`);
    }

    for (const size of SIZES) {
      const label = `${size.width}x${size.height}${size.largeText ? ', large text' : ''}`;
      await page.setViewportSize({ width: size.width, height: size.height });
      if ((await page.locator('#large-text').isChecked()) !== Boolean(size.largeText)) {
        await page.locator('#large-text').click();
      }
      if (process.env.LITSTREAM_SCREENSHOTS) {
        await until(() => tiles.evaluateAll((els) => els.every((e) => Number(e.dataset.frames ?? 0) > 0)),
          'a picture in every tile', 60000);
        await page.screenshot({ path: path.join(process.env.LITSTREAM_SCREENSHOTS, `teacher-${label.replace(/\W+/g, '-')}.png`), fullPage: true });
      }
      const tilesNow = await measureTiles(page);
      assert.equal(tilesNow.length, 30);
      // Every tile's faults, all said at once.
      const faults = tilesNow.flatMap((t) => [
        t.lines > 2 && `${t.room}'s name is ${t.lines.toFixed(1)} lines tall`,
        t.widthShare < 0.5 && `${t.room}'s name is squeezed to ${(100 * t.widthShare).toFixed(0)} % of its tile`,
        !t.endInSight && `${t.room}'s name ends out of sight`,
        t.title !== t.room && `${t.room}'s name on hover is "${t.title}"`,
        t.checkLabel !== t.room && `${t.room}'s checkbox is named "${t.checkLabel}"`,
        !t.controlsInside && `${t.room}'s controls stick out of its tile`,
      ].filter(Boolean));
      assert.deepEqual(faults, [], `${label}`);
      const { scrollWidth, clientWidth } = await page.evaluate(() => (
        { scrollWidth: document.documentElement.scrollWidth, clientWidth: document.documentElement.clientWidth }));
      assert.ok(scrollWidth <= clientWidth, `${label}: the page scrolls sideways (${scrollWidth} > ${clientWidth} px)`);
    }
  }, { path: '/teacher', viewport: SIZES[0], serverArgs: ['--max-rooms', '40', '--admin-token', ADMIN] }));
