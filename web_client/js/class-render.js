// Who draws this page's picture when the teacher decides it for the class (the "class"
// message's `render`, docs/classroom.md): "browser" and "auto" draw in this browser where it
// can (WebGL 2, shaders that compile) and keep the server's frames otherwise, saying so under
// the switch; "server" goes back to the server's frames. The student may still switch their
// own page: that choice (a click, or ?render= in the address) wins until the class setting
// changes again.

export const CLASS_RENDERS = ['server', 'browser', 'auto'];

export class ClassRender {
  /**
   * @param {object} o
   * @param {{set(mode: string): Promise<void>, showClassSetting(setting: string|null): void}} o.modes
   *        the page's render modes (render-modes.js)
   * @param {Location} o.location  ?render= there is the student's own choice
   */
  constructor({ modes, location }) {
    this.modes = modes;
    this.setting = null;  // the class's setting as last told; null before the first message
    this.own = new URLSearchParams(location.search).has('render');
  }

  /** The student picked a mode on the switch. */
  chose() {
    this.own = true;
    this.modes.showClassSetting(null);
  }

  /** A "class" message's `render` (anything unknown counts as "server", as before it existed). */
  set(render) {
    const setting = CLASS_RENDERS.includes(render) ? render : 'server';
    if (setting === this.setting) return;  // a lock or a spotlight changed, not this
    const first = this.setting === null;
    this.setting = setting;
    if (first && this.own) return;  // the page was opened in a mode of the student's choice
    this.own = false;
    this.modes.showClassSetting(setting === 'server' ? null : setting);
    this.modes.set(setting === 'server' ? 'server' : 'browser');
  }
}
