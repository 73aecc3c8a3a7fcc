// What every browser test needs: the real litstream server (LITSTREAM_BINARY, on 127.0.0.1
// with a port of its choosing), Debian's headless Chromium with a fresh context, the page
// with its uncaught errors collected, and bounded waits. Nothing here stands in for a part.

import { spawn } from 'node:child_process';
import { createInterface } from 'node:readline';
import { after } from 'node:test';
import assert from 'node:assert/strict';

let chromium;
try {
  ({ chromium } = await import('playwright-core'));
} catch (err) {
  throw new Error(`playwright-core is not installed: run "npm ci" in tests/e2e (scripts/test.sh does). ${err.message}`);
}

export const CHROMIUM = process.env.LITSTREAM_CHROMIUM || '/usr/bin/chromium';
const CHROMIUM_ARGS = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
  '--disable-background-networking', '--disable-component-update', '--disable-sync'];
// WebGL 2 with no GPU: ANGLE on SwiftShader, which Chromium no longer falls back to by itself
// without the "unsafe" switch. Only the suites that draw in the browser ask for it.
export const WEBGL_ARGS = ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'];

// Sanitizer builds run the server several times slower (scripts/sanitize.sh sets the factor):
// every wait here is that much longer there, and so is every limit a test gives as scaled(ms).
const SLOWDOWN = Math.max(1, Number(process.env.LITSTREAM_TEST_SLOWDOWN) || 1);
export const scaled = (ms) => ms * SLOWDOWN;

export function binary() {
  const bin = process.env.LITSTREAM_BINARY;
  assert.ok(bin, 'LITSTREAM_BINARY must name the litstream binary (ctest sets it)');
  return bin;
}

/**
 * Starts `litstream serve --host 127.0.0.1 --port PORT` and waits (bounded) for its
 * "listening on http://H:P" line (`env`: more environment, e.g. LITSTREAM_ADMIN_TOKEN).
 * Returns {url, port, stop(), exited, log()}.
 */
export async function startServer({ port = 0, timeoutMs = 30000, args = [], env = {} } = {}) {
  const proc = spawn(binary(), ['serve', '--host', '127.0.0.1', '--port', String(port), ...args], {
    stdio: ['ignore', 'pipe', 'pipe'],
    // Debug lines too (a failed handshake, a refused request): a failed test shows their tail.
    env: { LITSTREAM_LOG: 'debug', ...process.env, ...env },
  });
  const stderr = [];
  proc.stderr.setEncoding('utf8');
  proc.stderr.on('data', (chunk) => {
    stderr.push(chunk);
    if (stderr.length > 400) stderr.splice(0, stderr.length - 400);
  });
  const exited = new Promise((resolve) => proc.once('exit', (code, signal) => resolve({ code, signal })));
  const lines = createInterface({ input: proc.stdout });
  timeoutMs = scaled(timeoutMs);
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => {
      proc.kill('SIGKILL');
      reject(new Error(`no "listening on" line within ${timeoutMs} ms; stderr:\n${stderr.join('')}`));
    }, timeoutMs);
    lines.on('line', (line) => {
      const m = /listening on (http:\/\/\S+)/.exec(line);
      if (m) {
        clearTimeout(timer);
        resolve(m[1].replace(/\/$/, ''));
      }
    });
    exited.then(({ code, signal }) => {
      clearTimeout(timer);
      reject(new Error(`server exited (code ${code}, signal ${signal}) before listening; stderr:\n${stderr.join('')}`));
    });
  });
  lines.on('line', () => {});  // keep draining stdout
  const { port: actualPort } = new URL(url);
  let stopped = null;
  return {
    url,
    port: Number(actualPort),
    exited,
    log: () => stderr.join(''),
    /**
     * SIGTERM, then SIGKILL if it has not exited within graceMs: far beyond the fraction of a
     * second it takes, so that only a hung server is killed. Resolves with the exit status.
     */
    stop(graceMs = scaled(20000)) {
      if (stopped) return stopped;
      stopped = (async () => {
        if (proc.exitCode !== null || proc.signalCode !== null) return exited;
        proc.kill('SIGTERM');
        const timer = setTimeout(() => proc.kill('SIGKILL'), graceMs);
        const status = await exited;
        clearTimeout(timer);
        return status;
      })();
      return stopped;
    },
  };
}

// One Chromium per test file and set of switches, started when a test first asks for it: every
// launchBrowser() is a new context of it, with its own cookies, storage and cache as a fresh
// profile has, for a fraction of a browser start's CPU (about 2.5 core-s a start here).
const browsers = new Map();  // the switches, as JSON -> Promise<Browser>
function sharedBrowser(args) {
  const key = JSON.stringify(args);
  if (!browsers.has(key)) {
    browsers.set(key, chromium.launch({ executablePath: CHROMIUM, headless: true, args: [...CHROMIUM_ARGS, ...args] }));
  }
  return browsers.get(key);
}
after(async () => {
  for (const browser of browsers.values()) await browser.then((b) => b.close()).catch(() => {});
});

