// What a room's tile says of its shader (the "shader" of the rooms listing,
// docs/classroom.md): its own files and version, then whether its last try failed (when, and
// the first error) or the watchdog put it back on the lecture's. Nothing for a room on the
// lecture's shader where nothing went wrong.

import { text } from '../i18n.js';

/** @returns {{text: string, failed: boolean}[]} the lines, in this order */
export function shaderLines(shader, lang) {
  if (!shader) return [];
  const lines = [];
  const own = ['lighting', 'deform'].filter((file) => shader[file] === 'room');
  if (own.length) lines.push({ text: text('teacher.tile.own', lang, { files: own.join(' + '), v: shader.version }), failed: false });
  if (shader.fallback) lines.push({ text: text('teacher.tile.fallback', lang, { why: shader.fallback }), failed: true });
  if (shader.refused) {
    const s = Math.round(Number(shader.refused.seconds_ago ?? 0));
    lines.push({ text: text('teacher.tile.failed', lang, { s, error: shader.refused.error }), failed: true });
  }
  return lines;
}
