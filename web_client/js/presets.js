// The lecture's exercise as one-press steps. Each preset is a merge patch; values that restore
// a default are read from the schema's "default", so the steps follow the server's defaults.
// Light-term presets touch only the lights, shininess presets only the shininess, shading
// presets only the shading, so "specular only" + "high shininess" + "fragment" combine.

import { patchFor, combinePatches, reflects } from './json-path.js';
import { schemaLeaves } from './controls.js';

const BLACK = [0, 0, 0];

/** [{id, title: {ja, en}, hint: {ja, en}, patch, group}] for the paths this schema has. */
export function buildPresets(schema) {
  const leaves = new Map(schemaLeaves(schema).map((l) => [l.path, l.schema]));
  const def = (path) => leaves.get(path)?.default;
  const has = (path) => leaves.has(path);
  const patch = (entries) => {
    let out = {};
    for (const [path, value] of entries) {
      if (has(path) && value !== undefined) out = combinePatches(out, patchFor(path, value));
    }
    return Object.keys(out).length ? out : null;
  };
  const lightingPaths = [...leaves.keys()].filter((p) => p.startsWith('light.') || p.startsWith('material.') || p === 'shading');
  const ambientOnly = def('light.ambient') && Math.max(...def('light.ambient')) < 0.4 ? [0.5, 0.5, 0.5] : def('light.ambient');
  const shininess = leaves.get('material.shininess');
  const clampShine = (v) => Math.min(shininess?.maximum ?? v, Math.max(shininess?.minimum ?? v, v));

  const presets = [
    {
      id: 'defaults', group: 'all',
      title: { ja: '講義の既定値', en: 'Defaults' },
      hint: { ja: 'La 0.2 · Ld 0.8 · Ls 1.0 · 光沢度 32 · 頂点ごと', en: 'La 0.2 · Ld 0.8 · Ls 1.0 · shininess 32 · per vertex' },
      patch: patch(lightingPaths.map((p) => [p, def(p)])),
    },
    {
      id: 'ambient', group: 'terms',
      title: { ja: '環境光のみ', en: 'Ambient only' },
      hint: { ja: '向きによらず一様: 形が見えない', en: 'The same from every direction: no shape' },
      patch: patch([['light.ambient', ambientOnly], ['light.diffuse', BLACK], ['light.specular', BLACK]]),
    },
    {
      id: 'diffuse', group: 'terms',
      title: { ja: '拡散光のみ', en: 'Diffuse only' },
      hint: { ja: 'Ld·max(n·l, 0): 視点によらない', en: 'Ld·max(n·l, 0): independent of the eye' },
      patch: patch([['light.ambient', BLACK], ['light.diffuse', def('light.diffuse')], ['light.specular', BLACK]]),
    },
    {
      id: 'specular', group: 'terms',
      title: { ja: '鏡面光のみ', en: 'Specular only' },
      hint: { ja: 'Ls·max(r·v, 0)^光沢度: ハイライト', en: 'Ls·max(r·v, 0)^shininess: the highlight' },
      patch: patch([['light.ambient', BLACK], ['light.diffuse', BLACK], ['light.specular', def('light.specular')]]),
    },
    {
      id: 'shiny-high', group: 'shininess',
      title: { ja: '高 (128)', en: 'High (128)' },
      hint: { ja: '小さく鋭いハイライト', en: 'A small, sharp highlight' },
      patch: patch([['material.shininess', clampShine(128)]]),
    },
    {
      id: 'shiny-low', group: 'shininess',
      title: { ja: '低 (4)', en: 'Low (4)' },
      hint: { ja: '広くぼやけたハイライト', en: 'A broad, soft highlight' },
      patch: patch([['material.shininess', clampShine(4)]]),
    },
    {
      id: 'vertex', group: 'shading',
      title: { ja: '頂点ごと', en: 'Per vertex' },
      hint: { ja: '講義の vLightWeighting: 頂点で計算し補間', en: "The lecture's vLightWeighting: lit per vertex, interpolated" },
      patch: patch([['shading', 'vertex']]),
    },
    {
      id: 'fragment', group: 'shading',
      title: { ja: 'ピクセルごと', en: 'Per fragment' },
      hint: { ja: 'ピクセルごとに計算: ハイライトが滑らか', en: 'Lit per pixel: a smooth highlight' },
      patch: patch([['shading', 'fragment']]),
    },
  ];
  return presets.filter((p) => p.patch);
}

/** Whether the current parameters already are what the preset sets. */
export function presetActive(preset, params) {
  return Boolean(params) && reflects(params, preset.patch, 1e-3);
}
