// The Shader panel's presets (web_client/js/shader-presets.js), in Node: the lecture's order,
// ja/en words, and a lighting.glsl that the server's static checker takes (server/shader/
// source_rules.cpp, whose rules are restated here): it declares lightWeighting() and the
// lecture's uniforms, is ASCII outside comments, has no directive but #if…#endif, no while or
// do, balanced brackets, and no global name of scene.vert, scene.frag or deform.glsl. That the
// server's compiler and probe take each one too is e2e.shader_render's (a PUT answers 200).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';

const root = new URL('../../../', import.meta.url);
const { SHADER_PRESETS, shaderPreset } = await import(new URL('web_client/js/shader-presets.js', root).href);
const shaderText = (name) => readFile(new URL(`shaders/${name}`, root), 'utf8');

/** The code of a GLSL text as tokens {text, lineStart}, comments left out (as the checker reads it). */
function tokens(text) {
  const out = [];
  let lineStart = true;
  for (let i = 0; i < text.length;) {
    const c = text[i];
    if (c === '\n') {
      lineStart = true;
      i += 1;
    } else if (/\s/.test(c)) {
      i += 1;
    } else if (text.startsWith('//', i)) {
      while (i < text.length && text[i] !== '\n') i += 1;
    } else if (text.startsWith('/*', i)) {
      const end = text.indexOf('*/', i + 2);
      assert.ok(end >= 0, 'a block comment is closed');
      if (text.slice(i, end).includes('\n')) lineStart = true;
      i = end + 2;
    } else {
      const m = /^[A-Za-z_][A-Za-z0-9_]*|^[0-9][A-Za-z0-9_.]*/.exec(text.slice(i));
      const t = m ? m[0] : c;
      out.push({ text: t, lineStart, at: i });
      lineStart = false;
      i += t.length;
    }
  }
  return out;
}

/** The names a GLSL text declares at global scope (source_rules.cpp's global_names()). */
function globalNames(text) {
  const list = tokens(text);
  const names = new Set();
  let depth = 0;
  for (let k = 0; k < list.length; k++) {
    const t = list[k].text;
    if (t === '#') {
      while (k + 1 < list.length && !list[k + 1].lineStart) k += 1;
    } else if (t === 'precision') {
      while (k + 1 < list.length && list[k].text !== ';') k += 1;
    } else if ('{('.includes(t)) {
      depth += 1;
    } else if ('})'.includes(t)) {
      depth -= 1;
    } else if (depth === 0 && /^[A-Za-z_]/.test(t) && t !== 'layout' && [';', '(', '[', '='].includes(list[k + 1]?.text)) {
      names.add(t);
    }
  }
  return names;
}

