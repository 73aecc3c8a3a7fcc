// Builds the parameter controls from the server's JSON Schema (GET /api/schema) — nothing is
// hand-listed: each leaf's "x-widget" (color, vec3, slider, toggle, select; else its type)
// picks the input, its title / x-title-ja the label, its range the slider. Every input carries
// data-param="<dotted path>" (vector parts: "light.position.0" …).
//
// A control the user is working (pointer down, typing in a number field, or edited in the
// last moment) is not overwritten by broadcasts; it catches up when the user lets go.

import { ENUM_TITLES, STRINGS, fill, pick } from './i18n.js';
import { formatNumber, hexToRgb, rgbToHex, sliderScale } from './format.js';
import { getPath } from './json-path.js';

const OPEN_GROUPS = new Set(['light', 'material', 'scene']);
const EDIT_GRACE_MS = 1200;

let uid = 0;
const nextId = (prefix) => `${prefix}-${++uid}`;

/** The leaves of a schema: [{path, schema}], in display order. */
export function schemaLeaves(schema, prefix = '') {
  const out = [];
  for (const [key, node] of orderedEntries(schema)) {
    const path = prefix ? `${prefix}.${key}` : key;
    if (node && node.type === 'object' && node.properties) out.push(...schemaLeaves(node, path));
    else out.push({ path, schema: node ?? {} });
  }
  return out;
}

/** An object schema's members in display order: the server lists them under "x-order"
 *  (table order; JSON libraries may sort the keys themselves). */
function orderedEntries(objectSchema) {
  const properties = objectSchema?.properties ?? {};
  const order = Array.isArray(objectSchema?.['x-order']) ? objectSchema['x-order'] : [];
  const rank = (k) => (order.includes(k) ? order.indexOf(k) : order.length);
  return Object.entries(properties).sort(([a], [b]) => rank(a) - rank(b));
}

export class ControlPanel {
  /**
   * @param {HTMLElement} container
   * @param {object} schema
   * @param {{lang: string, onEdit: (path: string, value: unknown) => void,
   *          unconfirmed?: () => Set<string>}} options  unconfirmed: paths with local values
   *          the server has not confirmed yet
   */
  constructor(container, schema, { lang, onEdit, unconfirmed = () => new Set() }) {
    this.container = container;
    this.schema = schema;
    this.lang = lang;
    this.onEdit = onEdit;
    this.unconfirmed = unconfirmed;
    this.controls = new Map();   // path → control
    this.labels = [];            // {el, pair} to re-translate
    this.enumOptions = [];       // {option, value}
    this.latest = null;          // the latest params document seen
    this.build();
  }

  build() {
    // Sections in schema order; top-level leaves (shading, model, texture) share one "scene"
    // section, placed where the first of them stands.
    const sections = [];
    let scene = null;
    for (const [key, node] of orderedEntries(this.schema)) {
      if (node && node.type === 'object' && node.properties) {
        sections.push({ key, title: groupTitle(key, node), entries: [[key, node]], nested: true });
        continue;
      }
      if (!scene) {
        scene = { key: 'scene', title: groupTitle('scene', {}), entries: [], nested: false };
        sections.push(scene);
      }
      scene.entries.push([key, node ?? {}]);
    }

    const frag = document.createDocumentFragment();
    for (const section of sections) {
      const details = document.createElement('details');
      details.className = 'group';
      details.dataset.group = section.key;
      details.open = OPEN_GROUPS.has(section.key);
      const summary = document.createElement('summary');
      const h = document.createElement('span');
      h.className = 'group-title';
      this.label(h, section.title);
      summary.append(h);
      details.append(summary);
      const body = document.createElement('div');
      body.className = 'group-body';
      for (const [key, node] of section.entries) {
        if (section.nested) this.addObject(body, node, key);
        else body.append(this.leaf(key, node));
      }
      details.append(body);
      frag.append(details);
    }
    this.container.replaceChildren(frag);
  }

  addObject(parent, node, path) {
    for (const [key, child] of orderedEntries(node)) {
      const childPath = `${path}.${key}`;
      if (child && child.type === 'object' && child.properties) {
        const fs = document.createElement('fieldset');
        fs.className = 'subgroup';
        const legend = document.createElement('legend');
        this.label(legend, groupTitle(key, child));
        fs.append(legend);
        this.addObject(fs, child, childPath);
        parent.append(fs);
      } else {
        parent.append(this.leaf(childPath, child ?? {}));
      }
    }
  }

