// The study form's search fields: the one-parameter search of the studies API (POST /studies
// with `search: {pointer, range, target, tolerance}`): the smallest value of a numeric
// member in [lo, hi] whose member job meets a target on a metric of the results table, by
// bisection until the bracket is no wider than the tolerance. 422 errors under /search are
// shown at their field.

import { el } from './util.js';

/** The results table's metric columns a search is most often asked about. */
const METRICS = [
  'vacuum_length_m', 'dead_zone_length_m', 'stagnation_thickness_m', 'max_thickness_m', 'force_x_n',
  'peak_force_x_n', 'max_run_up_m', 'deposit_pile_length_m', 'deposit_vacuum_length_m',
];

export class SearchFields {
  constructor() {
    const input = (attrs) => el('input', { type: 'text', ...attrs });
    const number = (attrs) => el('input', { type: 'number', step: 'any', class: 'range-input', ...attrs });
    this.pointer = input({ list: 'vary-pointers', value: '/obstacles/0/width_m', size: 22, id: 'search-pointer', 'aria-label': 'searched parameter (JSON pointer)' });
    this.lo = number({ value: 0.04, id: 'search-lo', 'aria-label': 'range from' });
    this.hi = number({ value: 0.12, id: 'search-hi', 'aria-label': 'range to' });
    this.metric = input({ list: 'search-metrics', value: 'vacuum_length_m', size: 22, id: 'search-metric', 'aria-label': 'metric' });
    this.sense = el('select', { id: 'search-sense', 'aria-label': 'target direction' },
      el('option', { value: 'at_least', text: 'at least' }), el('option', { value: 'at_most', text: 'at most' }));
    this.target = number({ value: 0.15, id: 'search-target', 'aria-label': 'target value' });
    this.tolerance = number({ value: 0.01, id: 'search-tolerance', 'aria-label': 'tolerance' });
    this.errors = el('div', { class: 'field-error', id: 'search-errors' });
    const fields = [this.pointer, this.lo, this.hi, this.metric, this.sense, this.target, this.tolerance];
    this.fields = fields;
    this.element = el('div', { id: 'search-fields' },
      el('p', { class: 'muted small', text: 'The smallest value of one numeric member in [from, to] whose member meets the target (the metric assumed monotone in it), by bisection until the bracket is no wider than the tolerance; each evaluation is a member job.' }),
      el('div', { class: 'controls' },
        el('label', {}, 'Parameter ', this.pointer),
        el('label', {}, 'from ', this.lo), el('label', {}, 'to ', this.hi)),
      el('div', { class: 'controls' },
        el('label', {}, 'Target ', this.metric), this.sense, this.target,
        el('label', {}, 'tolerance ', this.tolerance)),
      el('datalist', { id: 'search-metrics' }, METRICS.map((m) => el('option', { value: m }))),
      this.errors);
    this.byPointer = {
      '/search/pointer': this.pointer,
      '/search/range': this.lo,
      '/search/range/0': this.lo,
      '/search/range/1': this.hi,
      '/search/target': this.target,
      '/search/target/metric': this.metric,
      '/search/target/at_least': this.target,
      '/search/target/at_most': this.target,
      '/search/tolerance': this.tolerance,
    };
  }

  /** The request's `search` member. */
  value() {
    return {
      pointer: this.pointer.value.trim(),
      range: [Number(this.lo.value), Number(this.hi.value)],
      target: { metric: this.metric.value.trim(), [this.sense.value]: Number(this.target.value) },
      tolerance: Number(this.tolerance.value),
    };
  }

  /** Rough number of member jobs: the two ends and the bisection steps. */
  membersText() {
    const { range: [lo, hi], tolerance } = this.value();
    if (!(hi > lo) || !(tolerance > 0)) return 'the range needs from < to and a tolerance > 0';
    return `at most ${2 + Math.max(0, Math.ceil(Math.log2((hi - lo) / tolerance)))} members (solved one after another)`;
  }

  clear() {
    for (const f of this.fields) f.classList.remove('invalid');
    this.errors.textContent = '';
  }

  /** Marks the fields of 422 errors under /search; returns whether any was one of them. */
  place(errors) {
    const mine = errors.filter((e) => e.pointer === '/search' || e.pointer.startsWith('/search/'));
    for (const { pointer } of mine) {
      const field = this.byPointer[pointer] || (pointer.startsWith('/search/target') ? this.target : null);
      if (field) field.classList.add('invalid');
    }
    this.errors.textContent = mine.map((e) => `${e.pointer}: ${e.reason}`).join('; ');
    return mine.length > 0;
  }
}