/** What the checker would refuse in `text`, as "line: why" strings (none: it passes). */
function refusals(text, reserved) {
  const errors = [];
  const lineOf = (at) => text.slice(0, at).split('\n').length;
  if (Buffer.byteLength(text) > 16 * 1024) errors.push('over 16 KiB');
  if (text.split('\n').length > 400) errors.push('over 400 lines');
  const code = text.replace(/\/\/[^\n]*/g, '').replace(/\/\*[\s\S]*?\*\//g, '');
  if (/[^\x00-\x7f]/.test(code)) errors.push('a character outside ASCII outside a comment');
  if (code.includes('\\') || code.includes('\0')) errors.push('a backslash or a NUL byte');
  const open = [];
  const list = tokens(text);
  for (let k = 0; k < list.length; k++) {
    const { text: t, at } = list[k];
    if (t === '#') {
      const name = list[k + 1] && !list[k + 1].lineStart ? list[k + 1].text : '';
      if (!list[k].lineStart || !['if', 'ifdef', 'ifndef', 'elif', 'else', 'endif'].includes(name)) errors.push(`${lineOf(at)}: #${name}`);
    } else if (t === 'while' || t === 'do') {
      errors.push(`${lineOf(at)}: a ${t} loop`);
    } else if ('{(['.includes(t)) {
      open.push(t);
    } else if ('})]'.includes(t)) {
      if (open.pop() !== { '}': '{', ')': '(', ']': '[' }[t]) errors.push(`${lineOf(at)}: '${t}' closes nothing`);
    } else if (open.length === 0 && reserved.has(t)) {
      errors.push(`${lineOf(at)}: '${t}' is the program's`);
    }
  }
  if (open.length) errors.push(`'${open.join('')}' never closed`);
  return errors;
}

const lecture = await shaderText('lighting.glsl');
const uniforms = (text) => [...text.matchAll(/^uniform\s+(\w+)\s+(\w+)\s*;/gm)].map((m) => `${m[1]} ${m[2]}`).sort();
// The checker reserves what scene.vert and scene.frag declare; deform.glsl's functions are
// spliced into the same vertex shader, so a lighting file may not declare those either.
const reserved = new Set();
for (const name of ['scene.vert', 'scene.frag', 'deform.glsl']) for (const n of globalNames(await shaderText(name))) reserved.add(n);

test('the presets in the lecture\'s order, then the three beyond it, each with ja/en words', () => {
  assert.deepEqual(SHADER_PRESETS.map((p) => p.id),
    ['ambient', 'lambert', 'phong', 'blinn', 'per-fragment', 'half-lambert', 'toon', 'rim']);
  for (const p of SHADER_PRESETS) {
    for (const key of ['title', 'description']) {
      for (const lang of ['ja', 'en']) assert.ok(p[key]?.[lang]?.trim(), `${p.id}: ${key}.${lang}`);
    }
    assert.equal(shaderPreset(p.id), p);
  }
  assert.equal(shaderPreset('nope'), undefined);
});

test('the checker helpers of this test find what the checker refuses (and the lecture\'s file passes)', () => {
  assert.deepEqual(refusals(lecture, reserved), [], 'the lecture\'s lighting.glsl');
  assert.ok(reserved.has('uMVMatrix') && reserved.has('main') && reserved.has('deform') && reserved.has('wave'), [...reserved].join(' '));
  const bad = [
    'void f() { int i = 0; while (i < 3) i++; }',
    '#define N 3\n',
    'uniform mat4 uMVMatrix;',
    'float deform(float x) { return x; }',
    'float x = 1.0; // é is fine here\nfloat y = 2.0é;',
    'void f() { ( }',
  ];
  for (const text of bad) assert.notDeepEqual(refusals(text, reserved), [], text);
});

test('each preset is a whole lighting.glsl the checker takes: lightWeighting() and the lecture\'s uniforms', () => {
  for (const p of SHADER_PRESETS) {
    assert.equal(typeof p.lighting, 'string', p.id);
    assert.deepEqual(refusals(p.lighting, reserved), [], p.id);
    assert.match(p.lighting, /^vec3 lightWeighting\(vec3 positionEye, vec3 normalEye\) \{$/m, `${p.id} declares lightWeighting()`);
    assert.deepEqual(uniforms(p.lighting), uniforms(lecture), `${p.id}: the lecture's uniforms, no other`);
    assert.match(p.lighting, /^precision highp float;$/m, p.id);
    assert.match(p.lighting, /^\/\/ \S/, `${p.id} starts with a comment saying what it adds`);
  }
  // Every text differs from the others but per-fragment, which is Phong run per pixel.
  const texts = SHADER_PRESETS.map((p) => p.lighting.replace(/^\/\/.*\n/gm, ''));
  assert.equal(new Set(texts).size, SHADER_PRESETS.length - 1);
  assert.equal(texts[4], texts[2], 'per-fragment is the Phong step\'s equation');
});

test('params patches: per-fragment sets shading "fragment"; the lecture\'s other steps "vertex"; the rest none', () => {
  const params = Object.fromEntries(SHADER_PRESETS.map((p) => [p.id, p.params]));
  assert.deepEqual(params['per-fragment'], { shading: 'fragment' });
  for (const id of ['ambient', 'lambert', 'phong', 'blinn']) assert.deepEqual(params[id], { shading: 'vertex' }, id);
  for (const id of ['half-lambert', 'toon', 'rim']) assert.equal(params[id], null, id);
  // Blinn-Phong computes its half vector itself: it needs no specular_model.
  assert.match(shaderPreset('blinn').lighting, /halfVector = normalize\(vectorToLightSource \+ viewVectorEye\)/);
});
