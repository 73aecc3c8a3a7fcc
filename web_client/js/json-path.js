// Dotted JSON paths ("light.ambient", "light.position.0") and RFC 7386 merge patches:
// reading, writing, merging and checking whether a document already reflects a patch.

/** Splits "light.position.0" into ["light", "position", "0"]. */
export function splitPath(path) {
  return path === '' ? [] : path.split('.');
}

/** The value at a dotted path, or undefined. Array parts are indices. */
export function getPath(doc, path) {
  let node = doc;
  for (const key of splitPath(path)) {
    if (node === null || typeof node !== 'object') return undefined;
    node = node[key];
  }
  return node;
}

/** A merge patch that sets one leaf: patchFor("light.ambient", [1,1,1]) → {light:{ambient:[1,1,1]}}. */
export function patchFor(path, value) {
  const keys = splitPath(path);
  const root = {};
  let node = root;
  keys.forEach((key, i) => {
    if (i === keys.length - 1) node[key] = value;
    else node = node[key] = {};
  });
  return root;
}

function isObject(v) {
  return v !== null && typeof v === 'object' && !Array.isArray(v);
}

/**
 * RFC 7386 MergePatch(target, patch): objects merge key by key, null deletes, anything else
 * (arrays included) replaces. Returns a new value; the inputs are not changed.
 */
export function applyMergePatch(target, patch) {
  if (!isObject(patch)) return structuredCloneSafe(patch);
  const out = isObject(target) ? { ...target } : {};
  for (const [key, value] of Object.entries(patch)) {
    if (value === null) delete out[key];
    else out[key] = applyMergePatch(out[key], value);
  }
  return out;
}

/**
 * Combines two merge patches into one with the effect of applying a then b. Unlike
 * applyMergePatch, nulls in b are kept so that they still delete on the server.
 */
export function combinePatches(a, b) {
  if (!isObject(a) || !isObject(b)) return structuredCloneSafe(b);
  const out = { ...a };
  for (const [key, value] of Object.entries(b)) {
    out[key] = key in out && isObject(out[key]) && isObject(value)
      ? combinePatches(out[key], value)
      : structuredCloneSafe(value);
  }
  return out;
}

/** Whether applying patch to doc would leave doc unchanged (numbers compared with a tolerance). */
export function reflects(doc, patch, tolerance = 1e-6) {
  if (!isObject(patch)) return sameValue(doc, patch, tolerance);
  if (!isObject(doc)) return false;
  return Object.entries(patch).every(([key, value]) =>
    value === null ? !(key in doc) : reflects(doc[key], value, tolerance));
}

function sameValue(a, b, tolerance) {
  if (typeof a === 'number' && typeof b === 'number') return Math.abs(a - b) <= tolerance;
  if (Array.isArray(a) && Array.isArray(b)) {
    return a.length === b.length && a.every((x, i) => sameValue(x, b[i], tolerance));
  }
  if (isObject(a) && isObject(b)) return reflects(a, b, tolerance) && reflects(b, a, tolerance);
  return a === b;
}

/** Every leaf path of a patch: {light:{ambient:[..]}} → ["light.ambient"]. */
export function leafPaths(patch, prefix = '') {
  if (!isObject(patch)) return [prefix];
  return Object.entries(patch).flatMap(([key, value]) =>
    leafPaths(value, prefix ? `${prefix}.${key}` : key));
}

function structuredCloneSafe(v) {
  return v === undefined ? undefined : JSON.parse(JSON.stringify(v));
}
