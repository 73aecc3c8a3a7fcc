// Every WebSocket message type, both ways, named once for the page: those the server sends
// (the page switches on them) and those it reads (the page sends them, built here). The
// server's own lists come from its C++ definitions (server/protocol/message_types.hpp), and
// tests/e2e/unit/protocol.test.mjs holds the two to each other.

/** The messages the server sends: to a viewer (/ws), and to the teacher's grid (/api/class/ws). */
export const FromServer = Object.freeze({
  frame: 'frame',    // the next binary message is its JPEG
  params: 'params',  // the room's whole parameter document
  shader: 'shader',  // the room's shader: lighting and deform sources, their origin, the version
  stats: 'stats',
  error: 'error',
  auth: 'auth',      // the answer to an auth message
  class: 'class',    // the teacher's lock, spotlight and render setting
  state: 'state',    // a frame state as JSON (browser rendering)
  view: 'view',      // the answer to a view message
  rooms: 'rooms',    // teacher's grid: the listing
  tile: 'tile',      // teacher's grid: the next binary message is a room's picture
});

/** The messages the server reads. */
export const ToServer = Object.freeze({
  params: 'params',
  auth: 'auth',
  view: 'view',
  shader: 'shader',
});

/** {"type":"params","patch":…}: a JSON merge patch of the room's parameters. */
export function paramsMessage(patch) {
  return { type: ToServer.params, patch };
}

/**
 * {"type":"shader","lighting":…,"deform":…}: the room's own shader files, either or both
 * (null: back to the lecture's). The answer is a "shader" message to every viewer, or an
 * "error" with "errors" at the student's lines.
 */
export function shaderMessage({ lighting, deform } = {}) {
  const m = { type: ToServer.shader };
  if (lighting !== undefined) m.lighting = lighting;
  if (deform !== undefined) m.deform = deform;
  return m;
}

/** {"type":"auth","token":…}: write permission for a protected room (the grid: the admin token). */
export function authMessage(token) {
  return { type: ToServer.auth, token };
}

/** {"type":"view","render":"server"|"browser"[,"format":"binary"|"json"]}: who draws the frames. */
export function viewMessage(render, format) {
  return format === undefined ? { type: ToServer.view, render } : { type: ToServer.view, render, format };
}
