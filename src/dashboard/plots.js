// Small SVG line plots for the diagnostics time series: axes with units, the paper's
// prediction as a dashed line, the drainage start as a vertical marker, gaps where a
// quantity is undefined (null), and a tooltip on every sample.

import { svg, el, fmt, niceTicks, tickLabel } from './util.js';

export const SERIES_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e'];

/**
 * spec: {title, xLabel, yLabel, series: [{label, colour, points: [[x, y|null], …]}],
 * refs: [{y, label}], vlines: [{x, label}], empty: 'text when nothing is defined'}
 */
export function linePlot(spec, width = 340, height = 210) {
  const m = { left: 58, right: 12, top: 38, bottom: 40 };
  const w = width - m.left - m.right;
  const h = height - m.top - m.bottom;
  const root = svg('svg', { class: 'ts-plot', viewBox: `0 0 ${width} ${height}`, width, height, role: 'img', 'aria-label': spec.title });
  root.append(svg('text', { x: m.left, y: 14, class: 'plot-title', text: spec.title }));

  const finite = (v) => v !== null && v !== undefined && Number.isFinite(v);
  const xs = spec.series.flatMap((s) => s.points.map((p) => p[0])).filter(finite);
  const ys = spec.series.flatMap((s) => s.points.map((p) => p[1])).filter(finite);
  const refs = (spec.refs || []).filter((r) => finite(r.y));
  const allY = ys.concat(refs.map((r) => r.y));
  let [x0, x1] = xs.length ? [Math.min(...xs), Math.max(...xs)] : [0, 1];
  if (x1 <= x0) x1 = x0 + 1;
  let y0 = allY.length ? Math.min(0, ...allY) : 0;
  let y1 = allY.length ? Math.max(...allY) : 1;
  if (y1 <= y0) y1 = y0 + (Math.abs(y0) || 1);
  y1 += (y1 - y0) * 0.06;
  const X = (x) => m.left + ((x - x0) / (x1 - x0)) * w;
  const Y = (y) => m.top + h - ((y - y0) / (y1 - y0)) * h;

  const axes = svg('g', { class: 'axes' });
  const yt = niceTicks(y0, y1, 4);
  for (const t of yt) {
    axes.append(svg('line', { x1: m.left, x2: m.left + w, y1: Y(t), y2: Y(t), class: 'grid' }));
    axes.append(svg('text', { x: m.left - 5, y: Y(t) + 3.5, 'text-anchor': 'end', text: tickLabel(t, yt) }));
  }
  const xt = niceTicks(x0, x1, 5);
  for (const t of xt) {
    axes.append(svg('line', { x1: X(t), x2: X(t), y1: m.top + h, y2: m.top + h + 4, class: 'tick' }));
    axes.append(svg('text', { x: X(t), y: m.top + h + 15, 'text-anchor': 'middle', text: tickLabel(t, xt) }));
  }
  axes.append(svg('rect', { x: m.left, y: m.top, width: w, height: h, class: 'frame' }));
  axes.append(svg('text', { x: m.left + w / 2, y: height - 6, 'text-anchor': 'middle', class: 'axis-label', text: spec.xLabel }));
  axes.append(svg('text', { x: 12, y: m.top + h / 2, 'text-anchor': 'middle', class: 'axis-label', transform: `rotate(-90 12 ${m.top + h / 2})`, text: spec.yLabel }));
  root.append(axes);

  for (const v of spec.vlines || []) {
    if (!finite(v.x) || v.x < x0 || v.x > x1) continue;
    root.append(svg('line', { x1: X(v.x), x2: X(v.x), y1: m.top, y2: m.top + h, class: 'vline' }, svg('title', { text: v.label })));
  }
  for (const r of refs) {
    root.append(svg('line', { x1: m.left, x2: m.left + w, y1: Y(r.y), y2: Y(r.y), class: 'ref' }, svg('title', { text: `${r.label}: ${fmt(r.y)}` })));
  }
  spec.series.forEach((s, k) => {
    const colour = s.colour || SERIES_COLOURS[k % SERIES_COLOURS.length];
    let d = '';
    let pen = false;
    for (const [x, y] of s.points) {
      if (!finite(x) || !finite(y)) { pen = false; continue; }
      d += `${pen ? 'L' : 'M'}${X(x).toFixed(1)},${Y(y).toFixed(1)}`;
      pen = true;
    }
    if (d) root.append(svg('path', { d, class: 'series', stroke: colour }));
    if (s.points.length <= 240) {
      for (const [x, y] of s.points) {
        if (!finite(x) || !finite(y)) continue;
        root.append(svg('circle', { cx: X(x), cy: Y(y), r: 2.2, fill: colour, class: 'dot' },
          svg('title', { text: `${s.label}: ${fmt(y)} at ${fmt(x)} s` })));
      }
    }
  });
  if (!ys.length) {
    root.append(svg('text', { x: m.left + w / 2, y: m.top + h / 2, 'text-anchor': 'middle', class: 'empty', text: spec.empty || 'no samples yet' }));
  }

  // Legend on the line under the title.
  let lx = m.left;
  const legend = spec.series.map((s, k) => [s.colour || SERIES_COLOURS[k % SERIES_COLOURS.length], s.label, 'series'])
    .concat(refs.map((r) => ['#555', r.label, 'ref']));
  if (legend.length > 1 || refs.length) {
    for (const [colour, label, kind] of legend) {
      root.append(svg('line', { x1: lx, x2: lx + 14, y1: 27, y2: 27, class: kind === 'ref' ? 'ref' : 'series', stroke: colour }));
      const text = svg('text', { x: lx + 18, y: 30.5, class: 'legend', text: label });
      root.append(text);
      lx += 24 + label.length * 5.6;
    }
  }
  return root;
}

/** A labelled wrapper for a plot in a grid of small multiples. */
export function plotCard(plot, caption) {
  return el('figure', { class: 'plot-card' }, plot, caption ? el('figcaption', { text: caption }) : null);
}
