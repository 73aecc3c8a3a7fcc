// The class drawn where it is cheapest, measured (docs/classroom.md#who-draws-the-class): a
// class of N rooms with one Chromium tab each, drawn by the server for a window, then switched
// to the browsers with one POST /api/class/render and measured again. Per phase it prints the
// server's cores busy (its own getrusage over exactly the window: GET /api/class/load), the
// whole machine's (/proc/stat: the rest is mostly Chromium), the rooms the server draws, and
// each page's frames drawn per second (#view's own count), so what limits it can be read off.
//   LITSTREAM_BINARY=build/litstream node tests/e2e/tools/class_render_measure.mjs \
//     [--rooms 30] [--seconds 10] [--json FILE]
// A long load: run it on a quiet machine, never beside the test suite.

import { readFile, writeFile } from 'node:fs/promises';
import { cpus } from 'node:os';
import { WEBGL_ARGS, connectionState, launchBrowser, startServer, until } from '../lib/harness.mjs';

const option = (name, fallback) => {
  const i = process.argv.indexOf(`--${name}`);
  return i > 0 && process.argv[i + 1] !== undefined ? process.argv[i + 1] : fallback;
};
const rooms = Number(option('rooms', 30));
const seconds = Number(option('seconds', 10));
const jsonFile = option('json', '');
if (!(rooms >= 1 && rooms <= 99 && seconds >= 5)) {
  console.error('usage: class_render_measure.mjs [--rooms 1..99] [--seconds >=5] [--json FILE]');
  process.exit(2);
}

const ADMIN = 'measure-Admin-1c9d';
// Tabs of one headless window draw on their own clocks: nothing throttled for being in the back.
const BROWSER_ARGS = [...WEBGL_ARGS, '--disable-background-timer-throttling', '--disable-renderer-backgrounding',
  '--disable-backgrounding-occluded-windows'];
const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

async function call(server, method, path, body) {
  const headers = { Authorization: `Bearer ${ADMIN}` };
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(server.url + path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const json = await res.json();
  if (res.status >= 400) throw new Error(`${method} ${path}: ${res.status} ${JSON.stringify(json)}`);
  return json;
}

/** The machine's busy and total CPU time so far (jiffies, every core). */
async function machineCpu() {
  const [, ...fields] = (await readFile('/proc/stat', 'utf8')).split('\n')[0].trim().split(/\s+/);
  const t = fields.map(Number);
  const idle = t[3] + (t[4] ?? 0);
  const total = t.slice(0, 8).reduce((a, b) => a + b, 0);
  return { busy: total - idle, total };
}

const framesOf = (pages) => Promise.all(pages.map((p) => p.evaluate(() => Number(document.querySelector('#view').dataset.frames || 0))));

/** One window of `seconds`: the server's and the machine's cores busy, and each page's fps. */
async function measure(server, pages, name) {
  await sleep(3000);  // settle after the switch
  await call(server, 'GET', '/api/class/load?class=m');  // the window's start for cores_busy
  const cpu0 = await machineCpu();
  const frames0 = await framesOf(pages);
  const t0 = performance.now();
  await sleep(seconds * 1000);
  const load = await call(server, 'GET', '/api/class/load?class=m');
  const frames1 = await framesOf(pages);
  const elapsed = (performance.now() - t0) / 1000;
  const cpu1 = await machineCpu();
  const pageFps = frames1.map((f, i) => (f - frames0[i]) / elapsed).sort((a, b) => a - b);
  const roomFps = load.rooms.map((r) => r.fps).sort((a, b) => a - b);
  const machine = ((cpu1.busy - cpu0.busy) / (cpu1.total - cpu0.total)) * cpus().length;
  const median = (v) => v[Math.floor(v.length / 2)];
  return {
    phase: name,
    server_cores_busy: load.cores_busy,
    server_window_s: load.window_s,
    machine_cores_busy: Math.round(machine * 100) / 100,
    cores: cpus().length,
    rooms_drawing: load.rooms_drawing,
    page_fps: { min: pageFps[0], median: median(pageFps), max: pageFps.at(-1) },
    room_fps: { min: roomFps[0], median: median(roomFps), max: roomFps.at(-1) },
    pages_at_29_fps: pageFps.filter((f) => f >= 29).length,
  };
}

const server = await startServer({
  args: ['--max-rooms', String(rooms + 1), '--max-viewers', String(rooms * 2 + 10)],
  env: { LITSTREAM_ADMIN_TOKEN: ADMIN },
});
const browser = await launchBrowser({ viewport: { width: 800, height: 700 }, args: BROWSER_ARGS });
const results = [];
try {
  await call(server, 'POST', '/api/class/rooms', { prefix: 'm', count: rooms });
  const pages = [];
  for (let i = 1; i <= rooms; ++i) {
    const page = await browser.newPage();
    await page.goto(`${server.url}/?room=m-${String(i).padStart(2, '0')}`);
    pages.push(page);
  }
  for (const page of pages) await until(async () => (await connectionState(page)) === 'live', 'every page live', 60000);
  results.push(await measure(server, pages, 'server'));

  await call(server, 'POST', '/api/class/render?class=m', { render: 'browser' });
  for (const page of pages) {
    await until(() => page.evaluate(() => document.querySelector('#view').dataset.drawnBy === 'browser'),
      'every page drawing in the browser', 120000);
  }
  results.push(await measure(server, pages, 'browser'));
  for (const page of pages) if (page.errors.length) throw new Error(page.errors.join('\n'));
} finally {
  await browser.close();
  await server.stop();
}

console.log(`${rooms} rooms, one Chromium tab each, ${seconds} s per phase, ${cpus().length} cores`);
console.log('phase    server cores  machine cores  rooms drawn by server  page fps min/median/max  pages >= 29 fps');
for (const r of results) {
  const f = r.page_fps;
  console.log(`${r.phase.padEnd(8)} ${String(r.server_cores_busy).padStart(12)}  ${String(r.machine_cores_busy).padStart(13)}  `
    + `${String(r.rooms_drawing).padStart(21)}  ${[f.min, f.median, f.max].map((v) => v.toFixed(1)).join(' / ').padStart(23)}  `
    + `${r.pages_at_29_fps}/${rooms}`);
}
if (jsonFile) await writeFile(jsonFile, `${JSON.stringify({ rooms, seconds, results }, null, 1)}\n`);
process.exit(0);
