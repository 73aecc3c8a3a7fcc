// The room's shader as this page last heard it: the document of GET …/shader and of every
// "shader" message ({lighting: {source, origin}, deform: {source, origin}, version[, fallback]}),
// newest version wins, shared by the modules that use it (the browser renderer, the side by
// side view, the Shader panel); they subscribe instead of being called one by one. DOM-free.

export class RoomShader {
  /** @param {() => Promise<object>} load  GET …/shader (RestApi.shader) */
  constructor(load) {
    this.load = load;
    this.doc = null;       // the newest document, null until one arrives
    this.loading = null;   // the GET under way
    this.listeners = [];
  }

  /** Runs fn(doc) after every accepted document. */
  onChange(fn) {
    this.listeners.push(fn);
  }

  /** The version of the document held (NaN before any). */
  get version() {
    return Number(this.doc?.version ?? NaN);
  }

  /** True while the room draws a file of its own (lighting.glsl or deform.glsl). */
  get own() {
    return this.doc?.lighting?.origin === 'room' || this.doc?.deform?.origin === 'room';
  }

  /**
   * Takes a document: ignored unless both files have a source and its version is at least the
   * one held (a GET answered after a newer message must not undo it). True when taken.
   */
  set(doc) {
    const version = Number(doc?.version);
    if (typeof doc?.lighting?.source !== 'string' || typeof doc?.deform?.source !== 'string' || !Number.isFinite(version)) return false;
    if (version < this.version) return false;
    const changed = version !== this.version || doc.lighting.source !== this.doc.lighting.source || doc.deform.source !== this.doc.deform.source;
    this.doc = doc;
    if (changed) for (const fn of this.listeners) fn(doc);
    return true;
  }

  /** The document, read from the server first when none has come yet; rejects when it cannot be read. */
  async ready() {
    if (this.doc) return this.doc;
    this.loading ??= this.load().then((doc) => {
      this.loading = null;
      if (!this.set(doc) && !this.doc) throw new Error('GET shader: not a shader document');
      return this.doc;
    }, (err) => {
      this.loading = null;
      throw err;
    });
    return this.loading;
  }
}

/** The renderer's sources with the room's files in place of the lecture's (the names of createPrograms()). */
export function withRoomFiles(lectureSources, doc) {
  return { ...lectureSources, 'lighting.glsl': doc.lighting.source, 'deform.glsl': doc.deform.source };
}
