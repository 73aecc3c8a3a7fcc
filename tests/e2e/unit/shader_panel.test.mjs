// The Shader panel's DOM-free parts, in Node: the line diff of "Show the difference", what Tab
// and Shift+Tab do to the text, the panel's idea of the room's shader (what Apply sends, which
// "shader" message answers it, which "error" refuses it), the REST calls and the preset hint.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';

const web = new URL('../../../web_client/js/', import.meta.url);
const load = (name) => import(new URL(name, web).href);

const { diffLines, diffHunks, diffSummary, splitLines } = await load('line-diff.js');
const { indentEdit, INDENT } = await load('text-indent.js');
const { ShaderSession, errorsByLine, isShaderRefusal, shaderDocument } = await load('shader-session.js');
const { ShaderApi } = await load('shader-api.js');

// Applies an indentEdit result the way the editor does.
function applyEdit(text, edit) {
  return text.slice(0, edit.from) + edit.insert + text.slice(edit.to);
}

// The text a diff's ops describe on one side: what was there before, or what is there after.
function side(ops, which) {
  return ops.filter((o) => o.op === 'same' || o.op === (which === 'before' ? 'del' : 'add')).map((o) => o.text);
}

test('line diff: each side read back from the ops, numbers on their own side', () => {
  const before = 'a\nb\nc\nd\ne\n';
  const after = 'a\nB\nc\nd\nx\ne\n';
  const ops = diffLines(before, after);
  assert.deepEqual(side(ops, 'before'), splitLines(before));
  assert.deepEqual(side(ops, 'after'), splitLines(after));
  assert.deepEqual(diffSummary(ops), { added: 2, removed: 1 });
  assert.deepEqual(ops.map((o) => `${o.op}:${o.text}:${o.before}:${o.after}`), [
    'same:a:1:1', 'del:b:2:null', 'add:B:null:2', 'same:c:3:3', 'same:d:4:4', 'add:x:null:5', 'same:e:5:6',
  ]);
});

test('line diff: the lecture\'s file against a preset and against itself', async () => {
  const lecture = await readFile(new URL('../../../shaders/lighting.glsl', import.meta.url), 'utf8');
  const { SHADER_PRESETS } = await load('shader-presets.js');
  assert.deepEqual(diffSummary(diffLines(lecture, lecture)), { added: 0, removed: 0 });
  assert.deepEqual(diffHunks(diffLines(lecture, lecture)), [], 'no hunk when nothing changed');
  for (const preset of SHADER_PRESETS) {
    const ops = diffLines(lecture, preset.lighting);
    assert.deepEqual(side(ops, 'before'), splitLines(lecture), preset.id);
    assert.deepEqual(side(ops, 'after'), splitLines(preset.lighting), preset.id);
    // A longest common subsequence: the uniforms the presets share with the lecture are kept.
    assert.ok(ops.filter((o) => o.op === 'same' && o.text.startsWith('uniform ')).length >= 8, `${preset.id} keeps the uniforms`);
  }
});

test('line diff: hunks keep three lines of context and count what they leave out', () => {
  const before = Array.from({ length: 30 }, (_, k) => `line ${k + 1}`).join('\n');
  const after = before.replace('line 5', 'LINE 5').replace('line 25', 'LINE 25');
  const hunks = diffHunks(diffLines(before, after));
  assert.equal(hunks.length, 5, 'skip, hunk, skip, hunk, skip');
  assert.deepEqual(hunks.map((h) => h.skipped ?? h.lines.length), [1, 8, 13, 8, 2]);
  assert.deepEqual(hunks[1].lines.map((o) => o.op), ['same', 'same', 'same', 'del', 'add', 'same', 'same', 'same']);
  assert.equal(hunks[1].lines[0].before, 2);
});

test('line diff: CRLF, a missing last newline, empty texts, a paste far over the limit', () => {
  assert.deepEqual(diffSummary(diffLines('a\r\nb\r\n', 'a\nb')), { added: 0, removed: 0 });
  assert.deepEqual(diffSummary(diffLines('', 'x\ny')), { added: 2, removed: 1 }, 'the empty text is one empty line');
  const huge = Array.from({ length: 5000 }, (_, k) => `l${k}`).join('\n');
  const other = Array.from({ length: 5000 }, (_, k) => `m${k}`).join('\n');
  const start = Date.now();
  const ops = diffLines(huge, other);
  assert.ok(Date.now() - start < 2000, 'no quadratic table for 5000 x 5000 lines');
  assert.deepEqual(diffSummary(ops), { added: 5000, removed: 5000 });
});

