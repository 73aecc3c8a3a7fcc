// The scene's textures, the exact texels the server samples: GET /textures/{name} (a built-in
// texture as PNG, a file as it is), decoded with no colour-space conversion, no premultiplied
// alpha and no flip (row 0 of the image is t = 0, as the server uploads it), then mipmapped
// and sampled like the server: bilinear in the nearest mipmap level, repeat in s, clamp in t.
// Cached by name.

export class TextureCache {
  /**
   * @param {WebGL2RenderingContext} gl
   * @param {(name: string) => string} urlFor  the address of a texture by name
   * @param {{fetch?: typeof fetch, onLoaded?: (name: string) => void, onFailed?: (name: string, err: Error) => void}} [o]
   */
  constructor(gl, urlFor, { fetch = (...a) => globalThis.fetch(...a), onLoaded = () => {}, onFailed = () => {} } = {}) {
    Object.assign(this, { gl, urlFor, fetch, onLoaded, onFailed });
    this.textures = new Map();  // name → WebGLTexture, once uploaded
    this.loading = new Map();   // name → the promise of its upload
    this.failed = new Map();    // name → why it could not be loaded
  }

  /** The texture named `name`, or null while it loads (onLoaded(name) follows, or onFailed). */
  get(name) {
    const texture = this.textures.get(name);
    if (texture || this.loading.has(name) || this.failed.has(name)) return texture ?? null;
    this.ready(name).then(() => this.onLoaded(name), (err) => {
      this.failed.set(name, err);  // not asked for again on every frame
      this.onFailed(name, err);
    });
    return null;
  }

  /** Resolves once the texture named `name` is uploaded; rejects when it cannot be. */
  ready(name) {
    if (this.textures.has(name)) return Promise.resolve();
    if (!this.loading.has(name)) this.loading.set(name, this.load(name).finally(() => this.loading.delete(name)));
    return this.loading.get(name);
  }

  async load(name) {
    const res = await this.fetch(this.urlFor(name));
    if (!res.ok) throw new Error(`GET /textures/${name}: HTTP ${res.status}`);
    // imageOrientation stays the default: no flip.
    const bitmap = await createImageBitmap(await res.blob(), { colorSpaceConversion: 'none', premultiplyAlpha: 'none' });
    if (this.gl.isContextLost()) throw new Error('the WebGL context was lost');
    this.textures.set(name, upload(this.gl, bitmap));
    bitmap.close();
  }
}

function upload(gl, image) {
  const texture = gl.createTexture();
  gl.bindTexture(gl.TEXTURE_2D, texture);
  // For an ImageBitmap the decode options above already decide; these say the same for any
  // other source, and are WebGL's defaults except the colour-space conversion.
  gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
  gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
  gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, image);
  gl.generateMipmap(gl.TEXTURE_2D);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.LINEAR_MIPMAP_NEAREST);  // as the server
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.LINEAR);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
  gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.CLAMP_TO_EDGE);
  return texture;
}
