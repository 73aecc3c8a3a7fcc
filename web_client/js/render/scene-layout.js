// A frame state computed in the page from a params document and an animation time, for a page
// with no server to send one (the saved page, GET /api/rooms/{room}/page.html). It mirrors the
// server's frame step line for line: render/scene_layout.cpp (where each object is at time t),
// frame_draws.cpp (camera, projection, front-to-back order, the light marker) and
// draw_culling.cpp (what cannot show, the small sphere's level of detail), so that it gives the
// same draws as the server's frame state of the same t. The e2e suite save_page holds the two to
// each other (the draws, and the pixels against frame.png). Matrices are column-major.

import { MESH_NAMES } from './meshes.js';

const NEAR = 0.1;   // render/transforms.hpp kNearPlane
const FAR = 100.0;  // kFarPlane
const SPIRAL_OBJECTS = 30;
const SPHERE_RADIUS = 1.5;
const MAX_FACET_PIXELS = 8;  // draw_culling.hpp kMaxFacetPixels
// The small sphere's levels of detail, finest first, with their slices (scene_meshes.cpp).
const SPHERE_CHAIN = [['small_sphere', 24], ['smaller_sphere', 16], ['smallest_sphere', 12]];

/** 4×4 identity (Float64Array, column-major). */
function identity() {
  const m = new Float64Array(16);
  m[0] = m[5] = m[10] = m[15] = 1;
  return m;
}

/** a · b */
function multiply(a, b) {
  const out = new Float64Array(16);
  for (let c = 0; c < 4; c++) {
    for (let r = 0; r < 4; r++) {
      let sum = 0;
      for (let k = 0; k < 4; k++) sum += a[k * 4 + r] * b[c * 4 + k];
      out[c * 4 + r] = sum;
    }
  }
  return out;
}

/** glm::rotate(m, angle, axis): m · R, the axis normalised. */
function rotate(m, angle, [x, y, z]) {
  const len = Math.hypot(x, y, z);
  const [ax, ay, az] = [x / len, y / len, z / len];
  const c = Math.cos(angle);
  const s = Math.sin(angle);
  const t = 1 - c;
  const r = identity();
  r.set([c + t * ax * ax, t * ax * ay + s * az, t * ax * az - s * ay], 0);
  r.set([t * ay * ax - s * az, c + t * ay * ay, t * ay * az + s * ax], 4);
  r.set([t * az * ax + s * ay, t * az * ay - s * ax, c + t * az * az], 8);
  return multiply(m, r);
}

/** glm::translate(m, v): m · T. */
function translate(m, [x, y, z]) {
  const t = identity();
  t.set([x, y, z], 12);
  return multiply(m, t);
}

/** glm::scale(m, vec3(s)): m · S. */
function scale(m, s) {
  const out = Float64Array.from(m);
  for (let i = 0; i < 12; i++) out[i] *= s;
  return out;
}

function smoothstep(e0, e1, x) {
  const t = Math.min(Math.max((x - e0) / (e1 - e0), 0), 1);
  return t * t * (3 - 2 * t);
}

const Y = [0, 1, 0];

/** The objects of params.model at time t: [{mesh, model}] (scene_layout.cpp). */
export function layoutScene(params, t) {
  const phase = Math.fround(params.animation.speed * t);
  const spin = rotate(identity(), 0.5 * phase, Y);
  if (params.model === 'spiral') return spiral(phase);
  if (params.model === 'cube') {
    return [{ mesh: 'cube', model: scale(multiply(rotate(identity(), 0.4, [1, 0, 0.3]), spin), 0.9) }];
  }
  if (params.model === 'torus') return [{ mesh: 'torus', model: multiply(rotate(identity(), 0.6, [1, 0, 0]), spin) }];
  return [{ mesh: 'sphere', model: scale(spin, SPHERE_RADIUS) }];
}

// A rising spiral (after webgl_spiral_kobe): objects climb a helix round a central sphere and
// shrink away at its ends to re-enter at the bottom, while each spins.
function spiral(phase) {
  const turn = rotate(identity(), 0.25 * phase, Y);
  const out = [{ mesh: 'medium_sphere', model: scale(rotate(turn, 0.5 * phase, Y), 0.7) }];
  for (let i = 0; i < SPIRAL_OBJECTS; i++) {
    let s = Math.fround(Math.fround(i / SPIRAL_OBJECTS) + Math.fround(Math.fround(0.02) * phase));  // 0 bottom .. 1 top
    s -= Math.floor(s);
    const angle = 2 * Math.PI * 2.5 * s;
    const where = [1.6 * Math.sin(angle), -1.7 + 3.4 * s, 1.6 * Math.cos(angle)];
    const fade = smoothstep(0, 0.06, s) * (1 - smoothstep(0.94, 1, s));
    let m = translate(turn, where);
    m = rotate(m, 1.3 * phase + 0.7 * i, [0.4, 1, 0.2]);
    out.push({ mesh: i % 2 === 0 ? 'small_cube' : 'small_sphere', model: scale(m, 0.21 * fade) });
  }
  return out;
}

