// The server's REST side for one room: the schema, the params (read and merge-patched), one
// frame. Used when WebSockets do not get through and for what the WebSocket does not carry.
// DOM-free: fetch is injectable.

/** The params version the server names in its answer's header; NaN when it names none. */
export function versionOf(response) {
  return Number(response.headers.get('X-Litstream-Version') ?? NaN);
}

export class RestApi {
  /**
   * @param {{schema: string, params: string, frame: string}} endpoints  from endpoints.js
   * @param {{token?: () => string, fetch?: typeof fetch}} [options]  token: the room's token,
   *        sent as a Bearer header with writes
   */
  constructor(endpoints, { token = () => '', fetch = (...args) => globalThis.fetch(...args) } = {}) {
    this.endpoints = endpoints;
    this.token = token;
    this.fetch = fetch;
  }

  /** The parameter schema (asked for once, for the panel and the renderer); throws when the answer is not one. */
  schema() {
    this.schemaAnswer ??= this.fetchSchema().catch((err) => {
      this.schemaAnswer = null;  // asked again next time
      throw err;
    });
    return this.schemaAnswer;
  }

  async fetchSchema() {
    const res = await this.fetch(this.endpoints.schema, { cache: 'no-store' });
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    const schema = await res.json();
    if (!schema || typeof schema !== 'object' || !schema.properties) throw new Error('not a schema');
    return schema;
  }

  /** {doc, version} of the room's params, or null when the server cannot be read. */
  async params() {
    try {
      const res = await this.fetch(this.endpoints.params, { cache: 'no-store' });
      if (!res.ok) return null;
      return { doc: await res.json(), version: versionOf(res) };
    } catch {
      return null;
    }
  }

  /**
   * Sends one merge patch. Answers {outcome: 'applied', doc, version}, {outcome: 'rate-limited',
   * retryAfterMs} or {outcome: 'refused', error, path}; throws when the server is not reached.
   */
  async patch(patch) {
    const token = this.token();
    const res = await this.fetch(this.endpoints.params, {
      method: 'PATCH',
      headers: {
        'Content-Type': 'application/merge-patch+json',
        ...(token ? { Authorization: `Bearer ${token}` } : {}),
      },
      body: JSON.stringify(patch),
    });
    const body = await res.json().catch(() => null);
    if (res.status === 429) {
      return { outcome: 'rate-limited', retryAfterMs: 1000 * (Number(res.headers.get('Retry-After')) || 1) };
    }
    if (!res.ok) return { outcome: 'refused', error: body?.error ?? `HTTP ${res.status}`, path: body?.path };
    return { outcome: 'applied', doc: body, version: versionOf(res) };
  }

  /**
   * The room's shader: {lighting: {source, origin}, deform: {source, origin}, version[, fallback]}
   * (GET …/shader); throws with the HTTP status when refused.
   */
  async shader() {
    const res = await this.fetch(this.endpoints.shader, { cache: 'no-store' });
    if (!res.ok) throw new Error(`GET shader: HTTP ${res.status}`);
    return res.json();
  }

  /** The room's current frame as a JPEG Blob; throws with the HTTP status when refused. */
  async frame() {
    const res = await this.fetch(this.endpoints.frame, { cache: 'no-store' });
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    return res.blob();
  }
}
