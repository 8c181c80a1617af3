// What a job found: the diagnostics time series as small plots (with the paper's
// predictions dashed), the results beside theory (simulated, theory, ratio) and every
// result group as a table. Cells carry the API's raw number in data-value.

import { linePlot, plotCard } from './plots.js';
import { el, fmt, keyAndUnit } from './util.js';

/** Time-series plots: the samples' keys, display unit and scale, and the theory key. */
const SERIES = [
  { title: 'Dead-zone length', unit: 'm', keys: ['dead_zone_length_m'], theory: 'dead_zone_length_m' },
  { title: 'Vacuum length', unit: 'm', keys: ['vacuum_length_m'], theory: 'vacuum_length_m' },
  { title: 'Stagnation thickness (upstream face)', unit: 'mm', scale: 1000, keys: ['stagnation_thickness_m'], theory: 'stagnation_thickness_m' },
  { title: 'Maximum thickness', unit: 'mm', scale: 1000, keys: ['max_thickness_m'] },
  { title: 'Bow-shock stand-off', unit: 'm', keys: ['bow_shock_standoff_m'] },
  { title: 'Volumes (inflow, outflow: cumulative)', unit: 'cm³', scale: 1e6, keys: ['in_domain_m3', 'static_volume_m3', 'inflow_m3', 'outflow_m3'], labels: ['in domain', 'at rest', 'inflow', 'outflow'] },
];

/** The grid of time-series plots for `samples`; theory and drainage start when known. */
export function timeSeriesPlots(samples, theory, drainStart) {
  const grid = el('div', { class: 'plots', id: 'timeseries-plots' });
  for (const s of SERIES) {
    if (!s.keys.some((k) => samples.some((p) => k in p))) continue;
    const scale = s.scale || 1;
    const series = s.keys.map((k, i) => ({
      label: s.labels ? s.labels[i] : 'simulated',
      points: samples.map((p) => [p.time_s, p[k] === null || p[k] === undefined ? null : p[k] * scale]),
    }));
    const refs = s.theory && theory && Number.isFinite(theory[s.theory]) ? [{ y: theory[s.theory] * scale, label: 'theory (steady)' }] : [];
    const vlines = Number.isFinite(drainStart) ? [{ x: drainStart, label: `inflow drainage starts at ${drainStart} s` }] : [];
    const plot = linePlot({
      title: s.title, xLabel: 'time t (s)', yLabel: `${s.title.split(' (')[0].toLowerCase()} (${s.unit})`,
      series, refs, vlines, empty: samples.length ? 'not formed (null) yet' : 'no samples yet',
    });
    plot.dataset.series = s.keys.join(',');
    grid.append(plotCard(plot));
  }
  return grid;
}

/** Steady quantities the paper predicts: [label, key, display unit, scale]. */
export const COMPARED = [
  ['dead-zone length', 'dead_zone_length_m', 'm', 1],
  ['vacuum length', 'vacuum_length_m', 'm', 1],
  ['stagnation thickness', 'stagnation_thickness_m', 'mm', 1000],
];

function numCell(value, scale, cls) {
  const shown = value === null || value === undefined ? null : value * scale;
  return el('td', { class: `num ${cls}`, 'data-value': value === null || value === undefined ? 'null' : String(value), text: fmt(shown) });
}

/** Simulated (steady state, before drainage) beside the paper's theory, with the ratio. */
export function theoryTable(result) {
  const steady = result.steady || {};
  const theory = result.theory || {};
  const rows = COMPARED.map(([label, key, unit, scale]) => {
    const sim = steady[key];
    const th = theory[key];
    const ratio = Number.isFinite(sim) && Number.isFinite(th) && th !== 0 ? sim / th : null;
    const ratioCell = el('td', { class: 'num ratio', 'data-value': ratio === null ? 'null' : String(ratio), text: ratio === null ? '—' : ratio.toFixed(3) });
    if (ratio !== null) ratioCell.classList.add(Math.abs(ratio - 1) <= 0.1 ? 'close' : 'far');
    return el('tr', { 'data-key': key }, el('td', { text: label }), el('td', { text: unit }),
      numCell(sim, scale, 'sim'), numCell(th, scale, 'theory'), ratioCell);
  });
  return el('table', { class: 'data', id: 'theory-table' },
    el('thead', {}, el('tr', {}, ['quantity', 'unit', 'simulated', 'theory', 'simulated / theory'].map((h, k) => el('th', { class: k > 1 ? 'num' : '', text: h })))),
    el('caption', { class: 'muted small', text: 'Simulated: the steady state just before drainage (result.steady); theory: Tregaskis et al. (2022) for this scenario. — where the quantity did not form or does not apply.' }),
    el('tbody', {}, rows));
}

const GROUPS = [
  ['inflow', 'Inflow'],
  ['steady', 'Steady state (before drainage)'],
  ['deposit', 'Deposit'],
  ['theory', 'Theory (the paper)'],
  ['resolution', 'Resolution (cells along the theory\'s lengths)'],
  ['mass_balance', 'Mass balance'],
  ['run', 'Run'],
];