  label(el, pair) {
    this.labels.push({ el, pair });
    fill(el, pair, this.lang);
  }

  leaf(path, schema) {
    const widget = widgetOf(schema);
    const row = document.createElement('div');
    row.className = `control control-${widget}`;
    row.dataset.path = path;
    const pair = { ja: schema['x-title-ja'] ?? schema.title ?? path, en: schema.title ?? path };
    const descId = schema.description ? nextId('desc') : '';
    const control = { path, schema, widget, row, editedAt: -Infinity, pointer: false, typing: false };

    const make = { color: makeColor, vec3: makeVec3, slider: makeSlider, toggle: makeToggle, select: makeSelect }[widget] ?? makeReadonly;
    make.call(this, control, pair, descId);

    if (schema.description) {
      // English, unless the schema also gives "x-description-ja".
      const p = document.createElement('p');
      p.className = 'desc';
      p.id = descId;
      if (schema['x-description-ja']) this.label(p, { ja: schema['x-description-ja'], en: schema.description });
      else {
        p.lang = 'en';
        p.textContent = schema.description;
      }
      row.append(p);
    }
    row.addEventListener('pointerdown', () => { control.pointer = true; });
    const release = () => {
      if (!control.pointer) return;
      control.pointer = false;
      this.catchUp(control);
    };
    window.addEventListener('pointerup', release);
    window.addEventListener('pointercancel', release);
    row.addEventListener('focusout', () => setTimeout(() => this.catchUp(control), 0));
    this.controls.set(path, control);
    return row;
  }

  /** The user changed a control to value. */
  edited(control, value) {
    control.editedAt = performance.now();
    this.onEdit(control.path, value);
    // If the server refuses the value, the control must not keep showing it.
    clearTimeout(control.catchUpTimer);
    control.catchUpTimer = setTimeout(() => this.catchUp(control), EDIT_GRACE_MS + 50);
  }

  /** Whether a broadcast must leave this control alone now. */
  isBusy(control) {
    return control.pointer || control.typing || performance.now() - control.editedAt < EDIT_GRACE_MS;
  }

  /** Shows a params document, leaving busy controls and unconfirmed paths as they are. */
  update(params, unconfirmed = new Set()) {
    this.latest = params;
    for (const control of this.controls.values()) {
      if (unconfirmed.has(control.path) || this.isBusy(control)) continue;
      const value = getPath(params, control.path);
      if (value !== undefined) control.set(value);
    }
  }

  catchUp(control) {
    if (!this.latest || this.isBusy(control) || this.unconfirmed().has(control.path)) {
      if (this.latest && !control.pointer && !control.typing) {
        // Edited a moment ago or still unconfirmed: look again a little later.
        clearTimeout(control.catchUpTimer);
        control.catchUpTimer = setTimeout(() => this.catchUp(control), EDIT_GRACE_MS);
      }
      return;
    }
    const value = getPath(this.latest, control.path);
    if (value !== undefined) control.set(value);
  }

  setLanguage(lang) {
    this.lang = lang;
    for (const { el, pair } of this.labels) fill(el, pair, lang);
    for (const { option, value } of this.enumOptions) option.textContent = enumTitle(value, lang);
  }
}

function groupTitle(key, node) {
  if (node.title || node['x-title-ja']) return { ja: node['x-title-ja'] ?? node.title, en: node.title ?? node['x-title-ja'] };
  const known = STRINGS[`group.${key}`];
  if (known) return known;
  const words = key.replace(/_/g, ' ');
  return { ja: words, en: words.charAt(0).toUpperCase() + words.slice(1) };
}

function widgetOf(schema) {
  const w = schema['x-widget'];
  if (['color', 'vec3', 'slider', 'toggle', 'select'].includes(w)) return w;
  if (Array.isArray(schema.enum)) return 'select';
  if (schema.type === 'boolean') return 'toggle';
  if (schema.type === 'number' || schema.type === 'integer') return 'slider';
  if (schema.type === 'array' && (schema.minItems ?? 3) === 3) return 'vec3';
  return 'readonly';
}

