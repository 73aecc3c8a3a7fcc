// The page's keys: F full screen, S snapshot, Space play/pause (on the view only, so that Space
// still scrolls and presses buttons elsewhere); none while typing or with a modifier.

/**
 * The action a key press asks for: 'fullscreen', 'snapshot', 'play' or null.
 * @param {{key: string, ctrlKey?: boolean, metaKey?: boolean, altKey?: boolean, defaultPrevented?: boolean}} e
 * @param {{typing: boolean, onView: boolean}} where  typing: in a text field; onView: focus on the page or the view
 */
export function shortcutFor(e, { typing, onView }) {
  if (e.ctrlKey || e.metaKey || e.altKey || e.defaultPrevented || typing) return null;
  const key = e.key.toLowerCase();
  if (key === 'f') return 'fullscreen';
  if (key === 's') return 'snapshot';
  if (key === ' ' && onView) return 'play';
  return null;
}

/**
 * Listens for the keys on `doc`. isView(target): whether Space there means play/pause.
 * @param {{fullscreen: () => void, snapshot: () => void, play: () => void}} actions
 */
export function listenForShortcuts(doc, isView, actions) {
  doc.addEventListener('keydown', (e) => {
    const t = e.target;
    const typing = t instanceof HTMLElement && (t.isContentEditable || ['INPUT', 'SELECT', 'TEXTAREA'].includes(t.tagName));
    const action = shortcutFor(e, { typing, onView: t === doc.body || isView(t) });
    if (!action) return;
    e.preventDefault();
    actions[action]();
  });
}
