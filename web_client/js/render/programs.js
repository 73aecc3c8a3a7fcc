// The server's own shader files, put together exactly as the server does (docs/scene.md):
// after the #version line the variant's defines, then "#line 1 1", lighting.glsl, (in the
// vertex shader) "#line 1 2", deform.glsl, then "#line 2 0" and the rest, so that a compile
// error names the right file and line. Four scene variants (PER_FRAGMENT × BLINN) and the
// light marker's program.

export const SHADER_FILES = ['scene.vert', 'scene.frag', 'lighting.glsl', 'deform.glsl', 'marker.vert', 'marker.frag'];

/** What is spliced into each scene shader, in source-string order 1, 2, … */
export const VERTEX_INCLUDES = ['lighting.glsl', 'deform.glsl'];
export const FRAGMENT_INCLUDES = ['lighting.glsl'];

/** The scene program's variants in the server's order; the index is variantIndex(). */
export const VARIANTS = [[], ['BLINN'], ['PER_FRAGMENT'], ['PER_FRAGMENT', 'BLINN']];

/** The variant for a params document: shading "fragment" → PER_FRAGMENT, specular_model "blinn" → BLINN. */
export function variantIndex(params) {
  return (params?.shading === 'fragment' ? 2 : 0) + (params?.material?.specular_model === 'blinn' ? 1 : 0);
}

/**
 * One shader's text: `source` with the defines and the included files spliced in after its
 * #version line. includes: the files' texts, in source-string order 1, 2, …
 */
export function spliceShader(source, defines = [], includes = []) {
  if (!defines.length && !includes.length) return source;
  const eol = source.indexOf('\n');  // #version must stay the first line
  if (eol < 0) return source;
  let out = source.slice(0, eol + 1);
  for (const d of defines) out += `#define ${d} 1\n`;
  includes.forEach((text, k) => {
    out += `#line 1 ${k + 1}\n${text}`;
    if (!out.endsWith('\n')) out += '\n';
  });
  return `${out}#line 2 0\n${source.slice(eol + 1)}`;
}

/**
 * "file:line: shader compile error:" plus the driver's log, where the line is the first
 * position in the log ("ERROR: 0:12:" from ANGLE, "0:12(5):" from Mesa) and source string k ≥ 1
 * is includes[k - 1]. The same message as the server's.
 */
export function compileErrorMessage(file, includes, log) {
  const m = /(?:^|\s|ERROR:\s*)(\d+):(\d+)[(:]/.exec(log);
  const source = m ? Number(m[1]) : 0;
  const culprit = source >= 1 && source <= includes.length ? includes[source - 1] : file;
  return `${culprit}:${m ? m[2] : '?'}: shader compile error:\n${String(log).trim()}`;
}

/** Fetches the shader files from `base` (…/shaders/): {name: text}. Throws naming a file that fails. */
export async function fetchShaderSources(base, fetchFn = (...a) => globalThis.fetch(...a)) {
  const texts = await Promise.all(SHADER_FILES.map(async (name) => {
    const res = await fetchFn(new URL(name, base).href);
    if (!res.ok) throw new Error(`GET /shaders/${name}: HTTP ${res.status}`);
    return [name, await res.text()];
  }));
  return Object.fromEntries(texts);
}

/**
 * Compiles and links every program. Returns {scene: [4 programs], marker}; each program is
 * {program, uniforms: Map(name → {location, type})}. Throws "file:line: …" on an error.
 * A room's own lighting.glsl or deform.glsl is passed in `sources` under the same name.
 */
export function createPrograms(gl, sources) {
  const scene = createScenePrograms(gl, sources);
  const marker = link(gl,
    compile(gl, gl.VERTEX_SHADER, 'marker.vert', sources['marker.vert']),
    compile(gl, gl.FRAGMENT_SHADER, 'marker.frag', sources['marker.frag']),
    'marker.vert + marker.frag');
  return { scene, marker };
}

/**
 * The four scene programs alone (what a room's own lighting.glsl / deform.glsl changes), in
 * variantIndex() order. Throws "file:line: …" on an error, having deleted what it made.
 */
export function createScenePrograms(gl, sources) {
  const vertexIncludes = VERTEX_INCLUDES.map((name) => sources[name]);
  const fragmentIncludes = FRAGMENT_INCLUDES.map((name) => sources[name]);
  const made = [];
  try {
    for (const defines of VARIANTS) {
      const vs = compile(gl, gl.VERTEX_SHADER, 'scene.vert', spliceShader(sources['scene.vert'], defines, vertexIncludes), VERTEX_INCLUDES);
      let fs;
      try {
        fs = compile(gl, gl.FRAGMENT_SHADER, 'scene.frag', spliceShader(sources['scene.frag'], defines, fragmentIncludes), FRAGMENT_INCLUDES);
      } catch (err) {
        gl.deleteShader(vs);  // a student may try many: nothing left behind
        throw err;
      }
      made.push(link(gl, vs, fs, 'scene.vert + scene.frag'));
    }
  } catch (err) {
    deletePrograms(gl, made);
    throw err;
  }
  return made;
}

/** Frees programs made by createScenePrograms(). */
export function deletePrograms(gl, programs) {
  for (const { program } of programs) gl.deleteProgram(program);
}

function compile(gl, type, file, text, includes = []) {
  const shader = gl.createShader(type);
  gl.shaderSource(shader, text);
  gl.compileShader(shader);
  if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS) && !gl.isContextLost()) {
    const log = gl.getShaderInfoLog(shader) ?? '';
    gl.deleteShader(shader);
    throw new Error(compileErrorMessage(file, includes, log));
  }
  return shader;
}

function link(gl, vs, fs, what) {
  const program = gl.createProgram();
  gl.attachShader(program, vs);
  gl.attachShader(program, fs);
  gl.linkProgram(program);
  if (!gl.getProgramParameter(program, gl.LINK_STATUS) && !gl.isContextLost()) {
    const log = (gl.getProgramInfoLog(program) ?? '').trim();
    for (const s of [vs, fs]) gl.deleteShader(s);
    gl.deleteProgram(program);
    throw new Error(`${what}: shader link error:\n${log}`);
  }
  gl.detachShader(program, vs);
  gl.detachShader(program, fs);
  gl.deleteShader(vs);
  gl.deleteShader(fs);
  // Every active uniform with its GL type, so that a parameter's value is set by what the
  // shader declares (float, vec3, int, bool) and a new one needs no change here.
  const uniforms = new Map();
  const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS) ?? 0;
  for (let i = 0; i < count; i++) {
    const info = gl.getActiveUniform(program, i);
    if (info) uniforms.set(info.name, { location: gl.getUniformLocation(program, info.name), type: info.type });
  }
  return { program, uniforms };
}
