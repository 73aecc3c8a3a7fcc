// A room's shader shown read-only (the teacher's dialog, the spotlight): both files of
// GET /api/rooms/{room}/shader, each under its name and origin (the room's own or the
// lecture's), one line per row with its number in a gutter that copying leaves out.

import { text } from './i18n.js';

const FILES = [['lighting', 'lighting.glsl'], ['deform', 'deform.glsl']];

/** One file's text as numbered lines (<pre>, each line a span with data-line). */
function numberedLines(doc, source) {
  const pre = doc.createElement('pre');
  pre.className = 'source-view-code';
  pre.tabIndex = 0;  // scrollable by keyboard
  const lines = String(source ?? '').replace(/\n$/, '').split('\n');
  lines.forEach((line, i) => {
    const row = doc.createElement('span');
    row.className = 'source-line';
    row.dataset.line = String(i + 1);
    row.textContent = line;
    pre.append(row, '\n');
  });
  return pre;
}

/**
 * Both files of a shader document ({lighting:{source,origin}, deform:{…}, version}) as one
 * element; `lang` the page's language.
 */
export function shaderSourceView(doc, shader, lang) {
  const view = doc.createElement('div');
  view.className = 'source-view';
  for (const [key, file] of FILES) {
    const part = shader?.[key] ?? {};
    const section = doc.createElement('section');
    section.className = 'source-view-file';
    section.dataset.file = key;
    section.dataset.origin = part.origin ?? 'lecture';
    const origin = text(part.origin === 'room' ? 'shader.origin.room' : 'shader.origin.lecture', lang);
    const heading = Object.assign(doc.createElement('h3'), { textContent: text('shader.view.file', lang, { file, origin }) });
    const code = numberedLines(doc, part.source);
    code.setAttribute('aria-label', file);
    section.append(heading, code);
    view.append(section);
  }
  return view;
}

/** The shader document of `room` (the page's base URL), or throws with the server's reason. */
export async function fetchShader(base, room, fetchImpl = (...a) => globalThis.fetch(...a)) {
  const res = await fetchImpl(new URL(`api/rooms/${encodeURIComponent(room)}/shader`, base), { cache: 'no-store' });
  let body = null;
  try { body = await res.json(); } catch { /* not JSON */ }
  if (!res.ok) throw new Error(body?.error ?? `HTTP ${res.status}`);
  return body;
}
