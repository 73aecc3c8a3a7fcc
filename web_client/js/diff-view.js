// "Show the difference": the student's file against the lecture's (line-diff.js), drawn as a
// unified diff. Each added or removed line is marked by a sign (+, −) and a word for screen
// readers as well as by its colour, and carries its line number on the side it has one;
// unchanged stretches between the changes fold into a line saying how many were left out.

import { diffHunks, diffLines, diffSummary } from './line-diff.js';
import { text } from './i18n.js';

const SIGNS = { add: '+', del: '−', same: ' ' };

/**
 * Fills `box` with the difference from `lecture` to `mine` of the file `name` (e.g.
 * "lighting.glsl"), in `lang`. Returns {added, removed}.
 */
export function showDiff(box, { lecture, mine, name, lang }) {
  const ops = diffLines(lecture, mine);
  const counts = diffSummary(ops);
  const summary = document.createElement('p');
  summary.className = 'diff-summary';
  summary.textContent = counts.added || counts.removed
    ? text('shader.diff.summary', lang, { file: name, added: counts.added, removed: counts.removed })
    : text('shader.diff.none', lang, { file: name });
  const body = document.createElement('div');
  body.className = 'diff-body';
  for (const part of diffHunks(ops)) body.append(part.skipped ? skippedLine(part.skipped, lang) : hunk(part.lines, lang));
  box.replaceChildren(summary, ...(counts.added || counts.removed ? [body] : []));
  return counts;
}

function hunk(lines, lang) {
  const el = document.createElement('div');
  el.className = 'diff-hunk';
  for (const op of lines) el.append(diffLine(op, lang));
  return el;
}

function diffLine(op, lang) {
  const line = document.createElement('div');
  line.className = `diff-line diff-${op.op}`;
  line.dataset.op = op.op;
  const number = (n) => Object.assign(document.createElement('span'), { className: 'diff-number', textContent: n ?? '' });
  const sign = Object.assign(document.createElement('span'), { className: 'diff-sign', textContent: SIGNS[op.op] });
  sign.setAttribute('aria-hidden', 'true');
  const code = Object.assign(document.createElement('code'), { textContent: op.text || ' ' });
  line.append(number(op.before), number(op.after), sign);
  if (op.op !== 'same') {
    line.append(Object.assign(document.createElement('span'), {
      className: 'visually-hidden', textContent: `${text(op.op === 'add' ? 'shader.diff.added' : 'shader.diff.removed', lang)}: `,
    }));
  }
  line.append(code);
  return line;
}

function skippedLine(count, lang) {
  return Object.assign(document.createElement('div'), {
    className: 'diff-skipped',
    textContent: text('shader.diff.skipped', lang, { n: count }),
  });
}
