// The Shader panel's starting points: lighting.glsl sources in the lecture's order (ambient
// only; + diffuse (Lambert); + specular (Phong); Blinn-Phong; per-fragment), then three that go
// beyond it (half-Lambert, toon, rim light). Each is a whole lighting.glsl: the same uniforms
// as shaders/lighting.glsl (every one fed from the parameter table) and the same function,
// vec3 lightWeighting(vec3 positionEye, vec3 normalEye), in eye coordinates. A preset leaves
// deform.glsl as it is. Where a step is a parameter rather than code (per-fragment is where
// lightWeighting() runs, which the renderer decides by its PER_FRAGMENT variant), the preset
// carries a merge patch of the params in `params`, sent with the source.
//
// The sources are ASCII (the server's checker allows UTF-8 only in comments) and declare no
// name of scene.vert, scene.frag or deform.glsl (tests/e2e/unit/shader_presets.test.mjs).

// The uniforms of shaders/lighting.glsl, the same names, so that every slider still works.
const HEADER = `precision highp float;

uniform vec3 uLightPosition;  // eye coordinates
uniform vec3 uAmbientLightColor;
uniform vec3 uDiffuseLightColor;
uniform vec3 uSpecularLightColor;
uniform vec3 uAmbientReflection;
uniform vec3 uDiffuseReflection;
uniform vec3 uSpecularReflection;
uniform float uShininess;
`;

/** A whole lighting.glsl: the comment saying what the step adds, the uniforms, the function. */
function lighting(comment, body) {
  const lines = comment.trim().split('\n').map((line) => `// ${line}`.trimEnd());
  return `${lines.join('\n')}\n${HEADER}\nvec3 lightWeighting(vec3 positionEye, vec3 normalEye) {\n${body.replace(/^\n/, '')}}\n`;
}

// The vectors of the lecture's slides ("様々な方向ベクトルのシェーダでの計算方法"), shared
// by the steps that need them.
const TO_LIGHT = '  vec3 vectorToLightSource = normalize(uLightPosition - positionEye);\n';
const VIEW = '  vec3 viewVectorEye = -normalize(positionEye);\n';
const LAMBERT = '  float diffuseLightWeighting = max(dot(normalEye, vectorToLightSource), 0.0);\n';
const PHONG = `  vec3 reflectionVector = normalize(reflect(-vectorToLightSource, normalEye));
  float specularLightWeighting = pow(max(dot(reflectionVector, viewVectorEye), 0.0), uShininess);
`;
const AMBIENT_TERM = 'uAmbientLightColor * uAmbientReflection';
const DIFFUSE_TERM = 'uDiffuseLightColor * uDiffuseReflection * diffuseLightWeighting';
const SPECULAR_TERM = 'uSpecularLightColor * uSpecularReflection * specularLightWeighting';
const PHONG_SUM = `  return ${AMBIENT_TERM} +\n         ${DIFFUSE_TERM} +\n         ${SPECULAR_TERM};\n`;

// The lecture's full model, the text of "+ specular (Phong)" and of "per-fragment".
const PHONG_BODY = TO_LIGHT + VIEW + LAMBERT + PHONG + PHONG_SUM;

// The lecture's steps are per vertex (its vLightWeighting): each of them sets shading back to
// "vertex", so that going back from "per-fragment" to a step shows the step as the lecture
// does. The three beyond the lecture leave the shading to the student.
const PER_VERTEX = Object.freeze({ shading: 'vertex' });

/**
 * [{id, title: {ja, en}, description: {ja, en}, lighting, params}] in the lecture's order.
 * lighting: the whole lighting.glsl; params: a merge patch of the room's params to send with
 * it, or null.
 */
