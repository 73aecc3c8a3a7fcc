// A line diff of two texts (the student's shader against the lecture's file): the longest
// common subsequence of their lines, then the lines each side adds or removes, grouped into
// hunks with a few lines of context. DOM-free. The shader files are at most 400 lines (the
// server's limit), so the plain O(n·m) table is small (160,000 cells at most, after the common
// head and tail are taken off).

/** The lines of a text; a last newline ends the last line rather than starting an empty one. */
export function splitLines(text) {
  const lines = String(text).split(/\r\n|\r|\n/);
  if (lines.length > 1 && lines[lines.length - 1] === '') lines.pop();
  return lines;
}

/**
 * The edit from `before` to `after`, line by line: [{op: 'same'|'del'|'add', text, before,
 * after}], `before`/`after` the line's number (from 1) in that text, null where it has none.
 */
export function diffLines(before, after) {
  const a = splitLines(before);
  const b = splitLines(after);
  let head = 0;
  while (head < a.length && head < b.length && a[head] === b[head]) head += 1;
  let tail = 0;
  while (tail < a.length - head && tail < b.length - head && a[a.length - 1 - tail] === b[b.length - 1 - tail]) tail += 1;
  const ops = [];
  for (let i = 0; i < head; i++) ops.push(same(a[i], i, i));
  ops.push(...middle(a.slice(head, a.length - tail), b.slice(head, b.length - tail), head));
  for (let k = tail; k > 0; k--) ops.push(same(a[a.length - k], a.length - k, b.length - k));
  return ops;
}

function same(text, i, j) {
  return { op: 'same', text, before: i + 1, after: j + 1 };
}

// Beyond this many table cells (a pasted file far over the server's limit) the lines that
// differ are shown as all removed, then all added, rather than the page stalling.
const MAX_CELLS = 4e6;

// The LCS table of the lines that differ: lcs[i][j] = the common length of a[i..] and b[j..].
function middle(a, b, offset) {
  const n = a.length;
  const m = b.length;
  if ((n + 1) * (m + 1) > MAX_CELLS) {
    return [
      ...a.map((text, i) => ({ op: 'del', text, before: offset + i + 1, after: null })),
      ...b.map((text, j) => ({ op: 'add', text, before: null, after: offset + j + 1 })),
    ];
  }
  const width = m + 1;
  const lcs = new Uint32Array((n + 1) * width);
  for (let i = n - 1; i >= 0; i--) {
    for (let j = m - 1; j >= 0; j--) {
      lcs[i * width + j] = a[i] === b[j] ? lcs[(i + 1) * width + j + 1] + 1
        : Math.max(lcs[(i + 1) * width + j], lcs[i * width + j + 1]);
    }
  }
  const ops = [];
  let i = 0;
  let j = 0;
  while (i < n || j < m) {
    if (i < n && j < m && a[i] === b[j]) {
      ops.push(same(a[i], offset + i, offset + j));
      i += 1;
      j += 1;
    } else if (i < n && (j === m || lcs[(i + 1) * width + j] >= lcs[i * width + j + 1])) {
      ops.push({ op: 'del', text: a[i], before: offset + i + 1, after: null });  // removed lines first
      i += 1;
    } else {
      ops.push({ op: 'add', text: b[j], before: null, after: offset + j + 1 });
      j += 1;
    }
  }
  return ops;
}

/** How many lines were added and removed. */
export function diffSummary(ops) {
  return {
    added: ops.filter((o) => o.op === 'add').length,
    removed: ops.filter((o) => o.op === 'del').length,
  };
}

/**
 * The changes with `context` unchanged lines around each: a list of hunks, each {lines: ops},
 * with {skipped: N} between them for the unchanged lines left out. [] when nothing changed.
 */
export function diffHunks(ops, context = 3) {
  const keep = ops.map(() => false);
  ops.forEach((o, k) => {
    if (o.op === 'same') return;
    for (let d = Math.max(0, k - context); d <= Math.min(ops.length - 1, k + context); d++) keep[d] = true;
  });
  const out = [];
  let hunk = null;
  let skipped = 0;
  ops.forEach((o, k) => {
    if (!keep[k]) {
      hunk = null;
      skipped += 1;
      return;
    }
    if (!hunk) {
      if (skipped) out.push({ skipped });
      skipped = 0;
      hunk = { lines: [] };
      out.push(hunk);
    }
    hunk.lines.push(o);
  });
  if (out.length && skipped) out.push({ skipped });
  return out;
}