/** A fresh browser context (plus Chromium switches `args`, e.g. WEBGL_ARGS). Returns {context, newPage(), close()}. */
export async function launchBrowser({ viewport = { width: 1280, height: 800 }, args = [] } = {}) {
  const context = await (await sharedBrowser(args)).newContext({ viewport, acceptDownloads: true });
  context.setDefaultTimeout(scaled(20000));
  return {
    context,
    /**
     * A new tab; its uncaught exceptions collect in page.errors, and what its network and
     * console said in page.events (shown when a test fails: a module that did not load, a
     * WebSocket that never opened).
     */
    async newPage() {
      const page = await context.newPage();
      page.errors = [];
      page.on('pageerror', (err) => page.errors.push(String(err && err.stack || err)));
      recordEvents(page);
      return page;
    },
    async close() {
      await context.close().catch(() => {});
    },
  };
}

// What a tab's console, network and WebSockets said, the last 60 events, each with its time.
function recordEvents(page) {
  const t0 = Date.now();
  page.events = [];
  const note = (what) => {
    page.events.push(`+${Date.now() - t0} ms ${what}`);
    if (page.events.length > 60) page.events.shift();
  };
  page.on('console', (msg) => { if (msg.type() !== 'log') note(`console.${msg.type()}: ${msg.text()}`); });
  page.on('requestfailed', (req) => note(`request failed: ${req.method()} ${req.url()}: ${req.failure()?.errorText}`));
  page.on('response', (res) => { if (res.status() >= 400) note(`HTTP ${res.status()}: ${res.request().method()} ${res.url()}`); });
  page.on('websocket', (ws) => {
    note(`WebSocket ${ws.url()}: opening`);
    ws.on('socketerror', (err) => note(`WebSocket error: ${err}`));
    ws.on('close', () => note('WebSocket closed'));
  });
  page.on('pageerror', (err) => note(`uncaught: ${err}`));
  page.on('load', () => note('load'));
  page.on('crash', () => note('the tab crashed'));
}

/** What each tab said (recordEvents), for a failed test's message. */
function pageEvents(pages) {
  return pages.map((p, i) => `--- tab ${i}: ${p.url()} ---\n${(p.events ?? []).join('\n') || '(nothing)'}`).join('\n');
}

/**
 * Runs body({server, browser, page}) with a fresh server, browser and page that has loaded the
 * client; afterwards asserts that the page threw no uncaught error and cleans everything up.
 */
export async function withSession(body, { path: pagePath = '/', viewport, beforeLoad, browserArgs, serverArgs, serverEnv } = {}) {
  const server = await startServer({ args: serverArgs, env: serverEnv });
  let browser;
  let status;
  const pages = [];
  try {
    browser = await launchBrowser({ viewport, args: browserArgs });
    const page = await browser.newPage();
    pages.push(page);
    if (beforeLoad) await beforeLoad(page);
    await page.goto(server.url + pagePath);
    await body({ server, browser, page, pages });
    for (const p of pages) assert.deepEqual(p.errors, [], 'uncaught errors in the page');
  } catch (err) {
    err.message += `\n${pageEvents(pages)}\n--- server stderr (tail) ---\n${server.log().slice(-4000)}`;
    throw err;
  } finally {
    if (browser) await browser.close();
    status = await server.stop();
  }
  // The body passed; a crash or a sanitizer report in the server shows only in its exit status.
  assert.equal(status.code, 0,
    `the server exits 0 on SIGTERM (got ${JSON.stringify(status)}); stderr:\n${server.log().slice(-4000)}`);
}

/**
 * Polls fn until it returns a truthy value (returned) or timeoutMs passes (throws with what);
 * the limit is scaled by LITSTREAM_TEST_SLOWDOWN.
 */
export async function until(fn, what, timeoutMs = 20000, intervalMs = 100) {
  timeoutMs = scaled(timeoutMs);
  const deadline = Date.now() + timeoutMs;
  let last;
  for (;;) {
    try {
      last = await fn();
      if (last) return last;
    } catch (err) {
      last = err;
    }
    if (Date.now() > deadline) throw new Error(`timed out after ${timeoutMs} ms waiting for ${what}; last: ${String(last)}`);
    await new Promise((r) => setTimeout(r, intervalMs));
  }
}

export async function getJson(url) {
  const res = await fetch(url, { signal: AbortSignal.timeout(scaled(10000)) });
  assert.equal(res.status, 200, `GET ${url}`);
  return res.json();
}

