// The page draws the scene itself (WebGL 2 on SwiftShader) and its picture equals the server's:
// for every model, both shading modes and both specular models, paused, at 640x480, #view as
// the page drew it against the lossless GET /api/frame.png?t= of the same time, compared here
// from the raw pixels of both (lib/pictures.mjs, not the page's code), and the page's own
// Compare figures against the test's. Also what the renderer is fed: the real server's binary
// and JSON frame states decode to the same matrices, and scene.glb holds every mesh.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { closeness, decodePng, viewRgba } from './lib/pictures.mjs';
import { WEBGL_ARGS, getJson, until, withSession, scaled, waitForLive } from './lib/harness.mjs';

const web = new URL('../../web_client/js/', import.meta.url);
const { Glb } = await import(new URL('render/glb.js', web).href);
const { MESH_NAMES, ATTRIBUTES } = await import(new URL('render/meshes.js', web).href);
const { decodeBinaryState, stateFromJson } = await import(new URL('render/frame-state.js', web).href);

const MODELS = ['sphere', 'cube', 'torus', 'spiral'];
// Every model × shading × specular model, and one with 4× multisampling (render.samples).
const CASES = [
  ...MODELS.flatMap((model) => ['vertex', 'fragment'].flatMap((shading) => ['phong', 'blinn'].map((specular) => ({
    name: `${model} ${shading} ${specular}`, group: model, patch: { model, shading, material: { specular_model: specular }, render: { samples: 0 } },
  })))),
  { name: 'spiral fragment phong 4×MSAA', group: 'msaa', patch: { model: 'spiral', shading: 'fragment', material: { specular_model: 'phong' }, render: { samples: 4 } } },
];
const MIN_WITHIN = 0.99;  // of the pixels within 3/255 in every channel
const MIN_PSNR = 40;      // dB

/** PATCH over REST; the new params version (from the answer's header). */
async function patchVersion(url, patch) {
  const res = await fetch(`${url}/api/params`, {
    method: 'PATCH',
    headers: { 'Content-Type': 'application/merge-patch+json' },
    body: JSON.stringify(patch),
    signal: AbortSignal.timeout(scaled(10000)),
  });
  assert.equal(res.status, 200, `PATCH ${JSON.stringify(patch)}: ${await res.text()}`);
  return Number(res.headers.get('X-Litstream-Version'));
}

/** What #view shows: who drew it and the frame's seq, version and time (exact, as a string). */
function drawnFrame(page) {
  return page.evaluate(() => {
    const d = document.querySelector('#view').dataset;
    return { by: d.drawnBy, seq: Number(d.seq), version: Number(d.version), time: d.time };
  });
}

test('browser-drawn frames equal frame.png: 4 models × vertex/fragment × Phong/Blinn (and 4× MSAA) at 640x480', { timeout: scaled(180000) }, async () => {
  await withSession(async ({ server, page }) => {
    await waitForLive(page, 'the page to be live');
    await patchVersion(server.url, { animation: { playing: false }, stream: { width: 640, height: 480 } });
    await until(async () => (await drawnFrame(page)).by === 'browser', 'a frame drawn by the page', 30000);
    const info = await page.evaluate(() => {
      const c = document.createElement('canvas').getContext('webgl2');
      const ext = c.getExtension('WEBGL_debug_renderer_info');
      return ext ? c.getParameter(ext.UNMASKED_RENDERER_WEBGL) : c.getParameter(c.RENDERER);
    });
    const health = await getJson(`${server.url}/healthz`);
    console.log(`browser: ${info}\nserver: ${health.gl_renderer}`);

    const results = [];
    const pictures = new Map();  // group → the server's pictures of its cases
    for (const { name, group, patch } of CASES) {
      const version = await patchVersion(server.url, patch);
      const frame = await until(async () => {
        const f = await drawnFrame(page);
        return f.by === 'browser' && f.version >= version ? f : null;
      }, `a browser frame of version ${version}`);
      const mine = await viewRgba(page);
      assert.deepEqual([mine.width, mine.height], [640, 480], '#view at the stream size');
      const res = await fetch(`${server.url}/api/frame.png?t=${frame.time}`, { signal: AbortSignal.timeout(20000) });
      assert.equal(res.status, 200);
      assert.equal(Number(res.headers.get('X-Litstream-Version')), frame.version, 'frame.png with the same params');
      const theirs = decodePng(new Uint8Array(await res.arrayBuffer()));
      assert.deepEqual([theirs.width, theirs.height], [640, 480]);
      const c = closeness(mine.rgba, theirs.rgba, 640, 480);
      // The page's own Compare figures for this very frame.
      const shown = await until(() => page.evaluate((seq) => {
        const d = document.querySelector('#compare').dataset;
        return Number(d.seq) === seq ? { psnr: Number(d.psnr), offShare: Number(d.offShare),
          text: `${document.querySelector('#compare-psnr').textContent} / ${document.querySelector('#compare-off').textContent}` } : null;
      }, frame.seq), `the Compare figures for seq ${frame.seq}`, 10000);
      console.log(`${name.padEnd(28)} ${(100 * c.within).toFixed(3)} % within 3/255, PSNR ${c.psnr.toFixed(2)} dB, ` +
        `max diff ${c.maxDiff} at (${c.worst}), t = ${Number(frame.time).toFixed(3)} s; page shows ${shown.text}`);
      results.push({ name, ...c, shown });
      if (!pictures.has(group)) pictures.set(group, []);
      pictures.get(group).push({ name, rgba: theirs.rgba });
    }
    // Each case is a picture of its own (a define the server ignored would make two equal).
    for (const variants of pictures.values()) {
      for (let i = 0; i < variants.length; i++) {
        for (let j = i + 1; j < variants.length; j++) {
          const differ = closeness(variants[i].rgba, variants[j].rgba, 640, 480, 0).within < 1;
          assert.ok(differ, `${variants[i].name} and ${variants[j].name} are different pictures`);
        }
      }
    }
    for (const r of results) {
      assert.ok(r.within >= MIN_WITHIN, `${r.name}: ${(100 * r.within).toFixed(3)} % of pixels within 3/255 (at least ${100 * MIN_WITHIN} %)`);
      assert.ok(r.psnr >= MIN_PSNR, `${r.name}: PSNR ${r.psnr.toFixed(2)} dB (at least ${MIN_PSNR})`);
      // The page compared the same two pictures: the same figures, to rounding.
      assert.ok(Math.abs(r.shown.offShare - (1 - r.within)) < 1e-9, `${r.name}: the page's share off ${r.shown.offShare} vs ${1 - r.within}`);
      assert.ok(r.psnr === Infinity ? r.shown.psnr === Infinity : Math.abs(r.shown.psnr - r.psnr) < 1e-6,
        `${r.name}: the page's PSNR ${r.shown.psnr} vs ${r.psnr}`);
    }
    // Compare mode shows the three pictures side by side at the stream size.
    const sizes = await page.evaluate(() => ['server', 'browser', 'diff'].map((k) => {
      const c = document.querySelector(`#compare-${k}`);
      return `${c.width}x${c.height}`;
    }));
    assert.deepEqual(sizes, ['640x480', '640x480', '640x480']);
    assert.equal(await page.locator('#compare').isVisible(), true);
  }, { path: '/?render=compare', browserArgs: WEBGL_ARGS });
});

