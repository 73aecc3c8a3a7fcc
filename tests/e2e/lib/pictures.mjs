// Pictures in the tests' own hands: a PNG decoder (8-bit RGB or RGBA, not interlaced, as the
// server and Chromium write them) and the two figures a browser-drawn frame is held to, the
// share of pixels within 3/255 in every channel and the PSNR, computed here from raw pixels,
// apart from the page's own compare code so that a bug there cannot hide a mismatch.

import { inflateSync } from 'node:zlib';
import assert from 'node:assert/strict';

/** {width, height, rgba: Uint8Array} of a PNG file's bytes. */
export function decodePng(bytes) {
  const buf = Buffer.from(bytes);
  assert.equal(buf.subarray(0, 8).toString('hex'), '89504e470d0a1a0a', 'PNG signature');
  let width = 0;
  let height = 0;
  let channels = 0;
  const idat = [];
  for (let at = 8; at + 8 <= buf.length;) {
    const length = buf.readUInt32BE(at);
    const type = buf.toString('latin1', at + 4, at + 8);
    const body = buf.subarray(at + 8, at + 8 + length);
    if (type === 'IHDR') {
      width = body.readUInt32BE(0);
      height = body.readUInt32BE(4);
      const [depth, colour, , , interlace] = body.subarray(8, 13);
      assert.equal(depth, 8, 'an 8-bit PNG');
      assert.equal(interlace, 0, 'not interlaced');
      channels = { 2: 3, 6: 4 }[colour];
      assert.ok(channels, `PNG colour type ${colour} (RGB or RGBA expected)`);
    } else if (type === 'IDAT') {
      idat.push(body);
    } else if (type === 'IEND') {
      break;
    }
    at += 12 + length;
  }
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = new Uint8Array(stride * height);
  for (let y = 0; y < height; y++) {
    const filter = raw[y * (stride + 1)];
    const line = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; x++) {
      const a = x >= channels ? out[y * stride + x - channels] : 0;
      const b = y > 0 ? out[(y - 1) * stride + x] : 0;
      const c = x >= channels && y > 0 ? out[(y - 1) * stride + x - channels] : 0;
      let v = line[x];
      if (filter === 1) v += a;
      else if (filter === 2) v += b;
      else if (filter === 3) v += (a + b) >> 1;
      else if (filter === 4) {
        const p = a + b - c;
        const pa = Math.abs(p - a);
        const pb = Math.abs(p - b);
        const pc = Math.abs(p - c);
        v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
      } else assert.equal(filter, 0, `PNG filter ${filter}`);
      out[y * stride + x] = v & 0xff;
    }
  }
  if (channels === 4) return { width, height, rgba: out };
  const rgba = new Uint8Array(width * height * 4);
  for (let p = 0; p < width * height; p++) {
    rgba.set(out.subarray(p * 3, p * 3 + 3), p * 4);
    rgba[p * 4 + 3] = 255;
  }
  return { width, height, rgba };
}

/**
 * How close picture `a` is to `b` (RGBA, same size; RGB compared): {within: share of pixels
 * within `tolerance` in every channel, psnr (dB over RGB, Infinity when equal), maxDiff, worst:
 * [x, y] of the largest difference}.
 */
export function closeness(a, b, width, height, tolerance = 3) {
  assert.equal(a.length, width * height * 4, 'first picture size');
  assert.equal(b.length, width * height * 4, 'second picture size');
  let within = 0;
  let squares = 0;
  let maxDiff = 0;
  let worst = [0, 0];
  for (let p = 0; p < width * height; p++) {
    let d = 0;
    for (let c = 0; c < 3; c++) {
      const e = a[p * 4 + c] - b[p * 4 + c];
      squares += e * e;
      d = Math.max(d, Math.abs(e));
    }
    if (d <= tolerance) within += 1;
    if (d > maxDiff) {
      maxDiff = d;
      worst = [p % width, Math.floor(p / width)];
    }
  }
  const mse = squares / (3 * width * height);
  return { within: within / (width * height), psnr: mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse), maxDiff, worst };
}

/** The RGBA pixels of the page's #view canvas, as drawn. */
export async function viewRgba(page) {
  const { width, height, base64 } = await page.evaluate(() => {
    const c = document.querySelector('#view');
    const { data } = c.getContext('2d').getImageData(0, 0, c.width, c.height);
    let s = '';
    for (let i = 0; i < data.length; i += 0x8000) s += String.fromCharCode.apply(null, data.subarray(i, i + 0x8000));
    return { width: c.width, height: c.height, base64: btoa(s) };
  });
  return { width, height, rgba: new Uint8Array(Buffer.from(base64, 'base64')) };
}