test('Tab: an indent at the caret, or in front of every selected line', () => {
  const text = 'void f() {\nx = 1;\ny = 2;\n}';
  const caret = indentEdit(text, 11, 11, false);
  assert.equal(applyEdit(text, caret), 'void f() {\n  x = 1;\ny = 2;\n}');
  assert.equal(caret.selectionStart, 11 + INDENT.length);
  const within = indentEdit(text, 11, 12, false);
  assert.equal(applyEdit(text, within), 'void f() {\n   = 1;\ny = 2;\n}', 'a selection within a line is replaced');
  // Lines 2 and 3 selected (from inside line 2 to inside line 3).
  const lines = indentEdit(text, 13, 20, false);
  assert.equal(applyEdit(text, lines), 'void f() {\n  x = 1;\n  y = 2;\n}');
  assert.equal(lines.selectionStart, 15);
  assert.equal(lines.selectionEnd, 24);
  // A selection that ends at the start of line 4 leaves line 4 alone.
  const upTo = indentEdit(text, 11, 24, false);
  assert.equal(applyEdit(text, upTo), 'void f() {\n  x = 1;\n  y = 2;\n}');
});

test('Shift+Tab: one indent off each line touched, never more, never the text', () => {
  const text = '    a;\n  b;\nc;\n\td;';
  const all = indentEdit(text, 0, text.length, true);
  assert.equal(applyEdit(text, all), '  a;\nb;\nc;\nd;');
  const caret = indentEdit(text, 5, 5, true);  // in line 1's text
  assert.equal(applyEdit(text, caret), '  a;\n  b;\nc;\n\td;');
  assert.equal(caret.selectionStart, 3, 'the caret stays before the same character');
  const inIndent = indentEdit(text, 1, 1, true);
  assert.equal(inIndent.selectionStart, 0, 'not before the line start');
  const none = indentEdit(text, 14, 14, true);  // "c;": nothing to take off
  assert.equal(none.insert, text.slice(none.from, none.to));
});

const doc = (lighting, deform, version, origins = ['room', 'lecture']) => ({
  lighting: { source: lighting, origin: origins[0] }, deform: { source: deform, origin: origins[1] }, version,
});

test('shader documents: only a whole one is taken, the fallback only when it says something', () => {
  assert.equal(shaderDocument(null), null);
  assert.equal(shaderDocument({ version: 1, lighting: { source: 'x' } }), null, 'no deform');
  assert.equal(shaderDocument({ version: 'x', lighting: { source: 'a' }, deform: { source: 'b' } }), null);
  const d = shaderDocument({ type: 'shader', version: 3, lighting: { source: 'a', origin: 'room' }, deform: { source: 'b', origin: 'lecture' }, fallback: '' });
  assert.deepEqual(d, { ...doc('a', 'b', 3), fallback: null });
  assert.equal(shaderDocument({ ...d, fallback: 'too slow' }).fallback, 'too slow');
});

test('Apply sends only the edited files; the lecture\'s own text goes back to the lecture\'s', () => {
  const s = new ShaderSession();
  s.lecture = { lighting: 'L', deform: 'D' };
  assert.equal(s.request({ lighting: 'x', deform: 'D' }), null, 'nothing known of the room yet');
  s.received(doc('mine', 'D', 4), { since: 0 });
  assert.equal(s.request({ lighting: 'mine', deform: 'D' }), null, 'nothing edited');
  assert.deepEqual(s.request({ lighting: 'mine2', deform: 'D' }), { lighting: 'mine2' });
  assert.deepEqual(s.request({ lighting: 'L', deform: 'D2' }), { lighting: null, deform: 'D2' });
  assert.deepEqual(s.edited({ lighting: 'mine', deform: 'D2' }), ['deform']);
});

test('the lecture\'s text is known from a document while the room draws the lecture\'s file', () => {
  const s = new ShaderSession();
  s.received(doc('mine', 'D', 2), { since: 0 });
  assert.deepEqual(s.lecture, { deform: 'D' }, 'only the file of the lecture\'s');
  s.received(doc('L', 'D', 3, ['lecture', 'lecture']));
  assert.deepEqual(s.lecture, { lighting: 'L', deform: 'D' });
});

test('a "shader" message answers the Apply only when it holds what was sent', () => {
  const s = new ShaderSession();
  s.received(doc('a', 'D', 1), { since: 0 });
  s.sending({ lighting: 'b' });
  assert.equal(s.received(doc('other', 'D', 2)), 'changed', 'another viewer\'s change');
  assert.ok(s.sent, 'still waiting');
  assert.equal(s.received(doc('b', 'D', 3)), 'applied');
  assert.equal(s.sent, null);
  s.sending({ lighting: null, deform: null });
  assert.equal(s.received(doc('L', 'D', 4, ['lecture', 'lecture'])), 'applied', 'a reset');
  assert.equal(s.room.version, 4);
});

test('a GET\'s answer that a message overtook is stale; after a reconnect anything goes', () => {
  const s = new ShaderSession();
  const since = s.heard;
  assert.equal(s.received(doc('new', 'D', 5)), 'changed');
  assert.equal(s.received(doc('old', 'D', 4), { since }), 'stale');
  assert.equal(s.room.source ?? s.room.lighting.source, 'new');
  s.reconnected();  // a restarted server without --state-dir counts from 1
  assert.equal(s.received(doc('restart', 'D', 1), { since: s.heard }), 'changed');
  assert.equal(s.room.version, 1);
});

