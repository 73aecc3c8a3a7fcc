// GLB (binary glTF 2.0) in: the JSON chunk and the BIN chunk, and each accessor as a tightly
// packed typed array (copied out of an interleaved bufferView when it has a byteStride), so
// that the meshes can be uploaded one attribute per buffer, as the lecture's samples do.

const MAGIC = 0x46546c67;       // "glTF"
const CHUNK_JSON = 0x4e4f534a;  // "JSON"
const CHUNK_BIN = 0x004e4942;   // "BIN\0"

/** glTF componentType → typed array. */
const COMPONENTS = {
  5120: Int8Array, 5121: Uint8Array, 5122: Int16Array, 5123: Uint16Array, 5125: Uint32Array, 5126: Float32Array,
};

/** glTF accessor type → components per element. */
const SIZES = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

export class Glb {
  /** @param {ArrayBuffer} buffer  a whole .glb file; throws with what is wrong when it is not one */
  constructor(buffer) {
    const view = new DataView(buffer);
    if (buffer.byteLength < 20 || view.getUint32(0, true) !== MAGIC) throw new Error('not a GLB file (no glTF magic)');
    if (view.getUint32(4, true) !== 2) throw new Error(`GLB version ${view.getUint32(4, true)}, not 2`);
    const length = Math.min(view.getUint32(8, true), buffer.byteLength);
    this.json = null;
    this.bin = null;  // Uint8Array over the BIN chunk
    for (let at = 12; at + 8 <= length;) {
      const size = view.getUint32(at, true);
      const type = view.getUint32(at + 4, true);
      const body = new Uint8Array(buffer, at + 8, Math.min(size, length - at - 8));
      if (type === CHUNK_JSON && !this.json) this.json = JSON.parse(new TextDecoder().decode(body));
      else if (type === CHUNK_BIN && !this.bin) this.bin = body;
      at += 8 + size + ((4 - (size % 4)) % 4);  // chunks are 4-byte aligned
    }
    if (!this.json) throw new Error('GLB without a JSON chunk');
  }

  /** Accessor `index` as a packed typed array of count × components (a copy when interleaved). */
  accessor(index) {
    const acc = this.json.accessors?.[index];
    if (!acc) throw new Error(`glTF accessor ${index} does not exist`);
    const Type = COMPONENTS[acc.componentType];
    const size = SIZES[acc.type];
    if (!Type || !size) throw new Error(`glTF accessor ${index}: unsupported ${acc.componentType} ${acc.type}`);
    const out = new Type(acc.count * size);
    if (acc.bufferView === undefined) return out;  // glTF: no bufferView means all zeros
    const bv = this.json.bufferViews[acc.bufferView];
    if (!this.bin || (bv.buffer ?? 0) !== 0) throw new Error(`glTF accessor ${index}: its data is not in the BIN chunk`);
    const elementBytes = size * Type.BYTES_PER_ELEMENT;
    const stride = bv.byteStride || elementBytes;
    const start = (bv.byteOffset ?? 0) + (acc.byteOffset ?? 0);
    if (acc.count > 0 && start + stride * (acc.count - 1) + elementBytes > (bv.byteOffset ?? 0) + bv.byteLength) {
      throw new Error(`glTF accessor ${index} runs past its bufferView`);
    }
    // A DataView read per component: the BIN chunk's offset in the file need not be aligned.
    const data = new DataView(this.bin.buffer, this.bin.byteOffset, this.bin.byteLength);
    const read = READERS[acc.componentType];
    const bytes = Type.BYTES_PER_ELEMENT;
    for (let i = 0; i < acc.count; i++) {
      const base = start + i * stride;
      for (let c = 0; c < size; c++) out[i * size + c] = read(data, base + c * bytes);
    }
    return out;
  }

  /** The first primitive of the mesh named `name`, or null: {attributes: {NAME: typed array}, indices, mode}. */
  mesh(name) {
    const mesh = (this.json.meshes ?? []).find((m) => m.name === name);
    const prim = mesh?.primitives?.[0];
    if (!prim) return null;
    const attributes = {};
    for (const [attr, index] of Object.entries(prim.attributes)) attributes[attr] = this.accessor(index);
    return {
      attributes,
      indices: prim.indices === undefined ? null : this.accessor(prim.indices),
      mode: prim.mode ?? 4,
    };
  }

  /** The names of the meshes in the file. */
  meshNames() {
    return (this.json.meshes ?? []).map((m) => m.name);
  }
}

const READERS = {
  5120: (d, o) => d.getInt8(o),
  5121: (d, o) => d.getUint8(o),
  5122: (d, o) => d.getInt16(o, true),
  5123: (d, o) => d.getUint16(o, true),
  5125: (d, o) => d.getUint32(o, true),
  5126: (d, o) => d.getFloat32(o, true),
};
