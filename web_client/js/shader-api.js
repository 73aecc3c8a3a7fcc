// The Shader panel's writes over REST: PUT and DELETE /api/rooms/{room}/shader (an Apply or a
// reset while the WebSocket does not get through), and the lecture's own files
// (/shaders/lighting.glsl, the reference of "Show the difference"); the room's shader is read
// with RestApi.shader(). DOM-free: fetch is injectable.

export class ShaderApi {
  /**
   * @param {{shader: string, shaders: string}} endpoints  from endpoints.js
   * @param {{token?: () => string, fetch?: typeof fetch}} [options]  token: the room's token,
   *        sent as a Bearer header with writes
   */
  constructor(endpoints, { token = () => '', fetch = (...args) => globalThis.fetch(...args) } = {}) {
    this.endpoints = endpoints;
    this.token = token;
    this.fetch = fetch;
  }

  /** The text of the lecture's file `name` ("lighting" or "deform"); throws when it cannot be read. */
  async lecture(name) {
    const res = await this.fetch(new URL(`${name}.glsl`, this.endpoints.shaders).href);
    if (!res.ok) throw new Error(`HTTP ${res.status}`);
    return res.text();
  }

  /**
   * PUT `request` ({lighting?, deform?}, null: the lecture's). Answers {ok: true, doc} or
   * {ok: false, status, error, errors}, as the WebSocket's "shader" and "error" messages do;
   * throws when the server is not reached.
   */
  put(request) {
    return this.write('PUT', request);
  }

  /** DELETE: back to the lecture's files; answers as put() does. */
  remove() {
    return this.write('DELETE');
  }

  async write(method, request) {
    const token = this.token();
    const res = await this.fetch(this.endpoints.shader, {
      method,
      headers: {
        ...(request ? { 'Content-Type': 'application/json' } : {}),
        ...(token ? { Authorization: `Bearer ${token}` } : {}),
      },
      ...(request ? { body: JSON.stringify(request) } : {}),
    });
    const body = await res.json().catch(() => null);
    if (res.ok) return { ok: true, doc: body };
    return {
      ok: false,
      status: res.status,
      error: body?.error ?? `HTTP ${res.status}`,
      errors: Array.isArray(body?.errors) ? body.errors : [],
    };
  }
}
