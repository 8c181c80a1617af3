// Colour maps (viridis for magnitudes, a blue–white–red diverging map for signed velocities
// and differences, two colours for the static flag) as 256-entry look-up tables, and the
// colour bar drawn beside a field.

import { niceTicks, tickLabel } from './util.js';

const ANCHORS = {
  // matplotlib's viridis at 0, 0.1, …, 1.
  viridis: ['#440154', '#482475', '#414487', '#355f8d', '#2a788e', '#21918c', '#22a884', '#44bf70', '#7ad151', '#bddf26', '#fde725'],
  // ColorBrewer RdBu reversed: negative blue, zero white, positive red.
  diverging: ['#053061', '#2166ac', '#4393c3', '#92c5de', '#d1e5f0', '#f7f7f7', '#fddbc7', '#f4a582', '#d6604d', '#b2182b', '#67001f'],
};

/** Cells with no grains, and the obstacles: apart from every map's colours. */
export const GRAIN_FREE_COLOUR = '#b0b0b0';
export const OBSTACLE_FILL = '#3a3a3a';
export const STATIC_COLOURS = ['#9ecae1', '#a6611a']; // moving, at rest

function hex(c) {
  return [1, 3, 5].map((k) => parseInt(c.slice(k, k + 2), 16));
}

const luts = new Map();

/** 256 × RGB of a map. */
export function lut(name) {
  if (luts.has(name)) return luts.get(name);
  const table = new Uint8ClampedArray(256 * 3);
  if (name === 'static') {
    const [a, b] = STATIC_COLOURS.map(hex);
    for (let k = 0; k < 256; k += 1) table.set(k < 128 ? a : b, 3 * k);
  } else {
    const anchors = ANCHORS[name].map(hex);
    const n = anchors.length - 1;
    for (let k = 0; k < 256; k += 1) {
      const t = (k / 255) * n;
      const i = Math.min(n - 1, Math.floor(t));
      const f = t - i;
      for (let c = 0; c < 3; c += 1) table[3 * k + c] = anchors[i][c] + f * (anchors[i + 1][c] - anchors[i][c]);
    }
  }
  luts.set(name, table);
  return table;
}

/** The LUT index of `value` in [min, max] (clamped). */
export function lutIndex(value, min, max) {
  if (!(max > min)) return 128;
  const t = (value - min) / (max - min);
  return Math.max(0, Math.min(255, Math.round(t * 255)));
}

export function cssColour(name, t) {
  const table = lut(name);
  const k = Math.max(0, Math.min(255, Math.round(t * 255)));
  return `rgb(${table[3 * k]},${table[3 * k + 1]},${table[3 * k + 2]})`;
}

/**
 * A vertical colour bar at (x, y), w × h CSS pixels, with ticks and the quantity and unit
 * written along it. For 'static' it shows the two categories instead.
 */
export function drawColourBar(ctx, { x, y, w, h, map, min, max, label }) {
  ctx.save();
  ctx.font = '11px system-ui, sans-serif';
  ctx.textAlign = 'left';
  ctx.fillStyle = '#222';
  ctx.strokeStyle = '#444';
  if (map === 'static') {
    const half = h / 2;
    ctx.fillStyle = STATIC_COLOURS[1];
    ctx.fillRect(x, y, w, half);
    ctx.fillStyle = STATIC_COLOURS[0];
    ctx.fillRect(x, y + half, w, half);
    ctx.strokeRect(x + 0.5, y + 0.5, w, h);
    ctx.fillStyle = '#222';
    ctx.textBaseline = 'middle';
    ctx.fillText('at rest', x + w + 5, y + half / 2);
    ctx.fillText('moving', x + w + 5, y + 1.5 * half);
    ctx.restore();
    return;
  }
  const table = lut(map);
  for (let py = 0; py < h; py += 1) {
    const k = Math.round((1 - py / Math.max(1, h - 1)) * 255);
    ctx.fillStyle = `rgb(${table[3 * k]},${table[3 * k + 1]},${table[3 * k + 2]})`;
    ctx.fillRect(x, y + py, w, 1);
  }
  ctx.strokeRect(x + 0.5, y + 0.5, w, h);
  ctx.fillStyle = '#222';
  ctx.textBaseline = 'middle';
  const ticks = niceTicks(min, max, Math.max(2, Math.floor(h / 28)));
  for (const t of ticks) {
    if (!(max > min)) break;
    const py = y + h - ((t - min) / (max - min)) * h;
    ctx.beginPath();
    ctx.moveTo(x + w, py);
    ctx.lineTo(x + w + 4, py);
    ctx.stroke();
    ctx.fillText(tickLabel(t, ticks), x + w + 6, py);
  }
  // The label, rotated, to the right of the tick labels.
  ctx.translate(x + w + 46, y + h / 2);
  ctx.rotate(-Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'top';
  ctx.fillText(label, 0, 0);
  ctx.restore();
}