test('refusals: the 400\'s errors by file and line; which errors are the Apply\'s', () => {
  const errors = [
    { file: 'lighting', line: 4, column: 24, message: "'brightness' : undeclared identifier" },
    { file: 'lighting', line: 4, column: 30, message: 'second' },
    { file: 'deform', line: 0, column: 0, message: 'too costly' },
    { file: 'deform', line: 12, column: 0, message: 'syntax error' },
  ];
  const lighting = errorsByLine(errors, 'lighting');
  assert.deepEqual([...lighting.keys()], [4]);
  assert.deepEqual(lighting.get(4).map((e) => e.column), [24, 30]);
  assert.deepEqual([...errorsByLine(errors, 'deform').keys()], [0, 12]);
  assert.ok(isShaderRefusal({ type: 'error', error: 'the shader was not applied: …', errors }, false));
  const locked = { type: 'error', error: "room 'a' is locked by the teacher: its shader cannot be changed now", path: '' };
  assert.ok(isShaderRefusal(locked, true));
  assert.ok(!isShaderRefusal(locked, false), 'not waiting: not the panel\'s');
  assert.ok(!isShaderRefusal({ type: 'error', error: 'out of range', path: '/material/shininess' }, true));
  assert.ok(!isShaderRefusal({ type: 'error', error: "render failed: the room's shader does not build: …", path: '' }, true));
  assert.ok(!isShaderRefusal({ type: 'error', error: 'too many messages', path: '', retry_after_ms: 500 }, true));
});

test('REST: PUT with the token, DELETE, the lecture\'s files; a 400\'s errors come back', async () => {
  const calls = [];
  const answers = [
    { status: 400, body: { error: 'the shader was not applied', errors: [{ file: 'lighting', line: 2, column: 1, message: 'x' }] } },
    { status: 200, body: doc('L', 'D', 2, ['lecture', 'lecture']) },
    { status: 200, text: 'lecture text' },
  ];
  const fetch = async (url, init = {}) => {
    calls.push({ url, init });
    const a = answers.shift();
    return { ok: a.status < 400, status: a.status, json: async () => a.body, text: async () => a.text };
  };
  const api = new ShaderApi({ shader: 'http://h/api/rooms/r/shader', shaders: 'http://h/shaders/' }, { token: () => 'tok', fetch });
  const refused = await api.put({ lighting: 'bad' });
  assert.deepEqual(refused, { ok: false, status: 400, error: 'the shader was not applied', errors: [{ file: 'lighting', line: 2, column: 1, message: 'x' }] });
  assert.equal(calls[0].init.method, 'PUT');
  assert.equal(calls[0].init.headers.Authorization, 'Bearer tok');
  assert.equal(calls[0].init.headers['Content-Type'], 'application/json');
  assert.deepEqual(JSON.parse(calls[0].init.body), { lighting: 'bad' });
  const reset = await api.remove();
  assert.ok(reset.ok);
  assert.equal(calls[1].init.method, 'DELETE');
  assert.equal(calls[1].init.body, undefined);
  assert.equal(await api.lecture('lighting'), 'lecture text');
  assert.equal(calls[2].url, 'http://h/shaders/lighting.glsl');
});

test('the preset hint names the params an Apply also sets', async () => {
  const { describePatch, titleOf } = await load('shader-preset-picker.js');
  const { shaderPreset } = await load('shader-presets.js');
  assert.equal(describePatch({ shading: 'fragment' }), 'shading = "fragment"');
  assert.equal(describePatch({ material: { specular_model: 'blinn' }, shading: 'vertex' }), 'material.specular_model = "blinn", shading = "vertex"');
  const toon = shaderPreset('toon');
  assert.equal(titleOf(toon, 'en'), toon.title.en);
  assert.equal(titleOf(toon, 'both'), `${toon.title.ja} / ${toon.title.en}`);
});

test('every string of the panel is in Japanese and English', async () => {
  const { STRINGS } = await load('i18n.js');
  const sources = ['shader-panel.js', 'shader-errors-view.js', 'shader-preset-picker.js', 'diff-view.js'];
  const keys = new Set();
  for (const name of sources) {
    for (const [, key] of (await readFile(new URL(name, web), 'utf8')).matchAll(/'(shader\.[a-z.-]+)'/g)) keys.add(key);
  }
  const page = await readFile(new URL('../index.html', web), 'utf8');
  for (const [, key] of page.matchAll(/data-i18n(?:-aria)?="(shader\.[a-z.-]+)"/g)) keys.add(key);
  for (const origin of ['lecture', 'room']) keys.add(`shader.origin.${origin}`);  // built from the origin
  assert.ok(keys.size > 30, `${keys.size} keys found`);
  const missing = [...keys].filter((k) => !STRINGS[k]?.ja || !STRINGS[k]?.en);
  assert.deepEqual(missing, []);
});
