// The "reduced quality: slow link" badge on the view: shown while the server sends this page a
// lighter or half-size tier of its frames because its link cannot carry the full one
// (docs/api.md, "Quality per link"). Not for a drag's frames, lighter on purpose, nor for
// pictures the page draws itself.

/** True when a frame's metadata says its link holds it below the full tier. */
export function isReduced(meta, by = 'server') {
  if (by !== 'server' || !meta) return false;
  const tier = meta.tier ?? 'full';
  return tier !== 'full' && (meta.role ?? 'live') === 'live';
}

/** Pixels to draw a frame at: a half-size ("small") frame fills the full frame's size. */
export function drawSize(meta, width, height) {
  return meta?.tier === 'small' ? { width: width * 2, height: height * 2 } : { width, height };
}

export class TierBadge {
  /** @param {HTMLElement} badge  #tier-badge (its text comes from data-i18n) */
  constructor(badge) {
    this.badge = badge;
  }

  /** A picture was shown: the badge follows its tier (a drag's or a still's leave it as it is). */
  shown({ meta, by }) {
    if (by === 'server' && meta && (meta.role ?? 'live') !== 'live') return;
    const reduced = isReduced(meta, by);
    this.badge.hidden = !reduced;
    this.badge.dataset.tier = by === 'server' ? (meta?.tier ?? 'full') : '';
  }
}
