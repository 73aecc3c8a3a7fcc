// A row of tabs (role="tablist") over their panels, as the WAI-ARIA tabs pattern has it: a
// click or Enter picks a tab; Left/Right (and Home/End) move between tabs and pick them; only
// the picked tab is in the Tab order, so that Tab goes on into its panel.

export class TabStrip {
  /**
   * @param {HTMLElement} list  the role="tablist" element; its [role="tab"] children name their
   *        panel in aria-controls
   * @param {(name: string) => void} onPick  a tab was picked (its data-tab)
   */
  constructor(list, onPick) {
    this.tabs = [...list.querySelectorAll('[role="tab"]')];
    this.onPick = onPick;
    for (const tab of this.tabs) {
      tab.addEventListener('click', () => this.pick(tab.dataset.tab));
      tab.addEventListener('keydown', (e) => this.onKey(e, tab));
    }
    this.current = this.tabs[0]?.dataset.tab ?? null;
  }

  onKey(e, tab) {
    const at = this.tabs.indexOf(tab);
    const to = { ArrowRight: at + 1, ArrowLeft: at - 1, Home: 0, End: this.tabs.length - 1 }[e.key];
    if (to === undefined) return;
    e.preventDefault();
    const next = this.tabs[(to + this.tabs.length) % this.tabs.length];
    this.pick(next.dataset.tab);
    next.focus();
  }

  /** Shows the panel of tab `name`. */
  pick(name) {
    const tab = this.tabs.find((t) => t.dataset.tab === name);
    if (!tab) return;
    for (const t of this.tabs) {
      const on = t === tab;
      t.setAttribute('aria-selected', String(on));
      t.tabIndex = on ? 0 : -1;
      document.getElementById(t.getAttribute('aria-controls')).hidden = !on;
    }
    const changed = this.current !== name;
    this.current = name;
    if (changed) this.onPick(name);
  }
}
