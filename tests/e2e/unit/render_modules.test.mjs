// The browser renderer's DOM-free parts, in Node: GLB parsing (a GLB built here, interleaved
// as the server writes it), the frame-state decoder (binary and JSON give the same matrices),
// the shader splice text and error positions, through a recording stand-in for WebGL the
// uniforms set from the schema's x-uniform names and the meshes' attribute locations, params
// by version, the picture comparison, ?render=, the WebSocket's frame states, the server
// link's "view" message and the snapshot's PNG name. What needs a GPU is in browser_*.test.mjs.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';

const web = new URL('../../../web_client/js/', import.meta.url);
const load = (name) => import(new URL(name, web).href);
const shaderText = (name) => readFile(new URL(`../../../shaders/${name}`, import.meta.url), 'utf8');

const { Glb } = await load('render/glb.js');
const { decodeBinaryState, stateFromJson, isFrameState, rotationMatrix } = await load('render/frame-state.js');
const { spliceShader, compileErrorMessage, variantIndex, VARIANTS, SHADER_FILES, VERTEX_INCLUDES, FRAGMENT_INCLUDES, createPrograms } = await load('render/programs.js');
const { MESH_NAMES } = await load('render/meshes.js');

/** A GLB file from a glTF JSON document and a BIN chunk (both padded to 4 bytes as the spec says). */
function buildGlb(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonPad = (4 - (text.length % 4)) % 4;
  const binPad = (4 - (bin.length % 4)) % 4;
  const total = 12 + 8 + text.length + jsonPad + 8 + bin.length + binPad;
  const out = new Uint8Array(total);
  const d = new DataView(out.buffer);
  d.setUint32(0, 0x46546c67, true);
  d.setUint32(4, 2, true);
  d.setUint32(8, total, true);
  d.setUint32(12, text.length + jsonPad, true);
  d.setUint32(16, 0x4e4f534a, true);
  out.set(text, 20);
  out.fill(0x20, 20 + text.length, 20 + text.length + jsonPad);
  const at = 20 + text.length + jsonPad;
  d.setUint32(at, bin.length + binPad, true);
  d.setUint32(at + 4, 0x004e4942, true);
  out.set(bin, at + 8);
  return out.buffer;
}

/** A mesh of `count` vertices interleaved like the server's (64-byte stride) with UNSIGNED_INT indices. */
function interleavedMesh(count, indices) {
  const stride = 64;
  const layout = [['POSITION', 'VEC3', 0], ['NORMAL', 'VEC3', 12], ['TEXCOORD_0', 'VEC2', 24],
    ['_TANGENT_U', 'VEC3', 32], ['_CURVATURE', 'VEC2', 44], ['_WAVE_WEIGHT', 'VEC3', 52]];
  const vertexBytes = count * stride;
  const bin = new Uint8Array(vertexBytes + indices.length * 4);
  const d = new DataView(bin.buffer);
  // Every float says where it is: vertex v, byte offset o → v * 100 + o / 4.
  for (let v = 0; v < count; v++) for (let o = 0; o < stride; o += 4) d.setFloat32(v * stride + o, v * 100 + o / 4, true);
  indices.forEach((ix, k) => d.setUint32(vertexBytes + 4 * k, ix, true));
  const accessors = layout.map(([, type, offset]) => ({ bufferView: 0, byteOffset: offset, componentType: 5126, count, type }));
  accessors.push({ bufferView: 1, componentType: 5125, count: indices.length, type: 'SCALAR' });
  const attributes = Object.fromEntries(layout.map(([name], k) => [name, k]));
  const json = {
    asset: { version: '2.0' },
    buffers: [{ byteLength: bin.length }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: vertexBytes, byteStride: stride, target: 34962 },
      { buffer: 0, byteOffset: vertexBytes, byteLength: indices.length * 4, target: 34963 },
    ],
    accessors,
    meshes: [{ name: 'cube', primitives: [{ attributes, indices: layout.length, mode: 4 }] }],
  };
  return { json, bin };
}

test('GLB: the JSON chunk, and each interleaved accessor as a packed typed array', () => {
  const { json, bin } = interleavedMesh(3, [0, 1, 2, 2, 1, 0]);
  json.meshes[0].name = 'ünïcödé-cube';  // the JSON chunk is UTF-8
  const glb = new Glb(buildGlb(json, bin));
  assert.deepEqual(glb.meshNames(), ['ünïcödé-cube']);
  const mesh = glb.mesh('ünïcödé-cube');
  assert.equal(mesh.mode, 4);
  assert.ok(mesh.indices instanceof Uint32Array);
  assert.deepEqual([...mesh.indices], [0, 1, 2, 2, 1, 0]);
  const pos = mesh.attributes.POSITION;
  assert.ok(pos instanceof Float32Array);
  assert.deepEqual([...pos], [0, 1, 2, 100, 101, 102, 200, 201, 202], 'three floats from each 64-byte vertex');
  assert.deepEqual([...mesh.attributes.TEXCOORD_0], [6, 7, 106, 107, 206, 207]);
  assert.deepEqual([...mesh.attributes._WAVE_WEIGHT], [13, 14, 15, 113, 114, 115, 213, 214, 215]);
  assert.equal(glb.mesh('torus'), null);
});