function enumTitle(value, lang) {
  const pair = ENUM_TITLES[String(value)];
  if (!pair) return String(value);
  const { primary, secondary } = pick(pair, lang);
  return secondary && secondary !== primary ? `${primary} — ${secondary}` : primary;
}

function labelFor(panel, pair, forId) {
  const label = document.createElement('label');
  label.className = 'control-label';
  if (forId) label.htmlFor = forId;
  panel.label(label, pair);
  return label;
}

// ---- widgets: each fills control.row and defines control.set(value) ----

function makeColor(control, pair, descId) {
  const id = nextId('in');
  const input = document.createElement('input');
  input.type = 'color';
  input.id = id;
  input.dataset.param = control.path;
  if (descId) input.setAttribute('aria-describedby', descId);
  const out = document.createElement('output');
  out.className = 'rgb-readout';
  out.htmlFor = id;
  const swatch = document.createElement('div');
  swatch.className = 'color-line';
  swatch.append(input, out);
  control.row.append(labelFor(this, pair, id), swatch);
  const show = (rgb) => { out.textContent = rgb.map((c) => c.toFixed(2)).join(' '); };
  control.set = (value) => {
    if (!Array.isArray(value)) return;
    const hex = rgbToHex(value);
    if (input.value !== hex) input.value = hex;
    show(value);
  };
  input.addEventListener('input', () => {
    const rgb = hexToRgb(input.value);
    if (!rgb) return;
    show(rgb);
    this.edited(control, rgb);
  });
}

function makeSlider(control, pair, descId) {
  const s = control.schema;
  const integer = s.type === 'integer';
  const min = Number.isFinite(s.minimum) ? s.minimum : 0;
  const max = Number.isFinite(s.maximum) ? s.maximum : (integer ? 100 : 1);
  const scale = sliderScale(min, max, integer);
  const numId = nextId('in');
  const range = document.createElement('input');
  range.type = 'range';
  range.min = String(scale.min);
  range.max = String(scale.max);
  range.step = String(scale.step);
  range.dataset.param = control.path;
  if (descId) range.setAttribute('aria-describedby', descId);
  const number = document.createElement('input');
  number.type = 'number';
  number.id = numId;
  number.min = String(min);
  number.max = String(max);
  number.step = integer ? '1' : 'any';
  number.inputMode = integer ? 'numeric' : 'decimal';
  number.dataset.param = control.path;
  if (descId) number.setAttribute('aria-describedby', descId);
  const label = labelFor(this, pair, numId);
  label.id = nextId('lbl');
  range.setAttribute('aria-labelledby', label.id);
  const line = document.createElement('div');
  line.className = 'slider-line';
  line.append(range, number);
  control.row.append(label, line);

  const valid = (v) => Number.isFinite(v) && v >= min && v <= max && (!integer || Number.isInteger(v));
  control.set = (value) => {
    if (typeof value !== 'number') return;
    range.value = String(scale.toSlider(value));
    range.setAttribute('aria-valuetext', formatNumber(value));
    if (document.activeElement !== number || !control.typing) number.value = formatNumber(value, 3);
    number.removeAttribute('aria-invalid');
  };
  range.addEventListener('input', () => {
    const v = scale.fromSlider(range.value);
    number.value = formatNumber(v, 3);
    range.setAttribute('aria-valuetext', number.value);
    this.edited(control, v);
  });
  number.addEventListener('focus', () => { control.typing = true; });
  number.addEventListener('blur', () => { control.typing = false; });
  number.addEventListener('input', () => {
    const v = number.valueAsNumber;
    if (!valid(v)) {
      number.setAttribute('aria-invalid', 'true');
      return;
    }
    number.removeAttribute('aria-invalid');
    range.value = String(scale.toSlider(v));
    this.edited(control, v);
  });
  number.addEventListener('change', () => {
    let v = number.valueAsNumber;
    if (!Number.isFinite(v)) return;
    v = Math.min(max, Math.max(min, integer ? Math.round(v) : v));
    number.value = formatNumber(v, 3);
    number.removeAttribute('aria-invalid');
    range.value = String(scale.toSlider(v));
    this.edited(control, v);
  });
}

