// Snapshot: downloads the frame on screen as a JPEG named after the room, the time and the
// params version, so that saved pictures sort and tell what they show.

/** "litstream-ROOM-YYYYMMDD-HHMMSS[-vN].jpg" (UTC). */
export function snapshotName(room, date, version) {
  const stamp = date.toISOString().replace(/[-:]/g, '').replace(/\..*/, '').replace('T', '-');
  return `litstream-${room}-${stamp}${Number.isFinite(version) ? `-v${version}` : ''}.jpg`;
}

/**
 * Returns the snapshot action.
 * @param {object} o
 * @param {string} o.room
 * @param {() => {blob: Blob|null, version?: number}} o.current  the picture on screen, if the page has it
 * @param {() => Promise<Blob>} o.fetchFrame  the server's current frame, when the page has none
 * @param {(message: string) => void} o.onError
 */
export function createSnapshot({ room, current, fetchFrame, onError }) {
  return async function snapshot() {
    const { blob: shown, version } = current();
    let blob = shown;
    if (!blob) {
      try {
        blob = await fetchFrame();
      } catch (err) {
        onError(String(err.message || err));
        return;
      }
    }
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = snapshotName(room, new Date(), version);
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  };
}