export async function patchJson(url, patch) {
  const res = await fetch(url, {
    method: 'PATCH',
    headers: { 'Content-Type': 'application/merge-patch+json' },
    body: JSON.stringify(patch),
    signal: AbortSignal.timeout(scaled(10000)),
  });
  const body = await res.json();
  assert.equal(res.status, 200, `PATCH ${url}: ${JSON.stringify(body)}`);
  return body;
}

/** How many frames the page has drawn into #view. */
export function framesDrawn(page) {
  return page.evaluate(() => Number(document.querySelector('#view').dataset.frames || 0));
}

export async function waitForFrames(page, count, timeoutMs = 20000) {
  const start = await framesDrawn(page);
  await until(async () => (await framesDrawn(page)) >= start + count, `${count} more frames in #view`, timeoutMs);
}

/** The params version the page was last told about (NaN before the first). */
export function knownVersion(page) {
  return page.evaluate(() => Number(document.querySelector('#stat-version').textContent));
}

/**
 * Waits until the page has been told of a params version above `after` (when given: the
 * version before a change, so that the change's own broadcast has arrived) and #view shows a
 * frame rendered with at least that version.
 */
export async function waitForCurrentFrame(page, { after = -Infinity, timeoutMs = 20000 } = {}) {
  await until(() => page.evaluate((floor) => {
    const known = Number(document.querySelector('#stat-version').textContent);
    const drawn = Number(document.querySelector('#view').dataset.version);
    return Number.isFinite(known) && known > floor && Number.isFinite(drawn) && drawn >= known;
  }, after), `a frame rendered with a params version above ${after}`, timeoutMs);
}

/**
 * What #view shows: mean luminance (0…255), its 95th percentile, the share of pixels brighter
 * than `bright`, and a coarse 16×12 signature of the picture to tell frames apart.
 */
export function viewPixels(page, bright = 128) {
  return page.evaluate((threshold) => {
    const c = document.querySelector('#view');
    const { data, width, height } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    const hist = new Uint32Array(256);
    const cells = new Float64Array(16 * 12);
    const counts = new Uint32Array(16 * 12);
    let sum = 0;
    let brightCount = 0;
    for (let y = 0; y < height; y++) {
      for (let x = 0; x < width; x++) {
        const i = (y * width + x) * 4;
        const l = 0.2126 * data[i] + 0.7152 * data[i + 1] + 0.0722 * data[i + 2];
        sum += l;
        hist[Math.min(255, Math.round(l))] += 1;
        if (l > threshold) brightCount += 1;
        const cell = Math.floor((y * 12) / height) * 16 + Math.floor((x * 16) / width);
        cells[cell] += l;
        counts[cell] += 1;
      }
    }
    const n = width * height;
    let acc = 0;
    let p95 = 255;
    for (let v = 0; v < 256; v++) {
      acc += hist[v];
      if (acc >= 0.95 * n) { p95 = v; break; }
    }
    return {
      width, height, mean: sum / n, p95, brightShare: brightCount / n,
      signature: Array.from(cells, (s, i) => s / Math.max(1, counts[i])),
    };
  }, bright);
}

/** Mean absolute difference of two signatures (0…255). */
export function signatureDistance(a, b) {
  return a.signature.reduce((s, v, i) => s + Math.abs(v - b.signature[i]), 0) / a.signature.length;
}

/** The page's connection state: connecting | live | reconnecting | waiting | mjpeg | offline. */
export function connectionState(page) {
  return page.evaluate(() => document.body.dataset.connection);
}

/** Waits until the page's WebSocket is open ("live"); a timeout names the state it was in. */
export async function waitForLive(page, what = 'the page to be live', timeoutMs = 20000) {
  let state;
  await until(async () => (state = await connectionState(page)) === 'live', what, timeoutMs)
    .catch((err) => {
      err.message += ` (its link state: ${state ?? 'none: the page did not start'})`;
      throw err;
    });
}

/** Every leaf of a JSON Schema's "properties" tree: [{path, schema}]. */
export function schemaLeaves(schema, prefix = '') {
  return Object.entries(schema.properties ?? {}).flatMap(([key, node]) => {
    const p = prefix ? `${prefix}.${key}` : key;
    return node && node.type === 'object' && node.properties ? schemaLeaves(node, p) : [{ path: p, schema: node }];
  });
}

export function getPath(doc, dotted) {
  return dotted.split('.').reduce((node, key) => (node == null ? undefined : node[key]), doc);
}

/** Sets a control's value as a user would (fill for inputs and colours, select for selects). */
export async function setControl(page, param, value) {
  const locator = page.locator(`[data-param="${param}"]`).last();
  const tag = await locator.evaluate((el) => `${el.tagName}:${el.type}`);
  if (tag.startsWith('SELECT')) await locator.selectOption(JSON.stringify(value));
  else if (tag === 'INPUT:checkbox') await locator.setChecked(Boolean(value));
  else await locator.fill(String(value));
}