test('the real server: binary and JSON frame states give the same matrices; scene.glb has every mesh', { timeout: scaled(90000) }, async () => {
  await withSession(async ({ server, page }) => {
    const glb = new Glb(await (await fetch(`${server.url}/api/scene.glb`)).arrayBuffer());
    for (const name of MESH_NAMES) {
      const mesh = glb.mesh(name);
      assert.ok(mesh, `scene.glb has mesh ${name} (it has ${glb.meshNames()})`);
      const count = mesh.attributes.POSITION.length / 3;
      for (const [attr, [, size]] of Object.entries(ATTRIBUTES)) {
        assert.equal(mesh.attributes[attr]?.length, count * size, `${name}.${attr}: ${size} floats a vertex`);
      }
      assert.ok(mesh.indices instanceof Uint32Array && mesh.indices.length % 3 === 0 && mesh.indices.every((i) => i < count), `${name}: triangles`);
    }
    await patchVersion(server.url, { animation: { playing: false } });
    const schema = await getJson(`${server.url}/api/schema`);
    // Two sockets of the page's origin, one per format; the first state after each one's "view" answer.
    const got = await page.evaluate((limitMs) => Promise.all(['binary', 'json'].map((format) => new Promise((resolve, reject) => {
      const ws = new WebSocket(new URL('ws', location.href).href.replace(/^http/, 'ws'));
      ws.binaryType = 'arraybuffer';
      let applied = false;
      const timer = setTimeout(() => reject(new Error(`no ${format} state`)), limitMs);
      ws.onopen = () => ws.send(JSON.stringify({ type: 'view', render: 'browser', format }));
      ws.onmessage = ({ data }) => {
        if (typeof data === 'string') {
          const msg = JSON.parse(data);
          if (msg.type === 'view') applied = true;
          if (msg.type === 'error') reject(new Error(data));
          if (!(applied && msg.type === 'state')) return;
        } else if (!applied || new TextDecoder().decode(new Uint8Array(data, 0, 4)) !== 'LSF1') {
          return;
        }
        clearTimeout(timer);
        ws.close();
        resolve(typeof data === 'string' ? data : btoa(String.fromCharCode(...new Uint8Array(data))));
      };
    }))), scaled(15000));
    const bytes = Buffer.from(got[0], 'base64');
    const bin = decodeBinaryState(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.length), schema.properties.texture.enum);
    const json = stateFromJson(JSON.parse(got[1]), got[1].length);
    console.log(`one frame state: ${bin.bytes} bytes binary, ${json.bytes} bytes JSON; ${bin.draws.length} draws`);
    for (const key of ['version', 'time', 'width', 'height', 'texture']) assert.equal(bin[key], json[key], key);
    const near = (a, b, tol, what) => a.forEach((v, i) => assert.ok(Math.abs(v - b[i]) <= tol, `${what}[${i}]: ${v} vs ${b[i]}`));
    near(bin.projection, json.projection, 0, 'projection');
    near(bin.background, json.background, 1e-7, 'background');
    near(bin.markerColour, json.markerColour, 1e-7, 'marker colour');
    assert.equal(bin.draws.length, json.draws.length);
    bin.draws.forEach((d, k) => {
      const j = json.draws[k];
      assert.deepEqual([d.mesh, d.program], [j.mesh, j.program], `draw ${k}`);
      // 16-bit quaternions: within 1e-4 of the server's own matrices (times the translation's size for mv).
      near(d.mv, j.mv, 2e-4, `draws[${k}].mv`);
      // The server's N is transpose(inverse(mat3(MV))) = R / s, the page's R: the same once the
      // columns are unit length (the shader normalises the normal anyway).
      const unit = (m) => [0, 3, 6].flatMap((c) => {
        const len = Math.hypot(m[c], m[c + 1], m[c + 2]);
        return [m[c] / len, m[c + 1] / len, m[c + 2] / len];
      });
      if (Math.hypot(j.mv[0], j.mv[1], j.mv[2]) > 0) near(d.normal, unit(j.normal), 2e-4, `draws[${k}].normal`);
    });
  }, { browserArgs: WEBGL_ARGS });
});
