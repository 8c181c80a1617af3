// The scenario editor of both forms: the most used inputs as fields, the whole scenario as
// JSON beside them (the two kept in step), a sketch to scale, and the server's 422 errors
// shown at the field their JSON pointer names, and all of them listed beside the JSON.

import { quietCheck } from './api.js';
import { scenarioSketch } from './scenario_view.js';
import { el, fmt, getPointer, setPointer } from './util.js';

/** [pointer in the scenario, label, kind]; kind 'nullable' accepts 'none' for null. */
const FIELDS = [
  ['/name', 'name', 'text'],
  ['/slope_deg', 'slope ζ (°)', 'number'],
  ['/inflow/froude', 'inflow Froude number Fr', 'number'],
  ['/domain/length_m', 'plane length L (m)', 'number'],
  ['/domain/width_m', 'plane width W (m)', 'number'],
  ['/domain/cells_x', 'cells along x', 'number'],
  ['/domain/cells_y', 'cells along y', 'number'],
  ['/schedule/end_time_s', 'simulated time (s)', 'number'],
  ['/schedule/snapshot_interval_s', 'snapshot interval (s)', 'number'],
  ['/schedule/drain_start_s', 'drainage starts (s; none: never)', 'nullable'],
  ['/numerics/max_time_step_s', 'time-step cap (s; none: CFL only)', 'nullable'],
  ['/obstacles/0/front_x_m', 'obstacle 1: upstream face x (m)', 'number', 'rectangle'],
  ['/obstacles/0/length_m', 'obstacle 1: length (m)', 'number', 'rectangle'],
  ['/obstacles/0/width_m', 'obstacle 1: width (m)', 'number', 'rectangle'],
];

let defaultsPromise = null;
/** The server's defaults (the normalised empty scenario), for the fields' placeholders. */
function defaults() {
  if (!defaultsPromise) defaultsPromise = quietCheck('/scenarios/validate', { inputs: {} }).then((r) => r.body.scenario).catch(() => ({}));
  return defaultsPromise;
}

function parseValue(kind, text) {
  const t = text.trim();
  if (t === '') return undefined;
  if (kind === 'text') return text;
  if (kind === 'nullable' && /^(none|null)$/i.test(t)) return null;
  const n = Number(t);
  return Number.isFinite(n) ? n : t;
}

export class ScenarioEditor {
  /** prefix: where the scenario sits in the request body ('/inputs' or '/base'). */
  constructor({ prefix, scenario }) {
    this.prefix = prefix;
    this.inputs = new Map();
    this.errorsBox = el('ul', { class: 'error-list', id: `${prefix.slice(1)}-errors` });
    this.jsonNote = el('div', { class: 'field-error' });
    this.textarea = el('textarea', { class: 'json', spellcheck: 'false', 'aria-label': 'scenario JSON', 'data-pointer': '' });
    this.textarea.addEventListener('input', () => this.fromJSON());
    this.sketchBox = el('div');
    const grid = el('div', { class: 'form-grid' });
    for (const [pointer, label, kind, only] of FIELDS) {
      const input = el('input', { type: 'text', inputmode: kind === 'text' ? 'text' : 'decimal', 'data-pointer': pointer, name: pointer });
      input.addEventListener('input', () => this.fromField(pointer, kind, input));
      const error = el('div', { class: 'field-error' });
      const wrap = el('label', {}, label, input, error);
      this.inputs.set(pointer, { input, error, wrap, kind, only });
      grid.append(wrap);
    }
    this.element = el('div', { class: 'grid-2' },
      el('div', {}, el('h3', { text: 'Main inputs' }), grid, el('h3', { text: 'Sketch (to scale)' }), this.sketchBox),
      el('div', {}, el('h3', {}, 'Scenario JSON ', el('span', { class: 'muted small', text: `(the whole scenario, sent as ${prefix.slice(1)}; every member is optional)` })),
        this.textarea, this.jsonNote, this.errorsBox));
    this.set(scenario || {});
    defaults().then((d) => {
      for (const [pointer, f] of this.inputs) {
        const v = getPointer(d, pointer);
        if (v !== undefined && f.kind !== 'text') f.input.placeholder = `default ${v === null ? 'none' : fmt(v)}`;
      }
    });
  }

  set(scenario) {
    this.textarea.value = JSON.stringify(scenario, null, 2);
    this.fromJSON();
  }

  /** The scenario, or throws when the JSON does not parse. */
  value() {
    return JSON.parse(this.textarea.value);
  }

