// Takes the web client's screenshot (docs/web-client.md) against the real server:
//   LITSTREAM_BINARY=build/litstream node tests/e2e/tools/screenshot.mjs docs/web_client.png [1280x800] [lang]
// Japanese labels need a Japanese font on the machine (e.g. Debian's fonts-ipafont-gothic).

import { launchBrowser, startServer, until, waitForFrames, connectionState } from '../lib/harness.mjs';

const [out = 'docs/web_client.png', size = '1280x800', lang = 'both'] = process.argv.slice(2);
const [width, height] = size.split('x').map(Number);
const server = await startServer();
const browser = await launchBrowser({ viewport: { width, height } });
try {
  const page = await browser.newPage();
  await page.addInitScript((l) => localStorage.setItem('litstream.lang', l), lang);
  await page.goto(`${server.url}/`);
  await until(async () => (await connectionState(page)) === 'live', 'the page to be live');
  // A change, so that the latency reads a real number, then the lecture's highlight step.
  await page.locator('[data-preset="fragment"]').click();
  await waitForFrames(page, 20);
  await page.locator('[data-preset="defaults"]').click();
  await waitForFrames(page, 30);
  await page.mouse.move(0, 0);
  await page.screenshot({ path: out });
  if (page.errors.length) throw new Error(page.errors.join('\n'));
  console.log(`wrote ${out} (${width}x${height}, ${lang})`);
} finally {
  await browser.close();
  await server.stop();
}