export const SHADER_PRESETS = Object.freeze([
  {
    id: 'ambient',
    title: { ja: '環境光のみ', en: 'Ambient only' },
    description: { ja: 'あらゆる方向から来る一様な光: 形が見えない', en: 'Light from every direction, all the same: no shape' },
    lighting: lighting(`
Step 1, ambient only: light that comes from every direction at once, the same on every
surface (the lecture: vLightWeighting = uAmbientLightColor). Nothing depends on the normal
or the light's position, so the shape cannot be seen.`, `
  return ${AMBIENT_TERM};
`),
    params: PER_VERTEX,
  },
  {
    id: 'lambert',
    title: { ja: '+ 拡散光 (ランバート)', en: '+ Diffuse (Lambert)' },
    description: { ja: 'n·l で明るさが変わる: 視点によらない', en: 'Brightness by n·l: independent of the eye' },
    lighting: lighting(`
Step 2, + diffuse (Lambert): adds the diffuse term, which depends on the angle between the
normal n and the direction to the light l: max(n.l, 0). It does not depend on where the
camera is.`, TO_LIGHT + LAMBERT + `  return ${AMBIENT_TERM} +\n         ${DIFFUSE_TERM};\n`),
    params: PER_VERTEX,
  },
  {
    id: 'phong',
    title: { ja: '+ 鏡面光 (フォン)', en: '+ Specular (Phong)' },
    description: { ja: '反射ベクトル r と視線 v: max(r·v, 0)^光沢度 のハイライト', en: 'Reflection r and view v: the highlight max(r·v, 0)^shininess' },
    lighting: lighting(`
Step 3, + specular (Phong): adds the highlight of a mirror-like surface, brightest where the
light's reflection r points at the camera: max(r.v, 0)^shininess. This is the lecture's
whole model (ambient + diffuse + specular). The file computes r itself, so the Specular
model control has no effect with it.`, PHONG_BODY),
    params: PER_VERTEX,
  },
  {
    // Blinn-Phong computes its half vector here rather than setting material.specular_model
    // "blinn" (the #ifdef BLINN of the lecture's file): the step is the change of formula, so
    // the student sees it in the code, and the picture does not hang on a control elsewhere.
    id: 'blinn',
    title: { ja: 'ブリン・フォン', en: 'Blinn-Phong' },
    description: { ja: 'r·v の代わりに中間ベクトル h: max(n·h, 0)^光沢度', en: 'The half vector h instead of r·v: max(n·h, 0)^shininess' },
    lighting: lighting(`
Step 4, Blinn-Phong: the highlight from the half vector h = normalize(l + v), between the
light and the eye, as max(n.h, 0)^shininess instead of max(r.v, 0)^shininess. Cheaper (no
reflect) and a wider highlight at the same shininess. Computed here, so the Specular model
control has no effect with this file.`, TO_LIGHT + VIEW + LAMBERT + `  vec3 halfVector = normalize(vectorToLightSource + viewVectorEye);
  float specularLightWeighting = pow(max(dot(normalEye, halfVector), 0.0), uShininess);
` + PHONG_SUM),
    params: PER_VERTEX,
  },
  {
    id: 'per-fragment',
    title: { ja: 'ピクセルごと', en: 'Per fragment' },
    description: { ja: '同じフォンの式をピクセルごとに: ハイライトが滑らか', en: 'The same Phong, lit per pixel: a smooth highlight' },
    lighting: lighting(`
Step 5, per-fragment: the same equation as + specular (Phong), but lightWeighting() runs in
the fragment shader for every pixel, with the normal interpolated between the vertices,
instead of once per vertex with the colour interpolated. The highlight becomes round and
smooth. Where it runs is the "shading" parameter, which this preset sets to "fragment".`, PHONG_BODY),
    params: Object.freeze({ shading: 'fragment' }),
  },
  {
    id: 'half-lambert',
    title: { ja: 'ハーフランバート', en: 'Half-Lambert' },
    description: { ja: '(n·l·0.5 + 0.5)²: 影の側も真っ暗にならない', en: '(n·l·0.5 + 0.5)²: the dark side keeps its shape' },
    lighting: lighting(`
Beyond the lecture, half-Lambert (Valve, Half-Life): the diffuse term (n.l * 0.5 + 0.5)^2
instead of max(n.l, 0), so that the side away from the light is not flat black but still
shows its shape. Specular as in Phong.`, TO_LIGHT + VIEW + `  float halfLambert = dot(normalEye, vectorToLightSource) * 0.5 + 0.5;
  float diffuseLightWeighting = halfLambert * halfLambert;
` + PHONG + PHONG_SUM),
    params: null,
  },
  {
    id: 'toon',
    title: { ja: 'トゥーン (段階的な拡散光)', en: 'Toon (quantised diffuse)' },
    description: { ja: '拡散光を 4 段階に、ハイライトは縁のはっきりした点に', en: 'Diffuse in 4 flat bands, a hard-edged highlight' },
    lighting: lighting(`
Beyond the lecture, toon (cel) shading: the diffuse term quantised into a few flat bands,
and the highlight either on or off, as in a cartoon.`, TO_LIGHT + VIEW + `  const float bands = 4.0;
  float lambert = max(dot(normalEye, vectorToLightSource), 0.0);
  float diffuseLightWeighting = floor(lambert * bands) / bands;
  vec3 reflectionVector = normalize(reflect(-vectorToLightSource, normalEye));
  float phong = pow(max(dot(reflectionVector, viewVectorEye), 0.0), uShininess);
  float specularLightWeighting = step(0.5, phong);
` + PHONG_SUM),
    params: null,
  },
  {
    id: 'rim',
    title: { ja: 'リムライト', en: 'Rim light' },
    description: { ja: '輪郭が光る: 視線に垂直な面ほど明るい', en: 'A glowing outline: brighter where the surface turns away from the eye' },
    lighting: lighting(`
Beyond the lecture, rim light: the lecture's Phong plus a glow along the outline, where the
surface turns away from the eye: (1 - max(n.v, 0))^3, in the specular light's colour at half
strength (at full strength the outline is plain white wherever the light also falls).`, TO_LIGHT + VIEW + LAMBERT + PHONG + `  const float rimStrength = 0.5;
  float rimLightWeighting = rimStrength * pow(1.0 - max(dot(normalEye, viewVectorEye), 0.0), 3.0);
  return ${AMBIENT_TERM} +
         ${DIFFUSE_TERM} +
         ${SPECULAR_TERM} +
         uSpecularLightColor * rimLightWeighting;
`),
    params: null,
  },
]);

/** The preset of `id`, or undefined. */
export function shaderPreset(id) {
  return SHADER_PRESETS.find((p) => p.id === id);
}