/** Every result group as a key–value table in the API's SI units (its scalar members: the
 * per-obstacle lists repeat the first obstacle's top-level values), then the loads. */
export function resultGroups(result) {
  const wrap = el('div', { class: 'plots', id: 'result-groups' });
  for (const [group, title] of GROUPS) {
    const values = result[group];
    if (!values || typeof values !== 'object') continue;
    const scalars = Object.entries(values).filter(([, value]) => value === null || typeof value !== 'object');
    const rows = scalars.map(([key, value]) => {
      const [name, unit] = keyAndUnit(key);
      return el('tr', { 'data-key': key }, el('td', { text: name }),
        el('td', { class: 'num', 'data-value': value === null ? 'null' : String(value), text: typeof value === 'boolean' ? String(value) : fmt(value) }),
        el('td', { class: 'muted', text: unit }));
    });
    wrap.append(el('div', { class: 'plot-card', 'data-group': group }, el('h3', { text: title }), el('table', { class: 'kv' }, el('tbody', {}, rows))));
  }
  if (Array.isArray(result.loads) && result.loads.length) wrap.append(loadsCard(result.loads));
  if (result.convergence && result.convergence.metrics) wrap.append(convergenceCard(result.convergence));
  return wrap;
}

/** The loads group: one row per obstacle (N, m, s). */
function loadsCard(loads) {
  const columns = [['force_x_n', 'F_x steady (N)'], ['peak_force_x_n', 'peak F_x (N)'], ['peak_force_time_s', 'at (s)'],
    ['deposit_force_x_n', 'deposit F_x (N)'], ['max_run_up_m', 'max run-up (m)']];
  const head = el('tr', {}, el('th', { text: 'obstacle' }), ...columns.map(([, label]) => el('th', { text: label })));
  const rows = loads.map((l) => el('tr', { 'data-obstacle': String(l.index) }, el('td', { text: String(l.index) }),
    ...columns.map(([key]) => el('td', { class: 'num', 'data-value': l[key] === null ? 'null' : String(l[key]), text: fmt(l[key]) }))));
  return el('div', { class: 'plot-card', id: 'loads-card' }, el('h3', { text: 'Loads on the obstacles' }),
    el('table', { class: 'kv' }, el('thead', {}, head), el('tbody', {}, rows)));
}

/** The loads and run-up whose grid uncertainty the convergence group gives per obstacle. */
const OBSTACLE_CONVERGENCE = [['force_x_n', 'F_x steady', 'N'], ['force_magnitude_n', '|F| steady', 'N'],
  ['peak_force_x_n', 'peak F_x', 'N'], ['max_run_up_m', 'max run-up', 'm']];

/** The convergence group (numerics.convergence_levels 2 or 3): per quantity (the four
 * metrics, then each obstacle's loads and run-up) its value on each grid (finest first), the
 * observed order, the Richardson-extrapolated value and the GCI. */
function convergenceCard(conv) {
  const levels = conv.levels || [];
  const head = el('tr', {}, el('th', { text: 'quantity' }),
    ...levels.map((l) => el('th', { class: 'num', text: `${l.cells_x} × ${l.cells_y}` })),
    ...['order', 'extrapolated', 'GCI', 'status'].map((h) => el('th', { text: h })));
  const quantities = Object.entries(conv.metrics).map(([key, m]) => {
    const [name, unit] = keyAndUnit(key);
    return [key, `${name} (${unit})`, m];
  });
  for (const o of conv.obstacles || []) {
    for (const [key, name, unit] of OBSTACLE_CONVERGENCE) {
      if (o[key]) quantities.push([`loads.${o.index}.${key}`, `obstacle ${o.index}: ${name} (${unit})`, o[key]]);
    }
  }
  const rows = quantities.map(([key, label, m]) => {
    const gci = Number.isFinite(m.gci_fine) ? `${(100 * m.gci_fine).toFixed(1)} %` : '—';
    return el('tr', { 'data-key': key, title: m.reason || '' }, el('td', { text: label }),
      ...m.values.map((v) => el('td', { class: 'num', text: fmt(v) })),
      el('td', { class: 'num', text: fmt(m.order) }), el('td', { class: 'num', text: fmt(m.extrapolated) }),
      el('td', { class: 'num', 'data-value': m.gci_fine === null ? 'null' : String(m.gci_fine), text: gci }),
      el('td', { class: 'muted', text: m.status }));
  });
  return el('div', { class: 'plot-card wide', id: 'convergence-card' },
    el('h3', { text: 'Grid convergence (finest grid first; GCI: Roache, safety factor ' + (Object.values(conv.metrics)[0] || {}).safety_factor + ')' }),
    el('table', { class: 'kv' }, el('thead', {}, head), el('tbody', {}, rows)));
}
