// The saved page (GET /api/rooms/{room}/page.html): one HTML file that draws and animates a
// room's scene with its own shader, opened from file:// with no network and no server. Its
// loader (loader.js) hands over what the server inlined; this draws it with the page's own
// renderer (render/browser-renderer.js), fed from the inlined bytes instead of the network,
// and frame states computed here (render/scene-layout.js) instead of sent by the server.
// A time in the address (#t=SECONDS or ?t=SECONDS) or in the saved file freezes the picture.

import { BrowserRenderer } from '../render/browser-renderer.js';
import { Glb } from '../render/glb.js';
import { frameStateAt, meshRadii } from '../render/scene-layout.js';
import { text } from '../i18n.js';

// Where the renderer "fetches" from: names only the fetch below answers, never the network.
const INLINE = { shaders: 'inline:/shaders/', sceneGlb: 'inline:/scene.glb', texture: (name) => `inline:/textures/${encodeURIComponent(name)}` };

/** The bytes of a base64 data: URL. */
export function dataUrlBytes(url) {
  const comma = url.indexOf(',');
  if (!url.startsWith('data:') || comma < 0 || !url.slice(0, comma).endsWith(';base64')) throw new Error('not a base64 data: URL');
  const binary = atob(url.slice(comma + 1));
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

/** The frozen time in an address ("#t=2.5" or "?t=2.5"), or null. */
export function frozenTime(location) {
  for (const part of [location.hash.slice(1), location.search.slice(1)]) {
    const t = new URLSearchParams(part).get('t');
    if (t !== null && t.trim() !== '' && Number.isFinite(Number(t))) return Number(t);
  }
  return null;
}

/**
 * A fetch over what the server inlined: the shader files (the room's own lighting.glsl and
 * deform.glsl under the lecture's names), scene.glb and the room's texture.
 */
export function inlineFetch(data) {
  const files = {
    ...data.shaders,
    'lighting.glsl': data.shader.lighting.source,
    'deform.glsl': data.shader.deform.source,
  };
  const glb = dataUrlBytes(data.scene_glb);
  const texture = dataUrlBytes(data.texture.url);
  const answers = new Map([
    ...Object.entries(files).map(([name, body]) => [`${INLINE.shaders}${name}`, () => new Response(body)]),
    [INLINE.sceneGlb, () => new Response(glb)],
    [INLINE.texture(data.texture.name), () => new Response(new Blob([texture], { type: data.texture.url.slice(5, data.texture.url.indexOf(';')) }))],
  ]);
  return async (url) => (answers.get(String(url)) ?? (() => new Response('not in this page', { status: 404 })))();
}

/** The caption's lines, Japanese then English. */
function captionLines(data, frozen) {
  return ['ja', 'en'].map((lang) => {
    const origin = (file) => text(data.shader[file].origin === 'room' ? 'savepage.own' : 'savepage.lecture', lang);
    let line = text('savepage.caption', lang, {
      room: data.room, date: data.saved, version: data.shader.version, lighting: origin('lighting'), deform: origin('deform'),
    });
    if (frozen !== null) line += ` · ${text('savepage.frozen', lang, { t: frozen })}`;
    return { lang, line };
  });
}

function showCaption(doc, data, frozen) {
  const caption = doc.querySelector('#caption');
  caption.replaceChildren(...captionLines(data, frozen).map(({ lang, line }) => {
    const span = doc.createElement('span');
    span.lang = lang;
    span.textContent = line;
    return span;
  }));
}

/** Says in the page's body, visibly, why it cannot draw. */
export function showFailure(doc, reason) {
  const status = doc.querySelector('#status');
  const detail = doc.createElement('pre');
  detail.textContent = reason;
  status.replaceChildren(text('savepage.failed', 'both'), detail);
  status.hidden = false;
  doc.body.dataset.state = 'failed';
}

/** Draws the saved room: at its frozen time once, or animated from its saved time on. */
export async function start(data, { doc = document, win = window } = {}) {
  const frozen = frozenTime(win.location) ?? data.frozen_time ?? null;
  showCaption(doc, data, frozen);
  const view = doc.querySelector('#view');
  const fetch = inlineFetch(data);
  let renderer;
  try {
    renderer = await BrowserRenderer.create({
      urls: INLINE, schema: data.schema, texture: data.params.texture, doc, fetch,
      onLost: () => showFailure(doc, 'the WebGL context was lost'),
      onTexture: () => {}, onFailed: (err) => showFailure(doc, err.message),
    });
  } catch (err) {
    showFailure(doc, String(err?.message ?? err));
    return;
  }
  const radii = meshRadii(new Glb((await fetch(INLINE.sceneGlb).then((r) => r.arrayBuffer()))));
  const params = data.params;
  const began = performance.now();
  const timeNow = () => frozen ?? data.time + (params.animation.playing ? (performance.now() - began) / 1000 : 0);
  let drawn = 0;
  const draw = () => {
    const t = timeNow();
    const state = frameStateAt(params, t, radii, { version: data.params_version });
    if (renderer.draw(state, params)) {
      if (view.width !== state.width || view.height !== state.height) [view.width, view.height] = [state.width, state.height];
      view.getContext('2d').drawImage(renderer.canvas, 0, 0);  // in the same task: no preserved buffer needed
      drawn += 1;
      Object.assign(view.dataset, { time: String(t), drawn: String(drawn) });
      doc.body.dataset.state = 'drawing';
    }
    if (frozen === null && params.animation.playing && !renderer.lost) win.requestAnimationFrame(draw);
  };
  draw();
}
