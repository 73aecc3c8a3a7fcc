// One line of a teacher's tile: the room's worst viewer, from the "link" of a room in the
// "rooms" message (docs/classroom.md), so that a student with a bad link shows before they
// raise a hand. DOM-free.

import { text } from '../i18n.js';

/**
 * @param {{viewers: number, behind: number, fps: number, rtt_ms: number|null}|null|undefined} link
 * @param {string} lang
 * @returns {{text: string, behind: boolean}|null}  null: nobody watches
 */
export function linkLine(link, lang) {
  if (!link || !(link.viewers > 0)) return null;
  const behind = link.behind > 0;
  // null: MJPEG, or no pong yet; a link under 10 ms (the lab's wired network) in tenths
  const ms = link.rtt_ms;
  const rtt = typeof ms !== 'number' ? null : ms < 10 ? Math.round(ms * 10) / 10 : Math.round(ms);
  const key = `teacher.link.${behind ? 'behind' : 'ok'}${rtt === null ? '' : '.rtt'}`;
  return { text: text(key, lang, { n: link.behind, m: link.viewers, fps: Math.round(link.fps), rtt }), behind };
}
