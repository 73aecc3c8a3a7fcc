// Full screen for the stage (the view with its bar): the #btn-fullscreen button, hidden where
// the browser has no full screen, with the webkit-prefixed API for Safari.

/** Wires the button; returns the toggle, for the keyboard shortcut. */
export function setUpFullscreen(doc, button, stage) {
  const current = () => doc.fullscreenElement ?? doc.webkitFullscreenElement ?? null;
  async function toggle() {
    try {
      if (current()) await (doc.exitFullscreen ?? doc.webkitExitFullscreen).call(doc);
      else await (stage.requestFullscreen ?? stage.webkitRequestFullscreen).call(stage);
    } catch {
      /* refused (e.g. not from a user gesture): nothing to do */
    }
  }
  if (!(doc.fullscreenEnabled || doc.webkitFullscreenEnabled)) button.hidden = true;
  button.addEventListener('click', toggle);
  const changed = () => {
    const on = Boolean(current());
    button.setAttribute('aria-pressed', String(on));
    stage.classList.toggle('fullscreen', on);
  };
  doc.addEventListener('fullscreenchange', changed);
  doc.addEventListener('webkitfullscreenchange', changed);
  return toggle;
}
