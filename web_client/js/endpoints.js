// Where the page talks to: the server's paths for one room, relative to the page's own address
// so that it also works behind a reverse proxy under a path prefix. The bare paths address the
// room "default"; ?room=NAME picks another.

// The server's rule for room names: 1 to 32 of a-z, 0-9 and '-'.
const ROOM_NAME = /^[a-z0-9-]{1,32}$/;

/** The room named in the page's query (?room=NAME, case-insensitive), or "default". */
export function roomFromLocation(location) {
  const room = (new URLSearchParams(location.search).get('room') ?? '').trim().toLowerCase();
  return ROOM_NAME.test(room) ? room : 'default';
}

export function endpoints(location, room) {
  const base = new URL('./', location.href);
  const scoped = room === 'default' ? '' : `api/rooms/${encodeURIComponent(room)}/`;
  const http = (path) => new URL(path, base).href;
  const ws = new URL(room === 'default' ? 'ws' : `${scoped}ws`, base);
  ws.protocol = ws.protocol === 'https:' ? 'wss:' : 'ws:';
  return {
    room,
    schema: http('api/schema'),
    params: http(room === 'default' ? 'api/params' : `${scoped}params`),
    frame: http(room === 'default' ? 'api/frame.jpg' : `${scoped}frame.jpg`),
    framePng: http(room === 'default' ? 'api/frame.png' : `${scoped}frame.png`),
    // The page takes only the meshes (and texture names) from scene.glb, which do not change with
    // the animation: at a fixed time the URL and its ETag stay the same while the scene moves,
    // so the browser's cache revalidates it (304) instead of loading it again.
    sceneGlb: http(room === 'default' ? 'api/scene.glb?t=0' : `${scoped}scene.glb?t=0`),
    shaders: http('shaders/'),
    // The room's own lighting.glsl / deform.glsl (or the lecture's), GET / PUT / DELETE.
    shader: http(room === 'default' ? 'api/shader' : `${scoped}shader`),
    texture: (name) => http(`textures/${encodeURIComponent(name)}`),
    mjpeg: http(room === 'default' ? 'stream.mjpg' : `${scoped}stream.mjpg`),
    savedPage: http(room === 'default' ? 'api/page.html' : `${scoped}page.html`),
    websocket: ws.href,
  };
}
