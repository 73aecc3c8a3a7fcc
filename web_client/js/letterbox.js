// When the view is wider or taller than the picture, the bars around it take the colour of the
// picture's corner (the scene's background), so that the picture seems to fill the stage.

const EVERY_MS = 2000;  // one pixel, read about every two seconds

/** A function to call after each drawn picture; it samples `source` and colours `bars`. */
export function createLetterbox(source, bars, now = () => performance.now()) {
  let sampledAt = -Infinity;
  let probe = null;
  return function matchLetterbox() {
    const t = now();
    if (t - sampledAt < EVERY_MS) return;
    sampledAt = t;
    try {
      // A 1×1 copy to read from, so that the view's own canvas is never read back.
      probe ??= Object.assign(document.createElement('canvas'), { width: 1, height: 1 });
      const ctx = probe.getContext('2d', { willReadFrequently: true });
      ctx.drawImage(source, 1, 1, 1, 1, 0, 0, 1, 1);
      const [r, g, b] = ctx.getImageData(0, 0, 1, 1).data;
      bars.style.backgroundColor = `rgb(${r} ${g} ${b})`;
    } catch {
      /* unreadable: the bars stay black */
    }
  };
}
