// What Tab and Shift+Tab do to the shader editor's text: the edit as a replacement of one
// range and the selection after it, so that the editor can apply it as one undoable step.
// DOM-free. Two spaces, as the lecture's shader files are indented.

export const INDENT = '  ';

/**
 * Tab (outdent false) or Shift+Tab (outdent true) on `text` with the selection [start, end).
 * Tab with the selection inside one line puts an indent in its place; over several lines it
 * indents each of them. Shift+Tab takes up to one indent off the start of each line touched.
 * Returns {from, to, insert, selectionStart, selectionEnd}: replace text[from, to) by insert.
 */
export function indentEdit(text, start, end, outdent) {
  if (!outdent && !text.slice(start, end).includes('\n')) {
    return { from: start, to: end, insert: INDENT, selectionStart: start + INDENT.length, selectionEnd: start + INDENT.length };
  }
  const from = text.lastIndexOf('\n', start - 1) + 1;
  // A selection that ends at the start of a line does not take that line in.
  const last = end > start && text[end - 1] === '\n' ? end - 1 : end;
  const lineEnd = text.indexOf('\n', last);
  const to = lineEnd === -1 ? text.length : lineEnd;
  const lines = text.slice(from, to).split('\n');
  const changed = lines.map((line) => (outdent ? line.slice(leadingIndent(line)) : INDENT + line));
  const delta = (k) => changed[k].length - lines[k].length;  // what line k gained (or lost)
  const firstDelta = delta(0);
  const total = changed.reduce((sum, _, k) => sum + delta(k), 0);
  // The caret keeps its place in its line's text; it does not move before the line's start.
  const selectionStart = Math.max(from, start + firstDelta);
  const selectionEnd = start === end ? selectionStart : Math.max(selectionStart, end + total);
  return { from, to, insert: changed.join('\n'), selectionStart, selectionEnd };
}

// How much Shift+Tab takes off a line: one tab, or up to one indent of spaces.
function leadingIndent(line) {
  if (line.startsWith('\t')) return 1;
  let n = 0;
  while (n < INDENT.length && line[n] === ' ') n += 1;
  return n;
}
