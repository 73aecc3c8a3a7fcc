// Frame states in: the binary "LSF1" message and the JSON {"type":"state"} message decoded into
// one shape, so that the renderer cannot tell them apart. The binary one places each draw by a
// quantised rotation, a translation and one uniform scale; from them uMVMatrix = T·R·S and
// uNMatrix = R (docs/browser-rendering.md). Matrices are column-major Float32Arrays.

import { MESH_NAMES } from './meshes.js';

export const MAGIC = 'LSF1';
const HEADER_BYTES = 132;
const DRAW_BYTES = 24;
const PROGRAMS = ['scene', 'marker'];

/**
 * @typedef {object} FrameState
 * @property {number} seq @property {number} version @property {number} time
 * @property {number} phase @property {number} deform @property {number} width @property {number} height
 * @property {string} texture  the texture's name
 * @property {number[]} background @property {number[]} markerColour  rgb in [0, 1]
 * @property {Float32Array} projection  4×4
 * @property {{mesh: string, program: 'scene'|'marker', mv: Float32Array, normal: Float32Array}[]} draws
 * @property {number} bytes  the message's size
 */

/** True when an ArrayBuffer starts with the frame-state magic (a JPEG starts with FF D8). */
export function isFrameState(buffer) {
  if (!(buffer instanceof ArrayBuffer) || buffer.byteLength < 4) return false;
  const b = new Uint8Array(buffer, 0, 4);
  return String.fromCharCode(b[0], b[1], b[2], b[3]) === MAGIC;
}

/**
 * Decodes a binary frame state. textures: the `texture` enum of the schema (the message holds
 * an index into it). Throws on a malformed message.
 * @returns {FrameState}
 */
export function decodeBinaryState(buffer, textures) {
  if (!isFrameState(buffer)) throw new Error('not a frame state (no LSF1 magic)');
  const d = new DataView(buffer);
  if (buffer.byteLength < HEADER_BYTES) throw new Error(`frame state of ${buffer.byteLength} bytes, under its ${HEADER_BYTES}-byte header`);
  const count = d.getUint16(4, true);
  if (buffer.byteLength < HEADER_BYTES + count * DRAW_BYTES) throw new Error(`frame state of ${buffer.byteLength} bytes, too short for ${count} draws`);
  const floats = (at, n) => Array.from({ length: n }, (_, i) => d.getFloat32(at + 4 * i, true));
  const textureIndex = d.getUint16(6, true);
  const draws = [];
  for (let k = 0; k < count; k++) {
    const at = HEADER_BYTES + k * DRAW_BYTES;
    const flags = d.getUint8(at + 1);
    const r = rotationMatrix(unpackRotation(flags >> 4, [0, 1, 2].map((i) => d.getInt16(at + 2 + 2 * i, true) / 32767)));
    draws.push({
      mesh: MESH_NAMES[d.getUint8(at)] ?? `mesh ${d.getUint8(at)}`,
      program: PROGRAMS[flags & 15] ?? `program ${flags & 15}`,
      mv: modelView(r, floats(at + 8, 3), d.getFloat32(at + 20, true)),
      normal: r,
    });
  }
  return {
    seq: d.getFloat64(8, true),
    version: d.getFloat64(16, true),
    time: d.getFloat64(24, true),
    phase: d.getFloat32(32, true),
    deform: d.getFloat32(36, true),
    width: d.getUint16(40, true),
    height: d.getUint16(42, true),
    texture: textures?.[textureIndex] ?? `texture ${textureIndex}`,
    background: floats(44, 3),
    markerColour: floats(56, 3),
    projection: Float32Array.from(floats(68, 16)),
    draws,
    bytes: buffer.byteLength,
  };
}

/** The JSON frame state's message in the same shape; `bytes`: its length as received. */
export function stateFromJson(msg, bytes = 0) {
  const matrix = (values, n, what) => {
    if (!Array.isArray(values) || values.length !== n) throw new Error(`frame state: ${what} is not ${n} numbers`);
    return Float32Array.from(values, Number);
  };
  return {
    seq: Number(msg.seq),
    version: Number(msg.version),
    time: Number(msg.time),
    phase: Number(msg.phase),
    deform: Number(msg.deform),
    width: Number(msg.width),
    height: Number(msg.height),
    texture: String(msg.texture),
    background: Array.from(msg.background ?? [0, 0, 0], Number),
    markerColour: Array.from(msg.marker_colour ?? [1, 1, 1], Number),
    projection: matrix(msg.projection, 16, 'projection'),
    draws: (msg.draws ?? []).map((draw, k) => ({
      mesh: String(draw.mesh),
      program: draw.program === 'marker' ? 'marker' : 'scene',
      mv: matrix(draw.mv, 16, `draws[${k}].mv`),
      normal: matrix(draw.normal, 9, `draws[${k}].normal`),
    })),
    bytes,
  };
}

/**
 * The unit quaternion [x, y, z, w] sent "smallest three": the component of index `dropped`
 * (the largest, made positive) left out, `rest` the other three in x y z w order.
 */
export function unpackRotation(dropped, rest) {
  const q = [];
  let k = 0;
  for (let i = 0; i < 4; i++) q.push(i === dropped ? 0 : rest[k++]);
  q[dropped] = Math.sqrt(Math.max(0, 1 - rest.reduce((sum, v) => sum + v * v, 0)));
  return q;
}

/** The rotation of unit quaternion [x, y, z, w] as a column-major 3×3 matrix (GLM's mat3_cast). */
export function rotationMatrix([x, y, z, w]) {
  return Float32Array.of(
    1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y),
    2 * (x * y - w * z), 1 - 2 * (x * x + z * z), 2 * (y * z + w * x),
    2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y),
  );
}

/** T·R·S for rotation r (column-major 3×3), translation t and uniform scale s: column-major 4×4. */
export function modelView(r, [tx, ty, tz], s) {
  return Float32Array.of(
    r[0] * s, r[1] * s, r[2] * s, 0,
    r[3] * s, r[4] * s, r[5] * s, 0,
    r[6] * s, r[7] * s, r[8] * s, 0,
    tx, ty, tz, 1,
  );
}
