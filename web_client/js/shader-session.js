// What the Shader panel knows of the room's shader and of the student's change in flight,
// DOM-free: the room's files as last heard (GET /api/rooms/{room}/shader, then every "shader"
// message), what an Apply sends (only the files that differ from the room's; a file equal to
// the lecture's goes back to it), whether a "shader" message answers that Apply or comes from
// another viewer, and which "error" messages are the Apply's refusal.

export const FILES = ['lighting', 'deform'];

/** The room's shader document ({lighting: {source, origin}, deform, version, fallback?}), or null when it is not one. */
export function shaderDocument(msg) {
  if (!msg || typeof msg !== 'object' || !Number.isFinite(Number(msg.version))) return null;
  for (const file of FILES) {
    if (!msg[file] || typeof msg[file].source !== 'string') return null;
  }
  return {
    lighting: { source: msg.lighting.source, origin: msg.lighting.origin === 'room' ? 'room' : 'lecture' },
    deform: { source: msg.deform.source, origin: msg.deform.origin === 'room' ? 'room' : 'lecture' },
    version: Number(msg.version),
    fallback: typeof msg.fallback === 'string' && msg.fallback ? msg.fallback : null,
  };
}

/**
 * The errors of a refusal ({file, line, column, message}) of one file, by line: Map line ->
 * [{column, message}], line 0 for the file as a whole.
 */
export function errorsByLine(errors, file) {
  const lines = new Map();
  for (const e of errors ?? []) {
    if (e?.file !== file) continue;
    const line = Math.max(0, Math.floor(Number(e.line) || 0));
    if (!lines.has(line)) lines.set(line, []);
    lines.get(line).push({ column: Math.max(0, Math.floor(Number(e.column) || 0)), message: String(e.message ?? '') });
  }
  return lines;
}

/**
 * An "error" message that refuses a shader: one with the 400's `errors`, or, while an Apply
 * waits for its answer, one about the whole message or a file that names the shader (the room
 * is locked or protected, the checker is busy). Those are the only errors a "shader" message
 * gets (server/net/client_message.cpp, shader_api.cpp); a refused "params" patch names its
 * parameter's path, and never the shader.
 */
export function isShaderRefusal(msg, waiting) {
  if (!msg || typeof msg.error !== 'string') return false;
  if (Array.isArray(msg.errors)) return true;
  if (!waiting || msg.retry_after_ms !== undefined) return false;
  if (msg.error.startsWith('render failed')) return false;  // the room's frames, not the Apply
  const path = String(msg.path ?? '');
  return (path === '' || path.startsWith('/lighting') || path.startsWith('/deform')) && /shader/i.test(msg.error);
}

export class ShaderSession {
  constructor() {
    this.room = null;     // the room's shader document as last heard
    this.lecture = {};    // the lecture's files, by name, once known
    this.sent = null;     // the request of the Apply in flight: {lighting?, deform?} (null: the lecture's)
    this.heard = 0;       // "shader" messages received, to tell a GET's answer overtaken by one
    this.floor = -Infinity;  // a version below this one is older than what is known
  }

  /**
   * A new connection: a server restarted without --state-dir counts versions from 1 again, so
   * whatever comes next is the room's shader now.
   */
  reconnected() {
    this.floor = -Infinity;
  }

  /** The files of `texts` ({lighting, deform}) that differ from the room's. */
  edited(texts) {
    if (!this.room) return [];
    return FILES.filter((file) => typeof texts[file] === 'string' && texts[file] !== this.room[file].source);
  }

  /**
   * What Apply sends for `texts`: each edited file's text, or null where it is the lecture's
   * own text again (so that the room goes back to it rather than owning a copy). null when
   * nothing differs from the room's.
   */
  request(texts) {
    const files = this.edited(texts);
    if (!files.length) return null;
    const request = {};
    for (const file of files) request[file] = texts[file] === this.lecture[file] ? null : texts[file];
    return request;
  }

  /** The Apply of `request` went out; its answer is the next matching "shader" message, or an error. */
  sending(request) {
    this.sent = request;
  }

  /** The Apply was refused (or could not be sent): nothing is in flight. */
  refused() {
    this.sent = null;
  }

  /** True when the room's document `doc` is what the Apply in flight asked for. */
  answers(doc) {
    if (!this.sent) return false;
    return Object.entries(this.sent).every(([file, source]) => (source === null
      ? doc[file].origin === 'lecture'
      : doc[file].origin === 'room' && doc[file].source === source));
  }

  /**
   * The room's shader is `doc`: a "shader" message, or the answer of a GET sent when `heard`
   * was `since`. 'applied' when it answers the Apply in flight, 'changed' otherwise, 'stale'
   * for a GET's answer that a newer message overtook.
   */
  received(doc, { since } = {}) {
    if (since === undefined) this.heard += 1;
    else if (since !== this.heard && doc.version < this.floor) return 'stale';
    this.floor = doc.version;
    // A file the room draws from the lecture is the lecture's text: no need to read it.
    for (const file of FILES) if (doc[file].origin === 'lecture') this.lecture[file] = doc[file].source;
    const ours = this.answers(doc);
    if (ours) this.sent = null;
    this.room = doc;
    return ours ? 'applied' : 'changed';
  }
}
