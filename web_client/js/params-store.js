// The room's parameters as this page last heard them (document and version), shared by the
// modules that show them; they subscribe instead of being called one by one.

export class ParamsStore {
  constructor() {
    this.params = null;   // the latest params document, null until one arrives
    this.version = NaN;   // its version, NaN while unknown
    this.listeners = [];
  }

  /** Runs fn() after every accepted document. */
  onChange(fn) {
    this.listeners.push(fn);
  }

  /** Takes a document (ignored unless an object); a version that is not a number keeps the old one. */
  set(params, version) {
    if (!params || typeof params !== 'object') return false;
    this.params = params;
    if (Number.isFinite(version)) this.version = version;
    for (const fn of this.listeners) fn();
    return true;
  }
}