  fromJSON() {
    let s;
    try {
      s = this.value();
      this.jsonNote.textContent = '';
      this.textarea.classList.remove('invalid');
    } catch (e) {
      this.jsonNote.textContent = `The JSON does not parse: ${e.message}`;
      this.textarea.classList.add('invalid');
      return;
    }
    for (const [pointer, f] of this.inputs) {
      const v = getPointer(s, pointer);
      if (document.activeElement !== f.input) f.input.value = v === undefined ? '' : v === null ? 'none' : String(v);
      f.wrap.hidden = Boolean(f.only) && getPointer(s, '/obstacles/0/type') !== f.only;
    }
    this.sketchBox.replaceChildren(scenarioSketch(s));
  }

  fromField(pointer, kind, input) {
    let s;
    try { s = this.value(); } catch {
      this.jsonNote.textContent = 'Fix the JSON first: the fields edit it.';
      return;
    }
    if (s === null || typeof s !== 'object' || Array.isArray(s)) s = {};
    setPointer(s, pointer, parseValue(kind, input.value));
    this.textarea.value = JSON.stringify(s, null, 2);
    this.sketchBox.replaceChildren(scenarioSketch(s));
  }

  clearErrors() {
    for (const f of this.inputs.values()) {
      f.input.classList.remove('invalid');
      f.error.textContent = '';
    }
    this.textarea.classList.remove('invalid');
    this.errorsBox.replaceChildren();
  }

  /**
   * Marks the fields named by `errors` ({pointer, reason}, pointers into the request body)
   * that point into this scenario and lists all of them beside the JSON. Returns how many
   * found a field.
   */
  showErrors(errors, { listAll = true } = {}) {
    let placed = 0;
    for (const { pointer, reason } of errors) {
      if (pointer === this.prefix || pointer.startsWith(`${this.prefix}/`)) {
        const rel = pointer.slice(this.prefix.length);
        const f = this.inputs.get(rel) || [...this.inputs.entries()].find(([p, g]) => !g.wrap.hidden && p.startsWith(`${rel}/`))?.[1];
        if (f && !f.wrap.hidden) {
          f.input.classList.add('invalid');
          f.error.textContent = f.error.textContent ? `${f.error.textContent}; ${reason}` : reason;
          placed += 1;
        } else {
          this.textarea.classList.add('invalid');
        }
      }
    }
    if (listAll) this.listErrors(errors);
    return placed;
  }

  listErrors(errors) {
    this.errorsBox.replaceChildren(...errors.map(({ pointer, reason }) => el('li', { 'data-pointer': pointer }, el('code', { text: pointer || '/' }), `: ${reason}`)));
  }
}

/** The 200 answer of a dry run in a few lines. */
export function validationSummary(report) {
  const inflow = report.inflow || {};
  const theory = report.theory || {};
  const cost = report.cost || {};
  const lines = [
    `Inflow: h0 = ${fmt(inflow.thickness_m * 1000)} mm, u0 = ${fmt(inflow.velocity_m_s)} m/s, Fr = ${fmt(inflow.froude)}.`,
    `Theory (steady): dead-zone length ${fmt(theory.dead_zone_length_m)} m, vacuum length ${fmt(theory.vacuum_length_m)} m, stagnation thickness ${fmt(theory.stagnation_thickness_m * 1000)} mm.`,
  ];
  const res = report.resolution || {};
  if (Number.isFinite(res.dead_zone_cells)) {
    const needed = res.dead_zone_cells_for_5_percent;
    const advice = Number.isFinite(needed)
      ? (res.dead_zone_cells >= needed ? `at least the ${fmt(needed)} that kept the paper's cases within 5 % with this flux` : `fewer than the ${fmt(needed)} that kept the paper's cases within 5 % with this flux: expect it short`)
      : 'no count kept the paper\'s cases within 5 % with this flux on the grids measured (docs/scenario.md, "Is the grid fine enough?")';
    lines.push(`Resolution: the dead zone spans ${fmt(res.dead_zone_cells)} cells, ${advice}.`);
  }
  if (cost.cells !== undefined) {
    lines.push(`Cost: ${fmt(cost.cells)} cells × ${fmt(cost.estimated_steps)} steps ≈ ${fmt(cost.estimated_seconds)} s on this server (${cost.solver_threads} solver thread${cost.solver_threads === 1 ? '' : 's'}).`);
  }
  return lines;
}
