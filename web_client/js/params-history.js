// The last few params documents by version, so that a frame state is drawn with the params it
// was computed with (the "params" message of a version arrives before its frame states), not
// with whatever arrived since.

export class ParamsHistory {
  constructor(keep = 32) {
    this.keep = keep;
    this.entries = [];  // {version, params}, oldest first
  }

  /** Adds a document. A version not above the newest (a restarted server) drops the newer ones. */
  add(version, params) {
    if (!Number.isFinite(version) || !params || typeof params !== 'object') return;
    this.entries = this.entries.filter((e) => e.version < version);
    this.entries.push({ version, params });
    if (this.entries.length > this.keep) this.entries.shift();
  }

  /** The document of `version`; else the newest one before it; else the oldest known; null when none. */
  get(version) {
    let best = null;
    for (const e of this.entries) if (e.version <= version) best = e;
    return (best ?? this.entries[0])?.params ?? null;
  }
}
