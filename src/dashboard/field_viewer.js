// Fields on a <canvas>: the colour-mapped grid with axes in metres, the colour bar with
// units, obstacle outlines, grain-free cells in their own colour, and a readout of x, y and
// the value under the pointer. FieldPanel draws one field; the job page's FieldViewer
// (field_controls.js) and the study comparison (compare.js) feed it.

import { lut, lutIndex, drawColourBar, GRAIN_FREE_COLOUR, OBSTACLE_FILL } from './colormap.js';
import { el, fmt, niceTicks, tickLabel } from './util.js';

/** What each viewable field is, in display units. */
export const FIELD_INFO = {
  h: { name: 'thickness h', unit: 'mm', map: 'viridis', needs: ['h'] },
  u: { name: 'downslope velocity u', unit: 'm/s', map: 'diverging', needs: ['h', 'u'] },
  v: { name: 'cross-slope velocity v', unit: 'm/s', map: 'diverging', needs: ['h', 'v'] },
  speed: { name: 'speed √(u² + v²)', unit: 'm/s', map: 'viridis', needs: ['h', 'u', 'v'] },
  static: { name: 'material at rest (static)', unit: '', map: 'static', needs: ['h', 'static'] },
};

export function colourBarLabel(kind) {
  const info = FIELD_INFO[kind];
  return info.unit ? `${info.name} (${info.unit})` : info.name;
}

/**
 * Display values of `kind` from raw fields `{h, u, v, static}` (each from api.getField):
 * `{grid, values, free}`; `free[k]` = 1 where h < grainFreeBelow (m).
 */
export function deriveField(kind, raw, grainFreeBelow) {
  const h = raw.h;
  const n = h.data.length;
  const values = new Float32Array(n);
  const free = new Uint8Array(n);
  for (let k = 0; k < n; k += 1) free[k] = h.data[k] < grainFreeBelow ? 1 : 0;
  if (kind === 'h') for (let k = 0; k < n; k += 1) values[k] = h.data[k] * 1000;
  else if (kind === 'speed') for (let k = 0; k < n; k += 1) values[k] = Math.hypot(raw.u.data[k], raw.v.data[k]);
  else values.set(raw[kind].data);
  const { rows, cols, dx, dy, x0, y0 } = h;
  return { grid: { rows, cols, dx, dy, x0, y0 }, values, free };
}

/** Difference a − b of two derived fields on the same grid (null when the grids differ). */
export function differenceField(a, b) {
  if (a.grid.rows !== b.grid.rows || a.grid.cols !== b.grid.cols) return null;
  const n = a.values.length;
  const values = new Float32Array(n);
  const free = new Uint8Array(n);
  for (let k = 0; k < n; k += 1) {
    values[k] = a.values[k] - b.values[k];
    free[k] = a.free[k] && b.free[k] ? 1 : 0;
  }
  return { grid: a.grid, values, free };
}

