// The teacher's REST calls (docs/classroom.md), each with the admin token: the class patch,
// locks, the spotlight, the class's shader and a new class. Every answer comes back as {status, body}; the caller
// says what happened. DOM-free: fetch is injectable.

export class ClassApi {
  /**
   * @param {URL} base  the server's root (the page's ../)
   * @param {{token: () => string, klass: string, fetch?: typeof fetch}} o  klass: ?class= of
   *        every class action ("" : the whole server)
   */
  constructor(base, { token, klass, fetch = (...args) => globalThis.fetch(...args) }) {
    this.base = base;
    this.token = token;
    this.klass = klass;
    this.fetch = fetch;
  }

  url(path) {
    const url = new URL(path, this.base);
    if (this.klass && path.startsWith('api/class/')) url.searchParams.set('class', this.klass);
    return url;
  }

  async call(method, path, body) {
    const headers = { Authorization: `Bearer ${this.token()}` };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    const res = await this.fetch(this.url(path), {
      method, headers, body: body === undefined ? undefined : JSON.stringify(body), cache: 'no-store',
    });
    let answer = null;
    try { answer = await res.json(); } catch { /* 204 and the like */ }
    return { status: res.status, body: answer };
  }

  listing() {
    const url = new URL('api/rooms', this.base);
    if (this.klass) url.searchParams.set('class', this.klass);
    return this.fetch(url, { cache: 'no-store' }).then((r) => r.json());
  }

  patch(rooms, patch) { return this.call('POST', 'api/class/patch', { rooms, patch }); }
  reset(rooms) { return this.call('POST', 'api/class/patch', { rooms, reset: true }); }
  /** Locks (on) or unlocks the rooms in one request; rooms "*": every room of the class. */
  lock(rooms, on) { return this.call(on ? 'POST' : 'DELETE', 'api/class/lock', { rooms }); }
  spotlight(room) { return this.call('POST', 'api/class/spotlight', { room }); }
  endSpotlight() { return this.call('DELETE', 'api/class/spotlight'); }
  /** {lighting, deform} (null: the lecture's) to every room of the class, or to none. */
  pushShader(files) { return this.call('POST', 'api/class/shader', files); }
  resetShader() { return this.call('DELETE', 'api/class/shader'); }
  makeClass(prefix, count) { return this.call('POST', 'api/class/rooms', { prefix, count }); }
}