function makeVec3(control, pair, descId) {
  const s = control.schema;
  const items = s.items ?? {};
  const min = Number.isFinite(items.minimum) ? items.minimum : -10;
  const max = Number.isFinite(items.maximum) ? items.maximum : 10;
  // A wide range (±100) on a slider leaves no room for the values that matter; the slider
  // covers ±20 and the number field the whole range.
  const soft = max - min > 40 ? { min: Math.max(min, -20), max: Math.min(max, 20) } : { min, max };
  const fs = document.createElement('fieldset');
  fs.className = 'vec3';
  const legend = document.createElement('legend');
  legend.className = 'control-label';
  this.label(legend, pair);
  fs.append(legend);
  if (descId) fs.setAttribute('aria-describedby', descId);
  const parts = ['x', 'y', 'z'].map((axis, i) => {
    const id = nextId('in');
    const line = document.createElement('div');
    line.className = 'slider-line axis-line';
    const lab = document.createElement('label');
    lab.className = 'axis';
    lab.htmlFor = id;
    lab.textContent = axis;
    const range = document.createElement('input');
    range.type = 'range';
    range.min = String(soft.min);
    range.max = String(soft.max);
    range.step = '0.1';
    range.dataset.param = `${control.path}.${i}`;
    range.setAttribute('aria-label', `${pair.en} ${axis}`);
    const number = document.createElement('input');
    number.type = 'number';
    number.id = id;
    number.min = String(min);
    number.max = String(max);
    number.step = 'any';
    number.inputMode = 'decimal';
    number.dataset.param = `${control.path}.${i}`;
    line.append(lab, range, number);
    fs.append(line);
    return { range, number };
  });
  control.row.append(fs);
  let current = [0, 0, 0];
  const send = () => this.edited(control, current.slice());
  control.set = (value) => {
    if (!Array.isArray(value)) return;
    current = value.slice(0, 3).map(Number);
    parts.forEach(({ range, number }, i) => {
      range.value = String(current[i]);
      if (!(control.typing && document.activeElement === number)) number.value = formatNumber(current[i], 2);
    });
  };
  parts.forEach(({ range, number }, i) => {
    range.addEventListener('input', () => {
      current[i] = Number(range.value);
      number.value = formatNumber(current[i], 2);
      send();
    });
    number.addEventListener('focus', () => { control.typing = true; });
    number.addEventListener('blur', () => { control.typing = false; });
    number.addEventListener('input', () => {
      const v = number.valueAsNumber;
      if (!(Number.isFinite(v) && v >= min && v <= max)) {
        number.setAttribute('aria-invalid', 'true');
        return;
      }
      number.removeAttribute('aria-invalid');
      current[i] = v;
      range.value = String(v);
      send();
    });
  });
}

function makeToggle(control, pair, descId) {
  const id = nextId('in');
  const input = document.createElement('input');
  input.type = 'checkbox';
  input.id = id;
  input.setAttribute('role', 'switch');
  input.dataset.param = control.path;
  if (descId) input.setAttribute('aria-describedby', descId);
  const label = labelFor(this, pair, id);
  const line = document.createElement('div');
  line.className = 'toggle-line';
  line.append(input, label);
  control.row.append(line);
  control.set = (value) => {
    if (typeof value === 'boolean') input.checked = value;
  };
  input.addEventListener('change', () => this.edited(control, input.checked));
}

function makeSelect(control, pair, descId) {
  const s = control.schema;
  const id = nextId('in');
  const select = document.createElement('select');
  select.id = id;
  select.dataset.param = control.path;
  if (descId) select.setAttribute('aria-describedby', descId);
  const values = Array.isArray(s.enum) ? s.enum : [];
  for (const value of values) {
    const option = document.createElement('option');
    option.value = JSON.stringify(value);
    option.textContent = enumTitle(value, this.lang);
    this.enumOptions.push({ option, value });
    select.append(option);
  }
  control.row.append(labelFor(this, pair, id), select);
  control.set = (value) => {
    const v = JSON.stringify(value);
    if (![...select.options].some((o) => o.value === v)) {
      // A value the schema did not list (e.g. a texture added since): show it anyway.
      const option = document.createElement('option');
      option.value = v;
      option.textContent = String(value);
      select.append(option);
    }
    select.value = v;
  };
  select.addEventListener('change', () => this.edited(control, JSON.parse(select.value)));
}

function makeReadonly(control, pair) {
  const out = document.createElement('output');
  out.dataset.param = control.path;
  control.row.append(labelFor(this, pair, ''), out);
  control.set = (value) => { out.textContent = JSON.stringify(value); };
}
