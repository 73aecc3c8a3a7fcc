// Snapshot: downloads the frame on screen, named after the room, the time and the params
// version, so that saved pictures sort and tell what they show: the JPEG the server sent, or
// the frame the page drew itself as a PNG at the stream's size.

/** "litstream-ROOM-YYYYMMDD-HHMMSS[-vN].EXT" (UTC). */
export function snapshotName(room, date, version, ext = 'jpg') {
  const stamp = date.toISOString().replace(/[-:]/g, '').replace(/\..*/, '').replace('T', '-');
  return `litstream-${room}-${stamp}${Number.isFinite(version) ? `-v${version}` : ''}.${ext}`;
}

/**
 * Returns the snapshot action.
 * @param {object} o
 * @param {string} o.room
 * @param {() => Promise<{blob: Blob|null, version?: number, ext?: string}>|{blob: Blob|null, version?: number, ext?: string}} o.current
 *        the picture on screen, if the page has it
 * @param {() => Promise<Blob>} o.fetchFrame  the server's current frame, when the page has none
 * @param {(message: string) => void} o.onError
 */
export function createSnapshot({ room, current, fetchFrame, onError }) {
  return async function snapshot() {
    const { blob: shown, version, ext = 'jpg' } = await current();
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
    a.download = snapshotName(room, new Date(), version, shown ? ext : 'jpg');
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(a.href), 10000);
  };
}
