// Conversions between the parameters' values and what inputs show: [0,1] RGB ↔ #rrggbb,
// numbers for display, slider positions for linear and logarithmic ranges.

const clamp01 = (x) => Math.min(1, Math.max(0, Number.isFinite(x) ? x : 0));

/** [0.2, 0.2, 0.2] → "#333333" (each channel rounded to the nearest of 256 steps). */
export function rgbToHex(rgb) {
  return '#' + rgb.slice(0, 3)
    .map((c) => Math.round(clamp01(c) * 255).toString(16).padStart(2, '0'))
    .join('');
}

/** "#333333" or "#333" → [0.2, 0.2, 0.2]; undefined for anything else. */
export function hexToRgb(hex) {
  let m = /^#?([0-9a-f]{6})$/i.exec(hex);
  if (!m) {
    const s = /^#?([0-9a-f])([0-9a-f])([0-9a-f])$/i.exec(hex);
    if (!s) return undefined;
    m = [null, s[1] + s[1] + s[2] + s[2] + s[3] + s[3]];
  }
  const n = parseInt(m[1], 16);
  return [(n >> 16) & 255, (n >> 8) & 255, n & 255].map((c) => c / 255);
}

/** A short, stable text for a number: at most `digits` decimals, no trailing zeros. */
export function formatNumber(x, digits = 3) {
  if (!Number.isFinite(x)) return '';
  const s = x.toFixed(digits);
  return s.includes('.') ? s.replace(/\.?0+$/, '') : s;
}

/**
 * How a slider maps to a value. Ranges spanning two or more decades with a positive minimum
 * (shininess 1…512) are logarithmic so both ends get room; others are linear.
 */
export function sliderScale(minimum, maximum, integer) {
  const steps = 1000;
  if (minimum > 0 && maximum / minimum >= 100) {
    const lo = Math.log(minimum);
    const hi = Math.log(maximum);
    return {
      kind: 'log', min: 0, max: steps, step: 1,
      toSlider: (v) => Math.round(((Math.log(Math.min(maximum, Math.max(minimum, v))) - lo) / (hi - lo)) * steps),
      fromSlider: (s) => {
        const v = Math.exp(lo + (Number(s) / steps) * (hi - lo));
        return integer ? Math.round(v) : roundTo(v, v < 10 ? 2 : v < 100 ? 1 : 0);
      },
    };
  }
  const step = integer ? 1 : niceStep((maximum - minimum) / 500);
  return {
    kind: 'linear', min: minimum, max: maximum, step,
    toSlider: (v) => v,
    fromSlider: (s) => (integer ? Math.round(Number(s)) : roundTo(Number(s), decimalsOf(step))),
  };
}

/** 1, 2 or 5 times a power of ten, at most x. */
export function niceStep(x) {
  if (!(x > 0)) return 1;
  const p = 10 ** Math.floor(Math.log10(x));
  const m = x / p;
  return (m >= 5 ? 5 : m >= 2 ? 2 : 1) * p;
}

function decimalsOf(step) {
  return Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
}

function roundTo(x, decimals) {
  const f = 10 ** decimals;
  return Math.round(x * f) / f;
}

/** 1536 → "1.5 kB", bytes per second in the same units with "/s" added by the caller. */
export function formatBytes(bytes) {
  if (!Number.isFinite(bytes)) return '—';
  if (bytes < 1000) return `${Math.round(bytes)} B`;
  if (bytes < 1e6) return `${formatNumber(bytes / 1000, bytes < 1e4 ? 1 : 0)} kB`;
  return `${formatNumber(bytes / 1e6, 2)} MB`;
}

/** Bits per second for a network-minded reader: 2.4 Mbit/s. */
export function formatBitrate(bytesPerSecond) {
  if (!Number.isFinite(bytesPerSecond)) return '—';
  const bits = bytesPerSecond * 8;
  if (bits < 1e6) return `${formatNumber(bits / 1000, 0)} kbit/s`;
  return `${formatNumber(bits / 1e6, 1)} Mbit/s`;
}
