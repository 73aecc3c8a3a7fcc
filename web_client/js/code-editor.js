// One shader file's editor: a plain textarea (no wrapping, so that a line of text is a line of
// the gutter) with the line numbers in a gutter beside it and a band behind each line with an
// error, both moved with the textarea's scroll and kept in step when it is resized or the text
// grows. Keys: Tab indents and Shift+Tab unindents (text-indent.js, one undoable step each);
// Escape, then Tab, leaves the box as Tab does anywhere else, so a keyboard user is never
// trapped; Ctrl+Enter (Cmd+Enter on a Mac) applies.

import { indentEdit } from './text-indent.js';

export class CodeEditor {
  /**
   * @param {HTMLElement} box  the editor's (empty) element: it gets the gutter and the textarea
   * @param {object} o
   * @param {string} o.id  the textarea's id
   * @param {string} o.labelledBy  the id of what names the file (its tab)
   * @param {string} o.describedBy  the ids of the key hint and the errors
   * @param {() => void} o.onApply  Ctrl/Cmd+Enter
   * @param {() => void} o.onInput  the text changed
   */
  constructor(box, { id, labelledBy, describedBy, onApply, onInput }) {
    this.box = box;
    const el = (tag, className, attrs = {}) => {
      const e = document.createElement(tag);
      e.className = className;
      for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v);
      return e;
    };
    this.gutter = el('div', 'code-gutter');
    this.marks = el('div', 'code-marks', { 'aria-hidden': 'true' });
    // No wrapping, no spelling or case help: a line of code is a line of the gutter, as typed.
    this.textarea = el('textarea', 'code-text', {
      id, wrap: 'off', spellcheck: 'false', autocomplete: 'off', autocapitalize: 'off', autocorrect: 'off',
      'aria-labelledby': labelledBy, 'aria-describedby': describedBy,
    });
    const clip = el('div', 'code-gutter-clip', { 'aria-hidden': 'true' });
    clip.append(this.gutter);
    const area = el('div', 'code-area');
    area.append(this.marks, this.textarea);
    box.replaceChildren(clip, area);
    this.lines = 0;          // line numbers in the gutter
    this.markers = new Map();
    this.escaped = false;    // Escape was the last key: the next Tab leaves the box
    Object.assign(this, { onApply, onInput });
    const ta = this.textarea;
    ta.addEventListener('keydown', (e) => this.onKey(e));
    ta.addEventListener('blur', () => { this.escaped = false; });
    ta.addEventListener('input', () => {
      this.refresh();
      this.onInput();
    });
    ta.addEventListener('scroll', () => this.follow());
    // A resize (the handle, a narrower window, larger text) can move the scroll position.
    if (typeof ResizeObserver === 'function') new ResizeObserver(() => this.follow()).observe(ta);
    this.refresh();
  }

  get value() {
    return this.textarea.value;
  }

  /** Replaces the text without a trace in the undo history (the room's text, not the student's edit). */
  set value(text) {
    this.textarea.value = text;
    this.textarea.scrollTop = 0;
    this.refresh();
  }

  /**
   * Replaces the text as an edit the student can undo (Ctrl+Z brings back what was there): a
   * preset, the room's version loaded over unapplied edits.
   */
  replaceAll(text) {
    const ta = this.textarea;
    const before = document.activeElement;
    ta.focus();
    // execCommand keeps the browser's undo history, but edits whatever has the focus: a hidden
    // tab's textarea cannot take it, and gets a plain assignment.
    let done = false;
    if (document.activeElement === ta) {
      ta.select();
      done = text ? document.execCommand('insertText', false, text) : document.execCommand('delete');
    }
    if (!done || ta.value !== text) ta.value = text;
    ta.setSelectionRange(0, 0);
    ta.scrollTop = 0;
    if (before && before !== ta && typeof before.focus === 'function') before.focus();
    this.refresh();
  }

  onKey(e) {
    // A key that an input method is composing with (Japanese comments) is the input method's.
    if (e.isComposing || e.keyCode === 229) return;
    const escaped = this.escaped;
    this.escaped = e.key === 'Escape';
    if (e.key === 'Tab' && !escaped && !e.ctrlKey && !e.altKey && !e.metaKey) {
      e.preventDefault();
      this.indent(e.shiftKey);
    } else if (e.key === 'Enter' && (e.ctrlKey || e.metaKey)) {
      e.preventDefault();
      this.onApply();
    }
  }

  indent(outdent) {
    const ta = this.textarea;
    const edit = indentEdit(ta.value, ta.selectionStart, ta.selectionEnd, outdent);
    if (edit.insert === ta.value.slice(edit.from, edit.to)) return;  // nothing to take off
    ta.setSelectionRange(edit.from, edit.to);
    const done = edit.insert ? document.execCommand('insertText', false, edit.insert) : document.execCommand('delete');
    if (!done) ta.setRangeText(edit.insert, edit.from, edit.to);
    ta.setSelectionRange(edit.selectionStart, edit.selectionEnd);
    if (!done) ta.dispatchEvent(new Event('input'));  // execCommand sends its own
  }

  /** The gutter has one number per line of the text, and the marks stay on their lines. */
  refresh() {
    const count = this.textarea.value.split('\n').length;
    if (count !== this.lines) {
      const numbers = [];
      for (let n = 1; n <= count; n++) {
        const line = document.createElement('span');
        line.className = 'code-line-number';
        line.dataset.line = String(n);
        line.textContent = String(n);
        numbers.push(line);
      }
      this.gutter.replaceChildren(...numbers);
      this.box.style.setProperty('--gutter-digits', String(Math.max(2, String(count).length)));
      this.lines = count;
      this.showMarkers();
    }
    this.follow();
  }

  /** Moves the gutter and the marks with the textarea's scroll. */
  follow() {
    const shift = `translateY(${-this.textarea.scrollTop}px)`;
    this.gutter.style.transform = shift;
    this.marks.style.transform = shift;
  }

  /**
   * Marks lines with errors: `markers` a Map line -> [{column, message}] (line 0, the file as
   * a whole, has no line to mark). A marked number's tooltip holds the messages.
   */
  setMarkers(markers) {
    this.markers = markers;
    this.showMarkers();
  }

  showMarkers() {
    const bands = [];
    for (const number of this.gutter.children) {
      const line = Number(number.dataset.line);
      const list = this.markers.get(line);
      number.classList.toggle('has-error', Boolean(list));
      if (list) number.title = list.map((m) => (m.column ? `${line}:${m.column}: ${m.message}` : `${line}: ${m.message}`)).join('\n');
      else number.removeAttribute('title');
      if (list) {
        const band = document.createElement('span');
        band.className = 'code-error-band';
        band.style.setProperty('--line', String(line - 1));
        bands.push(band);
      }
    }
    this.marks.replaceChildren(...bands);
    this.textarea.setAttribute('aria-invalid', String(this.markers.size > 0));
  }

  /** Puts the caret on `line` (from 1) with the line selected, scrolled into the middle of the box. */
  jumpTo(line) {
    const ta = this.textarea;
    const lines = ta.value.split('\n');
    const n = Math.min(Math.max(1, line), lines.length);
    const start = lines.slice(0, n - 1).reduce((sum, l) => sum + l.length + 1, 0);
    ta.focus();
    ta.setSelectionRange(start, start + lines[n - 1].length);
    const lineHeight = parseFloat(getComputedStyle(ta).lineHeight) || 20;
    ta.scrollTop = Math.max(0, (n - 1) * lineHeight - ta.clientHeight / 3);
    this.follow();
  }
}
