// Where a frame is drawn: a framebuffer like the server's (RGBA8 colour, 24-bit depth,
// multisampled when render.samples asks for it, then resolved). That is the canvas's own
// drawing buffer when it has a 24-bit depth buffer and no multisampling is asked for (the
// usual case: no copy); otherwise an offscreen framebuffer, copied to the canvas at the end,
// so that the depth test and the samples are the server's whatever the browser gave.

export class RenderTarget {
  /** @param {WebGL2RenderingContext} gl  made with depth: true, antialias: false */
  constructor(gl) {
    this.gl = gl;
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    this.canvasDepth24 = gl.getParameter(gl.DEPTH_BITS) >= 24;
    this.size = null;        // "W×H×samples" the offscreen framebuffers were made for
    this.draw = null;        // the framebuffer drawn into (null: the canvas's own)
    this.resolved = null;    // its single-sample copy (the same as `draw` without multisampling)
    this.buffers = [];
  }

  /** Binds a W×H framebuffer with `samples` (0, 2, 4; capped by the GPU) and sets the viewport. */
  begin(width, height, samples = 0) {
    const gl = this.gl;
    if (gl.canvas.width !== width || gl.canvas.height !== height) {
      gl.canvas.width = width;
      gl.canvas.height = height;
    }
    const effective = samples > 1 ? Math.min(samples, gl.getParameter(gl.MAX_SAMPLES)) : 0;
    const key = effective === 0 && this.canvasDepth24 ? 'canvas' : `${width}×${height}×${effective}`;
    if (this.size !== key) this.rebuild(width, height, effective, key);
    gl.bindFramebuffer(gl.FRAMEBUFFER, this.draw);
    gl.viewport(0, 0, width, height);
  }

  /** Resolves the multisampled picture and copies it to the canvas (nothing to do when drawn there). */
  end() {
    const gl = this.gl;
    if (!this.draw) return;
    const { width, height } = gl.canvas;
    if (this.draw !== this.resolved) this.blit(this.draw, this.resolved, width, height);
    this.blit(this.resolved, null, width, height);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
  }

  blit(from, to, width, height) {
    const gl = this.gl;
    gl.bindFramebuffer(gl.READ_FRAMEBUFFER, from);
    gl.bindFramebuffer(gl.DRAW_FRAMEBUFFER, to);
    gl.blitFramebuffer(0, 0, width, height, 0, 0, width, height, gl.COLOR_BUFFER_BIT, gl.NEAREST);
  }

  rebuild(width, height, samples, key) {
    const gl = this.gl;
    for (const b of this.buffers) gl.deleteRenderbuffer(b);
    for (const f of new Set([this.draw, this.resolved])) if (f) gl.deleteFramebuffer(f);
    this.buffers = [];
    this.draw = this.resolved = null;
    if (key !== 'canvas') {
      this.resolved = this.framebuffer(width, height, 0);
      this.draw = samples > 1 ? this.framebuffer(width, height, samples) : this.resolved;
    }
    this.size = key;
  }

  framebuffer(width, height, samples) {
    const gl = this.gl;
    const fb = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
    for (const [format, attachment] of [[gl.RGBA8, gl.COLOR_ATTACHMENT0], [gl.DEPTH_COMPONENT24, gl.DEPTH_ATTACHMENT]]) {
      const rb = gl.createRenderbuffer();
      gl.bindRenderbuffer(gl.RENDERBUFFER, rb);
      gl.renderbufferStorageMultisample(gl.RENDERBUFFER, samples, format, width, height);
      gl.framebufferRenderbuffer(gl.FRAMEBUFFER, attachment, gl.RENDERBUFFER, rb);
      this.buffers.push(rb);
    }
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    if (status !== gl.FRAMEBUFFER_COMPLETE && !gl.isContextLost()) {
      throw new Error(`offscreen framebuffer incomplete: status 0x${status.toString(16)}`);
    }
    return fb;
  }
}
