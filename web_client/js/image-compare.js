// Two pictures of the same size compared pixel by pixel (RGB; alpha is not compared): the
// PSNR, the share of pixels off by more than a tolerance in any channel, and a difference
// image that shows where (grey: within the tolerance, brighter the larger; red: off). DOM-free.

export const TOLERANCE = 3;  // of 255, per channel

/**
 * @param {Uint8ClampedArray|Uint8Array} a  RGBA, width × height
 * @param {Uint8ClampedArray|Uint8Array} b  RGBA, the same size
 * @returns {{psnr: number, offShare: number, maxDiff: number, diff: Uint8ClampedArray}}
 *   psnr in dB (Infinity when identical); offShare in [0, 1]
 */
export function compareRgba(a, b, width, height, tolerance = TOLERANCE) {
  const n = width * height;
  if (a.length < n * 4 || b.length < n * 4) throw new Error(`pictures smaller than ${width}×${height}`);
  const diff = new Uint8ClampedArray(n * 4);
  let squares = 0;
  let off = 0;
  let maxDiff = 0;
  for (let p = 0; p < n; p++) {
    const i = p * 4;
    const dr = a[i] - b[i];
    const dg = a[i + 1] - b[i + 1];
    const db = a[i + 2] - b[i + 2];
    squares += dr * dr + dg * dg + db * db;
    const d = Math.max(Math.abs(dr), Math.abs(dg), Math.abs(db));
    if (d > maxDiff) maxDiff = d;
    if (d > tolerance) {
      off += 1;
      diff[i] = 255;
      diff[i + 1] = diff[i + 2] = Math.max(0, 120 - 2 * d);
    } else {
      diff[i] = diff[i + 1] = diff[i + 2] = d * 40;  // 0…120: faint, so that red stands out
    }
    diff[i + 3] = 255;
  }
  const mse = squares / (3 * n);
  return { psnr: mse === 0 ? Infinity : 10 * Math.log10((255 * 255) / mse), offShare: off / n, maxDiff, diff };
}

/** "48.3 dB" (∞ when identical). */
export function formatPsnr(psnr) {
  return Number.isFinite(psnr) ? `${psnr.toFixed(1)} dB` : '∞ dB';
}

/** The share as a percentage with two decimals: "0.03 %". */
export function formatShare(share) {
  return `${(100 * share).toFixed(2)} %`;
}