/** The automatic colour range of a field: [0, max] for magnitudes, ±max for signed ones. */
export function autoRange(map, fields) {
  if (map === 'static') return [0, 1];
  let lo = Infinity;
  let hi = -Infinity;
  for (const f of fields) {
    for (let k = 0; k < f.values.length; k += 1) {
      if (f.free[k]) continue;
      const v = f.values[k];
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (!Number.isFinite(lo)) return map === 'diverging' ? [-1, 1] : [0, 1];
  if (map === 'diverging') {
    const m = Math.max(Math.abs(lo), Math.abs(hi)) || 1e-6;
    return [-m, m];
  }
  return [Math.min(0, lo), hi > Math.min(0, lo) ? hi : Math.min(0, lo) + 1e-6];
}

/** Whether (x, y) lies in an obstacle of the scenario. */
export function inObstacle(obstacles, x, y) {
  return (obstacles || []).some((o) => {
    if (o.type === 'rectangle') return x >= o.front_x_m && x <= o.front_x_m + o.length_m && Math.abs(y - o.center_y_m) <= o.width_m / 2;
    if (o.type === 'circle') return Math.hypot(x - o.center_x_m, y - o.center_y_m) <= o.radius_m;
    if (o.type === 'polygon') {
      let inside = false;
      const v = o.vertices_m;
      for (let i = 0, j = v.length - 1; i < v.length; j = i, i += 1) {
        if ((v[i][1] > y) !== (v[j][1] > y) && x < ((v[j][0] - v[i][0]) * (y - v[i][1])) / (v[j][1] - v[i][1]) + v[i][0]) inside = !inside;
      }
      return inside;
    }
    return false;
  });
}

const M = { left: 66, right: 104, top: 30, bottom: 44 };

/** One field on a canvas with its readout line. */
export class FieldPanel {
  constructor({ maxHeight = 460, minWidth = 300 } = {}) {
    this.maxHeight = maxHeight;
    this.minWidth = minWidth;
    this.canvas = el('canvas', { class: 'field-canvas' });
    this.readout = el('div', { class: 'readout', text: 'Point at the field to read x, y and the value.' });
    this.element = el('figure', { class: 'field-panel' }, this.canvas, this.readout);
    this.spec = null;
    this.canvas.addEventListener('mousemove', (e) => this.onMove(e));
    this.canvas.addEventListener('mouseleave', () => { if (this.spec) this.readout.textContent = this.spec.hint || 'Point at the field to read x, y and the value.'; });
    this.onResize = () => { if (this.spec) requestAnimationFrame(() => this.draw()); };
    window.addEventListener('resize', this.onResize);
  }

  dispose() { window.removeEventListener('resize', this.onResize); }

  /**
   * spec: {field: {grid, values, free}, map, min, max, title, label, unit, quantity,
   * obstacles, grainFreeNote}
   */
  render(spec) {
    this.spec = spec;
    this.draw();
  }

  extent() {
    const g = this.spec.field.grid;
    const xmin = g.x0 - g.dx / 2;
    const ymin = g.y0 - g.dy / 2;
    return { xmin, xmax: xmin + g.cols * g.dx, ymin, ymax: ymin + g.rows * g.dy };
  }

  draw() {
    const { field, map, min, max, title, label, obstacles, grainFreeNote } = this.spec;
    const { grid, values, free } = field;
    const e = this.extent();
    const cssW = Math.max(this.minWidth, this.element.clientWidth || (this.element.parentElement || {}).clientWidth || 640);
    const plotW = cssW - M.left - M.right;
    // Title and legend share the top line unless the panel is too narrow for both.
    const measure = document.createElement('canvas').getContext('2d');
    measure.font = '600 13px system-ui, sans-serif';
    const titleW = measure.measureText(title || '').width;
    measure.font = '11px system-ui, sans-serif';
    const legendW = measure.measureText(`grain-free (${grainFreeNote || 'threshold unknown'})obstacle`).width + 40;
    const twoLines = titleW + legendW + 16 > plotW;
    const m = { ...M, top: twoLines ? 48 : M.top };
    this.m = m;
    const plotH = Math.max(70, Math.min(this.maxHeight, plotW * ((e.ymax - e.ymin) / (e.xmax - e.xmin))));
    const cssH = plotH + m.top + m.bottom;
    const dpr = window.devicePixelRatio || 1;
    const c = this.canvas;
    c.width = Math.round(cssW * dpr);
    c.height = Math.round(cssH * dpr);
    c.style.width = `${cssW}px`;
    c.style.height = `${cssH}px`;
    const ctx = c.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.fillStyle = '#fff';
    ctx.fillRect(0, 0, cssW, cssH);
    this.layout = { plotW, plotH, e };

    // The cells, row 0 (y = −W/2) at the bottom.
    const img = new ImageData(grid.cols, grid.rows);
    const table = lut(map);
    const grey = [1, 3, 5].map((k) => parseInt(GRAIN_FREE_COLOUR.slice(k, k + 2), 16));
    for (let j = 0; j < grid.rows; j += 1) {
      const row = grid.rows - 1 - j;
      for (let i = 0; i < grid.cols; i += 1) {
        const k = j * grid.cols + i;
        const p = 4 * (row * grid.cols + i);
        const v = values[k];
        if (free[k] || !Number.isFinite(v)) img.data.set(grey, p);
        else {
          const t = lutIndex(v, min, max);
          img.data[p] = table[3 * t];
          img.data[p + 1] = table[3 * t + 1];
          img.data[p + 2] = table[3 * t + 2];
        }
        img.data[p + 3] = 255;
      }
    }
    const off = document.createElement('canvas');
    off.width = grid.cols;
    off.height = grid.rows;
    off.getContext('2d').putImageData(img, 0, 0);
    ctx.imageSmoothingEnabled = false;
    ctx.drawImage(off, m.left, m.top, plotW, plotH);

    const X = (x) => m.left + ((x - e.xmin) / (e.xmax - e.xmin)) * plotW;
    const Y = (y) => m.top + plotH - ((y - e.ymin) / (e.ymax - e.ymin)) * plotH;
    ctx.save();
    ctx.beginPath();
    ctx.rect(m.left, m.top, plotW, plotH);
    ctx.clip();
    for (const o of obstacles || []) {
      ctx.beginPath();
      if (o.type === 'rectangle') ctx.rect(X(o.front_x_m), Y(o.center_y_m + o.width_m / 2), X(o.front_x_m + o.length_m) - X(o.front_x_m), Y(o.center_y_m - o.width_m / 2) - Y(o.center_y_m + o.width_m / 2));
      else if (o.type === 'circle') ctx.ellipse(X(o.center_x_m), Y(o.center_y_m), X(o.center_x_m + o.radius_m) - X(o.center_x_m), Y(o.center_y_m - o.radius_m) - Y(o.center_y_m), 0, 0, 2 * Math.PI);
      else if (o.type === 'polygon') o.vertices_m.forEach(([x, y], k) => (k ? ctx.lineTo(X(x), Y(y)) : ctx.moveTo(X(x), Y(y))));
      ctx.closePath();
      ctx.fillStyle = OBSTACLE_FILL;
      ctx.fill();
      ctx.strokeStyle = '#fff';
      ctx.lineWidth = 2.5;
      ctx.stroke();
      ctx.strokeStyle = '#000';
      ctx.lineWidth = 1.2;
      ctx.stroke();
    }
    ctx.restore();

    // Axes in metres.
    ctx.strokeStyle = '#333';
    ctx.lineWidth = 1;
    ctx.strokeRect(m.left + 0.5, m.top + 0.5, plotW, plotH);
    ctx.fillStyle = '#222';
    ctx.font = '11px system-ui, sans-serif';
    const xt = niceTicks(e.xmin, e.xmax, Math.max(3, Math.floor(plotW / 80)));
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const t of xt) {
      ctx.beginPath();
      ctx.moveTo(X(t) + 0.5, m.top + plotH);
      ctx.lineTo(X(t) + 0.5, m.top + plotH + 4);
      ctx.stroke();
      ctx.fillText(tickLabel(t, xt), X(t), m.top + plotH + 6);
    }
    ctx.fillText('x (m), downslope →', m.left + plotW / 2, m.top + plotH + 24);
    const yt = niceTicks(e.ymin, e.ymax, Math.max(2, Math.floor(plotH / 60)));
    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (const t of yt) {
      ctx.beginPath();
      ctx.moveTo(m.left - 4, Y(t) + 0.5);
      ctx.lineTo(m.left, Y(t) + 0.5);
      ctx.stroke();
      ctx.fillText(tickLabel(t, yt), m.left - 6, Y(t));
    }
    ctx.save();
    ctx.translate(16, m.top + plotH / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.fillText('y (m), across the slope', 0, 0);
    ctx.restore();

    // Title and legend above, colour bar to the right.
    ctx.textAlign = 'left';
    ctx.textBaseline = 'alphabetic';
    ctx.font = '600 13px system-ui, sans-serif';
    ctx.fillText(title || '', m.left, twoLines ? 16 : m.top - 10);
    ctx.font = '11px system-ui, sans-serif';
    const items = [[GRAIN_FREE_COLOUR, `grain-free (${grainFreeNote || 'threshold unknown'})`], [OBSTACLE_FILL, 'obstacle']];
    let lx = m.left + plotW;
    ctx.textAlign = 'right';
    for (const [colour, text] of items.reverse()) {
      ctx.fillText(text, lx, m.top - 10);
      lx -= ctx.measureText(text).width + 14;
      ctx.fillStyle = colour;
      ctx.fillRect(lx + 2, m.top - 19, 10, 10);
      ctx.strokeRect(lx + 2.5, m.top - 18.5, 9, 9);
      ctx.fillStyle = '#222';
      lx -= 10;
    }
    drawColourBar(ctx, { x: m.left + plotW + 14, y: m.top, w: 14, h: plotH, map, min, max, label });
  }

  onMove(event) {
    if (!this.spec || !this.layout) return;
    const { plotW, plotH, e } = this.layout;
    const m = this.m || M;
    const px = event.offsetX - m.left;
    const py = event.offsetY - m.top;
    if (px < 0 || py < 0 || px >= plotW || py >= plotH) return;
    const x = e.xmin + (px / plotW) * (e.xmax - e.xmin);
    const y = e.ymax - (py / plotH) * (e.ymax - e.ymin);
    const g = this.spec.field.grid;
    const i = Math.min(g.cols - 1, Math.floor((x - e.xmin) / g.dx));
    const j = Math.min(g.rows - 1, Math.floor((y - e.ymin) / g.dy));
    const k = j * g.cols + i;
    const where = `x = ${x.toFixed(3)} m, y = ${y.toFixed(3).replace('-', '−')} m (cell ${i}, ${j})`;
    let what;
    const value = this.spec.field.values[k];
    if (inObstacle(this.spec.obstacles, x, y)) what = 'inside an obstacle';
    else if (this.spec.field.free[k]) what = `grain-free (${this.spec.grainFreeNote || 'threshold unknown'})`;
    else if (this.spec.map === 'static') what = value >= 0.5 ? 'material at rest' : 'material moving';
    else what = `${this.spec.quantity} = ${fmt(value)} ${this.spec.unit}`;
    this.readout.textContent = `${where}: ${what}`;
  }

  /** The canvas as a PNG blob (what is shown, with axes and colour bar). */
  toBlob() {
    return new Promise((resolve) => this.canvas.toBlob(resolve, 'image/png'));
  }
}
