// A scenario at a glance: a summary table in the engineer's terms and a to-scale sketch of
// the plane with its obstacles (used by the job page and the submission forms).

import { el, svg, fmt, niceTicks, tickLabel } from './util.js';

const mm = (m) => `${fmt(m * 1000)} mm`;

export function describeObstacle(o) {
  if (o.type === 'rectangle') return `block ${mm(o.length_m)} long × ${mm(o.width_m)} wide, upstream face at x = ${fmt(o.front_x_m)} m, centre y = ${fmt(o.center_y_m)} m`;
  if (o.type === 'circle') return `cylinder r = ${mm(o.radius_m)} at (${fmt(o.center_x_m)}, ${fmt(o.center_y_m)}) m`;
  if (o.type === 'polygon') return `polygon of ${o.vertices_m.length} vertices`;
  return o.type;
}

function material(m) {
  if (!m) return '—';
  if (m.preset) return m.preset.replace(/_/g, ' ');
  return `custom: ζ1 ${fmt(m.zeta1_deg)}°, ζ2 ${fmt(m.zeta2_deg)}°, ζ3 ${fmt(m.zeta3_deg)}°, d ${mm(m.grain_diameter_m)}`;
}

/** Rows of [label, value] describing a (normalised) scenario. */
export function summaryRows(s) {
  const d = s.domain || {};
  const sch = s.schedule || {};
  const num = s.numerics || {};
  const inflow = s.inflow || {};
  const rows = [
    ['slope ζ', `${fmt(s.slope_deg)}°`],
    ['material', material(s.material)],
    ['inflow', inflow.froude !== undefined ? `Froude number ${fmt(inflow.froude)}` : `thickness h0 = ${mm(inflow.thickness_m)}`],
    ['plane', `${fmt(d.length_m)} m downslope × ${fmt(d.width_m)} m across`],
    ['grid', `${d.cells_x} × ${d.cells_y} cells (${mm(d.length_m / d.cells_x)} × ${mm(d.width_m / d.cells_y)})`],
  ];
  (s.obstacles || []).forEach((o, k) => rows.push([`obstacle ${k + 1}`, describeObstacle(o)]));
  if (!(s.obstacles || []).length) rows.push(['obstacles', 'none']);
  rows.push(['simulated time', `${fmt(sch.end_time_s)} s${sch.stop_when_static ? ' (or until all is at rest after drainage)' : ''}`]);
  rows.push(['inflow drainage', sch.drain_start_s === null || sch.drain_start_s === undefined ? 'none (inflow kept on)' : `from ${fmt(sch.drain_start_s)} s over ${fmt(sch.drain_duration_s)} s`]);
  rows.push(['snapshots', `every ${fmt(sch.snapshot_interval_s)} s`]);
  rows.push(['initial state', (s.initial && s.initial.type || '—').replace(/_/g, ' ')]);
  rows.push(['time step', num.max_time_step_s === null ? `CFL ${fmt(num.cfl)}, no cap` : `CFL ${fmt(num.cfl)}, capped at ${fmt(num.max_time_step_s)} s`]);
  const fluxNames = { kurganov_tadmor: 'Kurganov–Tadmor (the paper’s)', central_upwind: 'central-upwind', central_upwind_contact: 'central-upwind, contact-preserving' };
  if (num.flux) rows.push(['face flux', fluxNames[num.flux] || num.flux]);
  // The canonical scenario leaves `refinement` out when it is "none".
  const refined = num.refinement && num.refinement !== 'none' && num.refinement.mode !== 'none';
  rows.push(['grid', refined ? 'refined by 2 round the obstacles' : 'uniform']);
  return rows;
}

export function summaryTable(s) {
  return el('table', { class: 'kv', id: 'scenario-summary' },
    el('tbody', {}, summaryRows(s).map(([k, v]) => el('tr', {}, el('td', { text: k }), el('td', { text: v })))));
}

/** The plane to scale (x downslope to the right, y up), with the obstacles. */
export function scenarioSketch(s, width = 420) {
  const d = s.domain || {};
  const L = Number(d.length_m) || 1;
  const W = Number(d.width_m) || 0.3;
  const m = { left: 40, right: 10, top: 10, bottom: 30 };
  const w = width - m.left - m.right;
  const h = Math.max(30, Math.min(260, (w * W) / L));
  const X = (x) => m.left + (x / L) * w;
  const Y = (y) => m.top + h / 2 - (y / W) * h;
  const root = svg('svg', { class: 'sketch', viewBox: `0 0 ${width} ${h + m.top + m.bottom}`, role: 'img', 'aria-label': 'sketch of the plane and obstacles' });
  root.append(svg('rect', { x: m.left, y: m.top, width: w, height: h, class: 'plane' }));
  for (const o of s.obstacles || []) {
    if (o.type === 'rectangle') root.append(svg('rect', { class: 'obstacle', x: X(o.front_x_m), y: Y(o.center_y_m + o.width_m / 2), width: Math.max(1, (o.length_m / L) * w), height: Math.max(1, (o.width_m / W) * h) }));
    else if (o.type === 'circle') root.append(svg('ellipse', { class: 'obstacle', cx: X(o.center_x_m), cy: Y(o.center_y_m), rx: (o.radius_m / L) * w, ry: (o.radius_m / W) * h }));
    else if (o.type === 'polygon' && Array.isArray(o.vertices_m)) root.append(svg('polygon', { class: 'obstacle', points: o.vertices_m.map(([x, y]) => `${X(x)},${Y(y)}`).join(' ') }));
  }
  const xt = niceTicks(0, L, 6);
  for (const t of xt) root.append(svg('text', { x: X(t), y: m.top + h + 12, 'text-anchor': 'middle', text: tickLabel(t, xt) }));
  root.append(svg('text', { x: m.left + w / 2, y: m.top + h + 25, 'text-anchor': 'middle', text: 'x (m) →  inflow at x = 0, downslope to the right' }));
  const yt = niceTicks(-W / 2, W / 2, 3);
  for (const t of yt) root.append(svg('text', { x: m.left - 4, y: Y(t) + 3, 'text-anchor': 'end', text: tickLabel(t, yt) }));
  root.append(svg('text', { x: 8, y: m.top + h / 2, 'text-anchor': 'middle', transform: `rotate(-90 8 ${m.top + h / 2})`, text: 'y (m)' }));
  return root;
}