test('GLB: refuses what is not one, and an accessor past its bufferView', () => {
  assert.throws(() => new Glb(new ArrayBuffer(40)), /not a GLB/);
  const { json, bin } = interleavedMesh(2, [0, 1, 1]);
  json.accessors[0].count = 3;  // one vertex more than the view holds
  assert.throws(() => new Glb(buildGlb(json, bin)).mesh('cube'), /runs past its bufferView/);
  const noJson = new Uint8Array(buildGlb({}, new Uint8Array(4)));
  new DataView(noJson.buffer).setUint32(16, 0x12345678, true);
  assert.throws(() => new Glb(noJson.buffer), /without a JSON chunk/);
});

// --- frame states ------------------------------------------------------------------------

/** Rotation by `angle` about unit `axis` (Rodrigues), column-major 3×3: independent of the decoder. */
function axisAngle([x, y, z], angle) {
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const t = 1 - c;
  // Row-major R, then transposed into column-major.
  const rows = [
    [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
    [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
    [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
  ];
  return [0, 1, 2].flatMap((col) => [0, 1, 2].map((row) => rows[row][col]));
}

const TEXTURES = ['checker', 'white', 'bricks', 'earth'];
const PROJECTION = [1.8, 0, 0, 0, 0, 2.4, 0, 0, 0, 0, -1.002, -1, 0, 0, -0.2002, 0];

/** Objects placed by rotation (axis, angle), translation and scale, as the server describes them. */
const OBJECTS = [
  { mesh: 'medium_sphere', program: 'scene', axis: [0, 1, 0], angle: 2.2, t: [0, 0, -6], s: 0.7 },
  { mesh: 'small_cube', program: 'scene', axis: [0.6, 0.8, 0], angle: -1.1, t: [0.15, -1.33, -7.59], s: 0.21 },
  { mesh: 'torus', program: 'scene', axis: [0, 0, 1], angle: Math.PI, t: [1, 2, -3], s: 1 },  // w = 0
  { mesh: 'small_sphere', program: 'marker', axis: [1, 0, 0], angle: 0, t: [1.3, 1, -2.6], s: 0.08 },
];

function binaryState({ seq, version, time, texture, draws }) {
  const buf = new ArrayBuffer(132 + 24 * draws.length);
  const d = new DataView(buf);
  [...'LSF1'].forEach((ch, i) => d.setUint8(i, ch.charCodeAt(0)));
  d.setUint16(4, draws.length, true);
  d.setUint16(6, TEXTURES.indexOf(texture), true);
  d.setFloat64(8, seq, true);
  d.setFloat64(16, version, true);
  d.setFloat64(24, time, true);
  d.setFloat32(32, 1.25, true);
  d.setFloat32(36, 0.15, true);
  d.setUint16(40, 640, true);
  d.setUint16(42, 480, true);
  [0.06, 0.07, 0.1, 0.9, 0.9, 0.9].forEach((v, i) => d.setFloat32(44 + 4 * i, v, true));
  PROJECTION.forEach((v, i) => d.setFloat32(68 + 4 * i, v, true));
  draws.forEach((o, k) => {
    const at = 132 + 24 * k;
    d.setUint8(at, MESH_NAMES.indexOf(o.mesh));
    // The quaternion of (axis, angle), "smallest three" as the server packs it: the largest
    // component (made positive) left out, its index in bits 4-5 of the program byte.
    let q = [...o.axis.map((a) => a * Math.sin(o.angle / 2)), Math.cos(o.angle / 2)];
    const dropped = q.reduce((best, v, i) => (Math.abs(v) > Math.abs(q[best]) ? i : best), 3);
    if (q[dropped] < 0) q = q.map((v) => -v);
    d.setUint8(at + 1, (o.program === 'marker' ? 1 : 0) | (dropped << 4));
    q.filter((_, i) => i !== dropped).forEach((v, i) => d.setInt16(at + 2 + 2 * i, Math.round(v * 32767), true));
    o.t.forEach((v, i) => d.setFloat32(at + 8 + 4 * i, v, true));
    d.setFloat32(at + 20, o.s, true);
  });
  return buf;
}

function jsonState({ seq, version, time, texture, draws }) {
  return {
    type: 'state', seq, version, time, phase: 1.25, deform: 0.15, width: 640, height: 480, texture,
    background: [0.06, 0.07, 0.1], marker_colour: [0.9, 0.9, 0.9], projection: PROJECTION,
    draws: draws.map((o) => {
      const r = axisAngle(o.axis, o.angle);
      const mv = [...r.slice(0, 3).map((v) => v * o.s), 0, ...r.slice(3, 6).map((v) => v * o.s), 0,
        ...r.slice(6, 9).map((v) => v * o.s), 0, ...o.t, 1];
      return { mesh: o.mesh, program: o.program, mv, normal: r };
    }),
  };
}

function assertClose(actual, expected, tolerance, what) {
  assert.equal(actual.length, expected.length, what);
  for (let i = 0; i < expected.length; i++) {
    assert.ok(Math.abs(actual[i] - expected[i]) <= tolerance, `${what}[${i}]: ${actual[i]} vs ${expected[i]}`);
  }
}

test('frame states: binary and JSON decode into the same shape and the same matrices', () => {
  const input = { seq: 41, version: 7, time: 2.123456789012, texture: 'bricks', draws: OBJECTS };
  const buffer = binaryState(input);
  assert.ok(isFrameState(buffer));
  const bin = decodeBinaryState(buffer, TEXTURES);
  const message = JSON.stringify(jsonState(input));
  const json = stateFromJson(JSON.parse(message), message.length);
  for (const key of ['seq', 'version', 'time', 'width', 'height', 'texture']) assert.equal(bin[key], json[key], key);
  assert.equal(bin.time, 2.123456789012, 'the time is a double, exact');
  assert.equal(bin.bytes, 132 + 24 * OBJECTS.length);
  assert.equal(json.bytes, message.length);
  assertClose([bin.phase, bin.deform], [json.phase, json.deform], 1e-7, 'phase, deform');
  assertClose(bin.background, json.background, 1e-7, 'background');
  assertClose(bin.markerColour, json.markerColour, 1e-7, 'marker colour');
  assertClose(bin.projection, json.projection, 0, 'projection');
  assert.equal(bin.draws.length, json.draws.length);
  bin.draws.forEach((d, k) => {
    const j = json.draws[k];
    assert.equal(d.mesh, j.mesh);
    assert.equal(d.program, j.program);
    // 16-bit quaternion components: under 1e-4 in every matrix entry (times the scale).
    assertClose(d.mv, j.mv, 1e-4, `draws[${k}].mv`);
    assertClose(d.normal, j.normal, 1e-4, `draws[${k}].normal`);
  });
});

test('frame states: T·R·S with N = R; a JPEG is not one; short or unknown input is refused', () => {
  const r = rotationMatrix([0, 0, 0, 1]);
  assert.deepEqual([...r], [1, 0, 0, 0, 1, 0, 0, 0, 1], 'no rotation: identity');
  const quarter = rotationMatrix([0, 0, Math.SQRT1_2, Math.SQRT1_2]);  // 90° about z: x → y
  assertClose(quarter, [0, 1, 0, -1, 0, 0, 0, 0, 1], 1e-7, '90° about z');
  const [draw] = decodeBinaryState(binaryState({ seq: 1, version: 1, time: 0, texture: 'white', draws: [
    { mesh: 'cube', program: 'scene', axis: [0, 0, 1], angle: Math.PI / 2, t: [1, 2, 3], s: 2 },
  ] }), TEXTURES).draws;
  assertClose(draw.mv, [0, 2, 0, 0, -2, 0, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1], 1e-4, 'T·R·S');
  const jpeg = Uint8Array.of(0xff, 0xd8, 0xff, 0xe0, 0, 0).buffer;
  assert.equal(isFrameState(jpeg), false);
  assert.throws(() => decodeBinaryState(jpeg, TEXTURES), /no LSF1 magic/);
  assert.throws(() => decodeBinaryState(binaryState({ seq: 1, version: 1, time: 0, texture: 'white', draws: OBJECTS }).slice(0, 150), TEXTURES), /too short/);
  assert.throws(() => stateFromJson({ ...jsonState({ seq: 1, version: 1, time: 0, texture: 'white', draws: [] }), projection: [1, 2] }), /projection/);
});

// --- shaders -----------------------------------------------------------------------------

test('shader splice: #version, the defines, #line 1 1, lighting.glsl, #line 2 0, the rest', async () => {
  const vert = await shaderText('scene.vert');
  const lighting = await shaderText('lighting.glsl');
  const text = spliceShader(vert, ['PER_FRAGMENT', 'BLINN'], [lighting]);
  const vertLines = vert.split('\n');
  const lightingLines = lighting.replace(/\n$/, '').split('\n');
  const lines = text.split('\n');
  assert.equal(lines[0], '#version 300 es');
  assert.deepEqual(lines.slice(1, 4), ['#define PER_FRAGMENT 1', '#define BLINN 1', '#line 1 1']);
  assert.deepEqual(lines.slice(4, 4 + lightingLines.length), lightingLines, 'lighting.glsl, whole');
  assert.equal(lines[4 + lightingLines.length], '#line 2 0');
  assert.deepEqual(lines.slice(5 + lightingLines.length), vertLines.slice(1), 'the rest of scene.vert, from its line 2');
  assert.equal(text, `${vertLines[0]}\n#define PER_FRAGMENT 1\n#define BLINN 1\n#line 1 1\n${lighting}${lighting.endsWith('\n') ? '' : '\n'}#line 2 0\n${vertLines.slice(1).join('\n')}`);
  const marker = await shaderText('marker.vert');
  assert.equal(spliceShader(marker), marker, 'nothing to splice: the file as it is');
  assert.equal(spliceShader('#version 300 es\nvoid main(){}', [], ['float x;']), '#version 300 es\n#line 1 1\nfloat x;\n#line 2 0\nvoid main(){}');
  assert.deepEqual(VARIANTS, [[], ['BLINN'], ['PER_FRAGMENT'], ['PER_FRAGMENT', 'BLINN']]);
  assert.equal(variantIndex({ shading: 'vertex', material: { specular_model: 'phong' } }), 0);
  assert.equal(variantIndex({ shading: 'vertex', material: { specular_model: 'blinn' } }), 1);
  assert.equal(variantIndex({ shading: 'fragment', material: { specular_model: 'phong' } }), 2);
  assert.equal(variantIndex({ shading: 'fragment', material: { specular_model: 'blinn' } }), 3);
});

test('the vertex shader gets lighting.glsl then deform.glsl, the fragment shader lighting.glsl only', async () => {
  assert.ok(SHADER_FILES.includes('deform.glsl'), 'deform.glsl is fetched with the others');
  assert.deepEqual(VERTEX_INCLUDES, ['lighting.glsl', 'deform.glsl']);
  assert.deepEqual(FRAGMENT_INCLUDES, ['lighting.glsl']);
  const sources = Object.fromEntries(await Promise.all(SHADER_FILES.map(async (n) => [n, await shaderText(n)])));
  const texts = [];
  const gl = new Proxy({}, {
    get(target, prop) {
      if (prop === 'shaderSource') return (shader, text) => texts.push(text);
      if (prop === 'getShaderParameter' || prop === 'getProgramParameter') return () => true;
      if (prop === 'getActiveUniform') return () => null;
      if (typeof prop === 'string' && /^[A-Z_0-9]+$/.test(prop)) return prop;
      return () => ({});
    },
  });
  createPrograms(gl, sources);
  const [vert, frag] = texts;
  assert.equal(vert, spliceShader(sources['scene.vert'], [], [sources['lighting.glsl'], sources['deform.glsl']]));
  assert.equal(frag, spliceShader(sources['scene.frag'], [], [sources['lighting.glsl']]));
  assert.match(vert, /#line 1 2\n\/\/ The lecture's deformation/, 'deform.glsl is source string 2');
  assert.doesNotMatch(frag, /void deform\(/, 'the fragment shader has no deform()');
  const room = { ...sources, 'deform.glsl': 'void deform(inout vec3 p, inout vec3 n, vec3 t, vec2 c, vec3 w) {}\n' };
  texts.length = 0;
  createPrograms(gl, room);
  assert.match(texts[0], /#line 1 2\nvoid deform\(inout vec3 p/, "a room's own deform.glsl in its place");
});

test('shader errors name the file and line: source string 1 is lighting.glsl', () => {
  const includes = ['lighting.glsl'];
  assert.match(compileErrorMessage('scene.frag', includes, "ERROR: 0:9: 'this' : syntax error\n"), /^scene\.frag:9: shader compile error:\nERROR: 0:9:/);
  assert.match(compileErrorMessage('scene.vert', includes, "ERROR: 1:20: 'is' : syntax error"), /^lighting\.glsl:20: /);
  assert.match(compileErrorMessage('scene.frag', includes, '0:7(3): error: syntax error'), /^scene\.frag:7: /, "Mesa's form");
  assert.match(compileErrorMessage('marker.frag', [], 'ERROR: 1:5: odd'), /^marker\.frag:5: /, 'no includes: the file itself');
  assert.match(compileErrorMessage('scene.frag', includes, 'out of memory'), /^scene\.frag:\?: shader compile error:\nout of memory$/);
});

// --- uniforms through a recording WebGL stand-in ---------------------------------------

/** A WebGL 2 context that records every call; enough for SceneRenderer and RenderTarget. */
function recordingGl() {
  const constants = {
    FLOAT: 5126, FLOAT_VEC2: 35664, FLOAT_VEC3: 35665, FLOAT_VEC4: 35666, INT: 5124, BOOL: 35670,
    FLOAT_MAT3: 35675, FLOAT_MAT4: 35676, SAMPLER_2D: 35678, FRAMEBUFFER_COMPLETE: 36053, MAX_SAMPLES: 36183,
  };
  const calls = [];
  const gl = new Proxy({ canvas: { width: 0, height: 0 } }, {
    get(target, prop) {
      if (prop in target) return target[prop];
      if (prop in constants) return constants[prop];
      if (typeof prop !== 'string' || /^[A-Z_0-9]+$/.test(prop)) return 0x1000 + String(prop).length;  // any other enum
      return (...args) => {
        calls.push([prop, ...args]);
        if (prop === 'checkFramebufferStatus') return constants.FRAMEBUFFER_COMPLETE;
        if (prop === 'getParameter') return 4;
        if (prop === 'isContextLost') return false;
        return { made: prop };
      };
    },
  });
  return { gl, calls, constants };
}

test('scene renderer: lighting uniforms by x-uniform from the params of the state, the rest from the state', async () => {
  const { SceneRenderer, uniformBindings } = await load('render/scene-renderer.js');
  const { gl, calls, constants: c } = recordingGl();
  const schema = {
    properties: {
      light: { type: 'object', properties: { position: { type: 'array', 'x-uniform': 'uLightPosition' }, marker: { type: 'boolean' } } },
      material: { type: 'object', properties: { shininess: { type: 'number', 'x-uniform': 'uShininess' } } },
      animation: { type: 'object', properties: { deform: { type: 'number', 'x-uniform': 'uDeform' } } },
      // A parameter the page has never heard of: set because the shader has its uniform.
      future: { type: 'object', properties: { glow: { type: 'boolean', 'x-uniform': 'uGlow' } } },
    },
  };
  const bindings = uniformBindings(schema);
  assert.deepEqual(bindings.map((b) => `${b.path}→${b.uniform}`),
    ['light.position→uLightPosition', 'material.shininess→uShininess', 'animation.deform→uDeform', 'future.glow→uGlow']);
  const program = (name, uniforms) => ({ program: name, uniforms: new Map(Object.entries(uniforms).map(([u, type]) => [u, { location: `${name}.${u}`, type }])) });
  const sceneUniforms = {
    uLightPosition: c.FLOAT_VEC3, uShininess: c.FLOAT, uDeform: c.FLOAT, uGlow: c.BOOL, uPhase: c.FLOAT,
    uSampler: c.SAMPLER_2D, uPMatrix: c.FLOAT_MAT4, uMVMatrix: c.FLOAT_MAT4, uNMatrix: c.FLOAT_MAT3,
  };
  const programs = {
    scene: ['v0', 'v1', 'v2', 'v3'].map((n) => program(n, sceneUniforms)),
    marker: program('marker', { uMVMatrix: c.FLOAT_MAT4, uPMatrix: c.FLOAT_MAT4, uColor: c.FLOAT_VEC3 }),
  };
  const meshes = new Map(MESH_NAMES.map((name) => [name, { vao: name, count: 36 }]));
  let textureReady = false;
  const renderer = new SceneRenderer(gl, { programs, meshes, textures: { get: () => (textureReady ? 'tex' : null) }, bindings });
  const state = decodeBinaryState(binaryState({ seq: 3, version: 9, time: 1, texture: 'checker', draws: OBJECTS }), TEXTURES);
  const params = {
    shading: 'fragment', material: { specular_model: 'blinn', shininess: 64 }, light: { position: [1, 2, 3] },
    animation: { deform: 0.5 }, future: { glow: true }, render: { samples: 0 },
  };
  assert.equal(renderer.draw(state, params), false, 'no texture yet: nothing drawn');
  assert.equal(calls.filter(([f]) => f === 'drawElements').length, 0);
  textureReady = true;
  assert.equal(renderer.draw(state, params), true);
  const use = calls.filter(([f]) => f === 'useProgram').map(([, p]) => p);
  assert.deepEqual(use, ['v3', 'marker'], 'fragment + blinn: variant 3, then the marker');
  const set = (fn, location) => calls.filter(([f, l]) => f === fn && l === location).map(([, , ...v]) => v);
  assert.deepEqual(set('uniform3fv', 'v3.uLightPosition'), [[[1, 2, 3]]]);
  assert.deepEqual(set('uniform1f', 'v3.uShininess'), [[64]]);
  assert.deepEqual(set('uniform1i', 'v3.uGlow'), [[1]], 'a boolean as the shader declares it');
  assert.deepEqual(set('uniform1f', 'v3.uDeform').at(-1), [state.deform], "uDeform last from the state");
  assert.deepEqual(set('uniform1f', 'v3.uPhase'), [[state.phase]]);
  assert.deepEqual(set('uniform1i', 'v3.uSampler'), [[0]]);
  assert.equal(set('uniformMatrix4fv', 'v3.uMVMatrix').length, 3, 'one model-view per scene draw');
  assert.equal(set('uniformMatrix3fv', 'v3.uNMatrix').length, 3);
  assert.deepEqual(set('uniform3fv', 'marker.uColor'), [[state.markerColour]]);
  assert.equal(calls.filter(([f]) => f === 'drawElements').length, OBJECTS.length);
  const order = calls.map(([f]) => f);
  assert.ok(order.indexOf('clear') < order.indexOf('drawElements'));
  assert.ok(order.includes('blitFramebuffer'), 'drawn offscreen, then copied to the canvas');
  assert.deepEqual([gl.canvas.width, gl.canvas.height], [640, 480], 'the canvas takes the stream size');
  assert.deepEqual(calls.filter(([f]) => f === 'frontFace' || f === 'cullFace').map(([f]) => f), ['cullFace', 'frontFace']);
  assert.throws(() => renderer.draw({ ...state, draws: [{ ...state.draws[0], mesh: 'teapot' }] }, params), /teapot/);
});

test('meshes: every mesh of a frame state from scene.glb, each attribute at its location; a missing one is named', async () => {
  const { createMeshes, ATTRIBUTES } = await load('render/meshes.js');
  const { json, bin } = interleavedMesh(3, [0, 1, 2]);
  json.meshes = MESH_NAMES.map((name) => ({ ...json.meshes[0], name }));
  const { gl, calls } = recordingGl();
  const meshes = createMeshes(gl, new Glb(buildGlb(json, bin)));
  assert.deepEqual([...meshes.keys()], MESH_NAMES);
  assert.equal(meshes.get('torus').count, 3);
  const pointers = calls.filter(([f]) => f === 'vertexAttribPointer').slice(0, 6).map(([, location, size]) => [location, size]);
  assert.deepEqual(pointers, Object.values(ATTRIBUTES), 'aVertexPosition … aWeight at 0 … 5');
  const uploads = calls.filter(([f, target]) => f === 'bufferData' && target !== undefined).slice(0, 2).map(([, , data]) => [...data]);
  assert.deepEqual(uploads, [[0, 1, 2, 100, 101, 102, 200, 201, 202], [3, 4, 5, 103, 104, 105, 203, 204, 205]], 'positions, then normals, packed');
  json.meshes = json.meshes.filter((m) => m.name !== 'torus');
  assert.throws(() => createMeshes(recordingGl().gl, new Glb(buildGlb(json, bin))), /scene\.glb has no mesh "torus"/);
});

// --- the page's other new parts ----------------------------------------------------------

test('params by version: exact, else the newest before it; a restarted server starts over', async () => {
  const { ParamsHistory } = await load('params-history.js');
  const h = new ParamsHistory(3);
  assert.equal(h.get(1), null);
  h.add(5, { v: 5 });
  h.add(7, { v: 7 });
  assert.deepEqual(h.get(7), { v: 7 });
  assert.deepEqual(h.get(6), { v: 5 }, 'a state of version 6: the document it was computed with');
  assert.deepEqual(h.get(4), { v: 5 }, 'older than any: the oldest known');
  h.add(8, { v: 8 });
  h.add(9, { v: 9 });
  assert.deepEqual(h.entries.map((e) => e.version), [7, 8, 9], 'only the last few are kept');
  h.add(2, { v: 2 });
  assert.deepEqual(h.entries.map((e) => e.version), [2], 'versions restart: the newer ones are gone');
  h.add(NaN, { v: 0 });
  assert.equal(h.entries.length, 1);
});

test('picture comparison: PSNR, the share of pixels off by more than 3/255, the difference image', async () => {
  const { compareRgba, formatPsnr, formatShare } = await load('image-compare.js');
  const w = 10;
  const h = 10;
  const a = new Uint8ClampedArray(w * h * 4).fill(100);
  const same = compareRgba(a, a.slice(), w, h);
  assert.deepEqual([same.psnr, same.offShare, same.maxDiff], [Infinity, 0, 0]);
  assert.equal(formatPsnr(same.psnr), '∞ dB');
  const b = a.slice();
  b[0] = 103;             // pixel 0: off by 3 in red: within
  b[4 * 1 + 1] = 104;     // pixel 1: off by 4 in green: off
  b[4 * 2 + 3] = 0;       // pixel 2: alpha only: not compared
  const r = compareRgba(a, b, w, h);
  assert.equal(r.offShare, 1 / 100);
  assert.equal(r.maxDiff, 4);
  const mse = (9 + 16) / (3 * w * h);
  assert.ok(Math.abs(r.psnr - 10 * Math.log10(255 * 255 / mse)) < 1e-9);
  assert.deepEqual([...r.diff.subarray(4, 8)].slice(0, 1), [255], 'the pixel off shows red');
  assert.equal(r.diff[0], r.diff[2], 'a pixel within shows grey');
  assert.equal(formatShare(0.0003), '0.03 %');
  assert.equal(formatPsnr(48.34), '48.3 dB');
  assert.throws(() => compareRgba(a, b.subarray(0, 8), w, h), /smaller/);
});

test('?render= picks the mode; anything else is server', async () => {
  const { renderModeFromLocation } = await load('render-modes.js');
  const at = (search) => ({ search });
  assert.equal(renderModeFromLocation(at('')), 'server');
  assert.equal(renderModeFromLocation(at('?render=browser')), 'browser');
  assert.equal(renderModeFromLocation(at('?room=lab1&render=Compare')), 'compare');
  assert.equal(renderModeFromLocation(at('?render=side')), 'side', 'side by side (browser where the room has no shader of its own)');
  assert.equal(renderModeFromLocation(at('?render=gpu')), 'server');
});

/** A stand-in WebSocket whose messages the test delivers. */
class FakeSocket {
  constructor(url) {
    this.url = url;
    this.readyState = 0;
    this.sent = [];
    FakeSocket.last = this;
  }

  send(text) { this.sent.push(JSON.parse(text)); }
  close() {}
  open() { this.readyState = 1; this.onopen(); }
  deliver(data) { this.onmessage({ data }); }
}

test('the WebSocket tells frame states (binary LSF1 or JSON "state") from JPEG frames', async () => {
  const { Connection } = await load('connection.js');
  const c = new Connection('ws://h/ws', { WebSocketImpl: FakeSocket });
  const seen = [];
  c.addEventListener('frame', (e) => seen.push(['frame', e.detail.meta?.seq, e.detail.blob.type, e.detail.blob.size]));
  c.addEventListener('framestate', (e) => seen.push(['state', e.detail.buffer ? 'binary' : 'json', e.detail.bytes]));
  c.addEventListener('message', (e) => seen.push(['message', e.detail.type]));
  c.start();
  const ws = FakeSocket.last;
  assert.equal(ws.binaryType, 'arraybuffer');
  ws.open();
  ws.deliver('{"type":"frame","seq":4,"bytes":6}');
  ws.deliver(Uint8Array.of(0xff, 0xd8, 0xff, 0xe0, 1, 2).buffer);
  const lsf = binaryState({ seq: 5, version: 1, time: 0, texture: 'white', draws: OBJECTS });
  ws.deliver(lsf);
  const text = JSON.stringify(jsonState({ seq: 6, version: 1, time: 0, texture: 'white', draws: [] }));
  ws.deliver(text);
  ws.deliver('{"type":"view","render":"browser","format":"binary"}');
  assert.deepEqual(seen, [
    ['frame', 4, 'image/jpeg', 6],
    ['state', 'binary', lsf.byteLength],
    ['state', 'json', text.length],
    ['message', 'view'],
  ]);
  c.stop();
});

test('server link: "view" asks for frame states, again after a reconnect; a refusal or MJPEG falls back', async () => {
  const { ServerLink } = await load('server-link.js');
  const { ParamsStore } = await load('params-store.js');
  const socket = new EventTarget();
  Object.assign(socket, {
    supported: true, state: 'idle', sent: [],
    start() {},
    send(message) { if (this.state !== 'open') return false; this.sent.push(message); return true; },
    emit(type, detail) {
      if (type === 'state') this.state = detail.state;
      this.dispatchEvent(Object.assign(new Event(type), { detail }));
    },
  });
  const states = [];
  const views = [];
  const refused = [];
  const link = new ServerLink({
    connection: socket,
    api: { async params() { return { doc: {}, version: 1 }; } },
    store: new ParamsStore(),
    token: () => '',
    view: { push() {}, reset() {}, show() {}, last: {} },
    mjpeg: { start() {}, stop() {} },
    onStatus: () => {},
    onState: (d) => states.push(d),
    onView: (m) => views.push(m.render),
    onViewRefused: (why) => refused.push(why),
    senderOptions: { schedule: (fn) => fn() },
    viewRetryMs: 50,
  });
  link.start();
  link.setRender('browser');
  assert.deepEqual(socket.sent, [], 'not connected yet');
  // (the connection's first messages: auth only when there is a token)
  socket.emit('state', { state: 'open' });
  assert.deepEqual(socket.sent, [{ type: 'view', render: 'browser' }], 'sent once the socket opens');
  socket.emit('message', { type: 'view', render: 'browser', format: 'binary' });
  assert.deepEqual(views, ['browser']);
  socket.emit('framestate', { buffer: new ArrayBuffer(4), bytes: 4 });
  assert.equal(states.length, 1);
  socket.emit('state', { state: 'waiting', retryAt: 0, failedOpens: 0, everOpened: true });
  socket.emit('state', { state: 'open' });
  assert.deepEqual(socket.sent.at(-1), { type: 'view', render: 'browser' }, 'a new connection starts with JPEG frames: asked again');
  socket.emit('message', { type: 'error', error: 'unknown type "view"', path: '/type' });
  assert.deepEqual(refused, ['unknown type "view"'], 'a server without frame states');
  link.setRender('server');
  assert.deepEqual(socket.sent.at(-1), { type: 'view', render: 'server' });
  const sent = socket.sent.length;
  await new Promise((resolve) => setTimeout(resolve, 80));
  assert.equal(socket.sent.length, sent + 1, 'unanswered (dropped by the rate limit?): sent again');
  socket.emit('message', { type: 'view', render: 'server', format: 'jpeg' });
  await new Promise((resolve) => setTimeout(resolve, 80));
  assert.equal(socket.sent.length, sent + 1, 'answered: not again');
  link.startMjpeg();
  link.setRender('browser');
  assert.deepEqual(refused.at(-1), 'mjpeg', 'no WebSocket: no frame states');
  link.stopMjpeg();  // ends its params poll
});

test('snapshot names: a PNG for a frame the page drew', async () => {
  const { snapshotName } = await load('snapshot.js');
  const at = new Date('2024-05-06T07:08:09.123Z');
  assert.equal(snapshotName('default', at, 42, 'png'), 'litstream-default-20240506-070809-v42.png');
  assert.equal(snapshotName('default', at, 42), 'litstream-default-20240506-070809-v42.jpg');
});

test('the saved page: its frozen time from #t= or ?t=, its inlined bytes, its fetch over them', async () => {
  const { frozenTime, dataUrlBytes, inlineFetch } = await load('saved-page/main.js');
  const at = (href) => new URL(href);
  assert.equal(frozenTime(at('file:///tmp/p.html#t=2.75')), 2.75);
  assert.equal(frozenTime(at('file:///tmp/p.html?t=-1')), -1);
  assert.equal(frozenTime(at('file:///tmp/p.html?t=1#t=3')), 3, 'the hash first');
  for (const href of ['file:///tmp/p.html', 'file:///tmp/p.html#t=', 'file:///tmp/p.html#t=soon', 'file:///tmp/p.html#x=1']) {
    assert.equal(frozenTime(at(href)), null, href);
  }
  assert.deepEqual([...dataUrlBytes('data:image/png;base64,AAEC/w==')], [0, 1, 2, 255]);
  assert.throws(() => dataUrlBytes('data:text/plain,hi'), /base64/);
  const fetch = inlineFetch({
    shaders: { 'scene.vert': 'V' },
    shader: { lighting: { source: 'L' }, deform: { source: 'D' } },
    scene_glb: 'data:model/gltf-binary;base64,Z2xURg==',
    texture: { name: 'checker', url: 'data:image/png;base64,iVBO' },
  });
  assert.equal(await (await fetch(new URL('lighting.glsl', 'inline:/shaders/').href)).text(), 'L', "the room's own lighting.glsl");
  assert.equal(await (await fetch('inline:/shaders/deform.glsl')).text(), 'D');
  assert.equal(await (await fetch('inline:/shaders/scene.vert')).text(), 'V');
  assert.equal(new TextDecoder().decode(await (await fetch('inline:/scene.glb')).arrayBuffer()), 'glTF');
  const texture = await (await fetch('inline:/textures/checker')).blob();
  assert.equal(texture.type, 'image/png');
  assert.equal((await fetch('inline:/textures/white')).status, 404, 'only what the page holds');
});