/** transforms.cpp view_matrix */
function viewMatrix({ distance, elevation, azimuth }) {
  const view = translate(identity(), [0, 0, -distance]);
  return rotate(rotate(view, (elevation * Math.PI) / 180, [1, 0, 0]), (azimuth * Math.PI) / 180, Y);
}

/** transforms.cpp projection_matrix */
function projectionMatrix(fovDegrees, aspect) {
  const beta = 1 / Math.tan(((fovDegrees * Math.PI) / 180) * 0.5);
  const p = new Float64Array(16);
  p[0] = beta / aspect;
  p[5] = beta;
  p[10] = -(FAR + NEAR) / (FAR - NEAR);
  p[14] = (-2 * FAR * NEAR) / (FAR - NEAR);
  p[11] = -1;
  return p;
}

/** {mesh name: the radius round the origin holding every vertex} of a Glb's meshes. */
export function meshRadii(glb) {
  return Object.fromEntries(MESH_NAMES.map((name) => {
    const p = glb.mesh(name)?.attributes.POSITION ?? [];
    let r = 0;
    for (let i = 0; i + 2 < p.length; i += 3) r = Math.max(r, Math.hypot(p[i], p[i + 1], p[i + 2]));
    return [name, r];
  }));
}

const uniformScale = (mv) => Math.hypot(mv[0], mv[1], mv[2]);

// The object's bounding sphere in eye coordinates; `deform` moves a vertex by at most |deform|.
function eyeBound(radius, mv, deform) {
  return { centre: [mv[12], mv[13], mv[14]], radius: (radius + Math.abs(deform)) * uniformScale(mv) };
}

// Radius in pixels on screen, or Infinity when the object reaches the near plane.
function projectedRadius({ centre, radius }, view) {
  const depth = -centre[2];
  if (depth - radius <= NEAR) return Infinity;
  return (radius * view.projection[5] * 0.5 * view.height) / depth;
}

const beyondSidePlanes = (along, p, z, r) => (p * Math.abs(along) + z) / Math.sqrt(p * p + 1) > r;

/** draw_culling.cpp culled(): wholly outside the view, or under half a pixel. */
function culled(radius, mv, view) {
  const b = eyeBound(radius, mv, view.deform);
  if (projectedRadius(b, view) < 0.5) return true;
  const [x, y, z] = b.centre;
  if (z - b.radius > -NEAR || -z - b.radius > FAR) return true;
  return beyondSidePlanes(x, view.projection[0], z, b.radius) || beyondSidePlanes(y, view.projection[5], z, b.radius);
}

/** draw_culling.cpp level_of_detail(): the coarsest small sphere whose facets span ≤ 8 pixels. */
function levelOfDetail(mesh, radius, mv, view) {
  const finest = SPHERE_CHAIN.findIndex(([name]) => name === mesh);
  if (finest < 0) return mesh;
  const slicesNeeded = (2 * Math.PI * projectedRadius(eyeBound(radius, mv, 0), view)) / MAX_FACET_PIXELS;
  let chosen = mesh;
  for (let k = finest; k < SPHERE_CHAIN.length && SPHERE_CHAIN[k][1] >= slicesNeeded; k++) chosen = SPHERE_CHAIN[k][0];
  return chosen;
}

/** R of T·R·S: the upper 3×3 with unit columns (the binary frame state's uNMatrix). */
function rotationOf(mv) {
  const s = uniformScale(mv);
  const r = Float32Array.of(mv[0], mv[1], mv[2], mv[4], mv[5], mv[6], mv[8], mv[9], mv[10]);
  return s > 0 ? r.map((v) => v / s) : Float32Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1);
}

/**
 * The frame state of `params` at animation time `t`, in the shape decodeBinaryState() gives
 * (frame-state.js). radii: meshRadii() of scene.glb.
 * @returns {import('./frame-state.js').FrameState}
 */
export function frameStateAt(params, t, radii, { seq = 0, version = 0 } = {}) {
  const width = params.stream.width;
  const height = params.stream.height;
  const projection = projectionMatrix(params.camera.fov, width / height);
  const deform = Math.fround(params.animation.deform);
  const view = viewMatrix(params.camera);
  const cull = { projection, height, deform };
  const draws = [];
  for (const { mesh, model } of layoutScene(params, t)) {
    const mv = multiply(view, model);
    if (culled(radii[mesh], mv, cull)) continue;
    draws.push({ mesh: levelOfDetail(mesh, radii[mesh], mv, cull), program: 'scene', mv });
  }
  draws.sort((a, b) => b.mv[14] - a.mv[14]);  // nearest first (a stable sort, as the server's)
  const diffuse = params.light.diffuse;
  if (params.light.marker) {
    draws.push({ mesh: 'small_sphere', program: 'marker', mv: scale(translate(identity(), params.light.position), 0.08) });
  }
  return {
    seq,
    version,
    time: t,
    phase: Math.fround(params.animation.speed * t),
    deform,
    width,
    height,
    texture: params.texture,
    background: [...params.render.background],
    markerColour: diffuse.map((v) => v * 0.5 + 0.5),
    projection: Float32Array.from(projection),
    draws: draws.map(({ mesh, program, mv }) => ({ mesh, program, mv: Float32Array.from(mv), normal: rotationOf(mv) })),
    bytes: 0,
  };
}
