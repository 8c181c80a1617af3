// Small helpers shared by every page: DOM building, number and time formatting, status
// badges and progress bars, tick placement, and a polite poller.

/** el('div', {class: 'x', onclick: f, 'data-k': 1}, child, 'text', …) */
export function el(tag, attrs = {}, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null || v === false) continue;
    if (k === 'class') node.className = v;
    else if (k === 'text') node.textContent = v;
    else if (k.startsWith('on') && typeof v === 'function') node.addEventListener(k.slice(2), v);
    else if (k === 'value') node.value = v;
    else if (k === 'checked' || k === 'selected' || k === 'disabled') node[k] = Boolean(v);
    else node.setAttribute(k, v === true ? '' : String(v));
  }
  append(node, children);
  return node;
}

function append(node, children) {
  for (const c of children) {
    if (c === undefined || c === null || c === false) continue;
    if (Array.isArray(c)) append(node, c);
    else node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  }
}

export const SVG_NS = 'http://www.w3.org/2000/svg';

/** The same for SVG elements. */
export function svg(tag, attrs = {}, ...children) {
  const node = document.createElementNS(SVG_NS, tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (v === undefined || v === null) continue;
    if (k === 'text') node.textContent = v;
    else node.setAttribute(k, String(v));
  }
  for (const c of children.flat()) if (c) node.append(c);
  return node;
}

/** Four significant digits (the tables' convention), '—' for null. */
export function fmt(v, digits = 4) {
  if (v === null || v === undefined || Number.isNaN(v)) return '—';
  if (typeof v !== 'number') return String(v);
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (Number.isInteger(v) && a < 1e9) return String(v);
  if (a >= 1e-3 && a < 1e6) return String(Number(v.toPrecision(digits)));
  return v.toExponential(digits - 1);
}

/** Seconds as '12 s', '3 min 20 s', '1 h 05 min'. */
export function fmtDuration(s) {
  if (s === null || s === undefined || !Number.isFinite(s)) return '—';
  if (s < 1) return s <= 0 ? '0 s' : '< 1 s';
  if (s < 60) return `${Math.round(s)} s`;
  if (s < 3600) return `${Math.floor(s / 60)} min ${String(Math.round(s % 60)).padStart(2, '0')} s`;
  return `${Math.floor(s / 3600)} h ${String(Math.round((s % 3600) / 60)).padStart(2, '0')} min`;
}

/** An RFC 3339 time as local 'HH:MM:SS' (today) or 'YYYY-MM-DD HH:MM'. */
export function fmtTime(iso) {
  if (!iso) return '—';
  const d = new Date(iso);
  if (Number.isNaN(d.getTime())) return iso;
  const pad = (n) => String(n).padStart(2, '0');
  const time = `${pad(d.getHours())}:${pad(d.getMinutes())}:${pad(d.getSeconds())}`;
  const today = new Date();
  if (d.toDateString() === today.toDateString()) return time;
  return `${d.getFullYear()}-${pad(d.getMonth() + 1)}-${pad(d.getDate())} ${time.slice(0, 5)}`;
}

export const ACTIVE = new Set(['accepted', 'running']);

// A warning of the API (docs/warnings.md) as a badge: its code, the message on hover.
export function warningBadge(w) {
  return el('span', { class: 'badge badge-warning', 'data-code': w.code, title: w.message || w.code, text: String(w.code).replace(/_/g, ' ') });
}

// A list of warnings as badges with their messages below (nothing when there are none).
export function warningsBox(warnings) {
  const list = warnings || [];
  if (!list.length) return el('span');
  return el('div', { class: 'warnings' },
    el('div', {}, ...list.map(warningBadge)),
    el('ul', { class: 'small muted' }, ...list.map((w) => el('li', { text: `${w.code}: ${w.message}` }))));
}

export function statusBadge(status) {
  return el('span', { class: `badge badge-${status}`, text: status });
}

/** A progress bar with its percentage written on it. */
export function progressBar(pct, status) {
  const p = Math.max(0, Math.min(100, Number(pct) || 0));
  const fill = el('div', { class: `progress-fill progress-${status}` });
  fill.style.width = `${p}%`;
  return el('div', { class: 'progress', role: 'progressbar', 'aria-valuenow': p, 'aria-valuemin': 0, 'aria-valuemax': 100 },
    fill, el('span', { class: 'progress-label', text: `${Math.floor(p)} %` }));
}

/** About `count` round tick values covering [min, max]. */
export function niceTicks(min, max, count = 5) {
  if (!Number.isFinite(min) || !Number.isFinite(max)) return [];
  if (max < min) [min, max] = [max, min];
  if (max === min) return [min];
  const raw = (max - min) / Math.max(1, count);
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) || 10 * mag;
  const ticks = [];
  for (let t = Math.ceil(min / step - 1e-9) * step; t <= max + step * 1e-9; t += step) {
    ticks.push(Math.abs(t) < step * 1e-9 ? 0 : Number(t.toPrecision(12)));
  }
  return ticks;
}

/** Tick label: as few decimals as the step needs. */
export function tickLabel(v, ticks) {
  const step = ticks.length > 1 ? Math.abs(ticks[1] - ticks[0]) : Math.abs(v) || 1;
  let decimals = Math.max(0, -Math.floor(Math.log10(step) + 1e-9));
  while (decimals < 8 && Math.abs(Math.round(step * 10 ** decimals) - step * 10 ** decimals) > 1e-6) decimals += 1;
  const s = v.toFixed(decimals);
  return s.startsWith('-') ? `−${s.slice(1)}` : s;
}

/**
 * Runs `task` now and again `interval()` ms after each run ends (never two at once); pauses
 * while the tab is hidden. `interval()` returning null stops it.
 */
export class Poller {
  constructor(task, interval) {
    this.task = task;
    this.interval = interval;
    this.timer = null;
    this.stopped = false;
    this.onVisible = () => { if (!document.hidden && this.waiting) this.kick(); };
    document.addEventListener('visibilitychange', this.onVisible);
  }

  start() { this.kick(); return this; }

  async kick() {
    clearTimeout(this.timer);
    this.waiting = false;
    if (this.stopped) return;
    if (document.hidden) { this.waiting = true; return; }
    if (this.running) return;
    this.running = true;
    try { await this.task(); } catch (e) { reportError(e); }
    this.running = false;
    const next = this.stopped ? null : this.interval();
    if (next !== null && next !== undefined) this.timer = setTimeout(() => this.kick(), next);
  }

  stop() {
    this.stopped = true;
    clearTimeout(this.timer);
    document.removeEventListener('visibilitychange', this.onVisible);
  }
}

/** Shows an unexpected error in the page's banner (and not only in the console). */
export function reportError(e) {
  const banner = document.getElementById('banner');
  const text = e && e.message ? e.message : String(e);
  if (banner) {
    banner.textContent = text;
    banner.hidden = false;
  }
}

export function clearBanner() {
  const banner = document.getElementById('banner');
  if (banner) banner.hidden = true;
}

/** RFC 6901 pointer get/set/delete on plain JSON values. */
export function pointerParts(pointer) {
  if (!pointer || pointer === '/') return pointer === '/' ? [''] : [];
  return pointer.split('/').slice(1).map((p) => p.replace(/~1/g, '/').replace(/~0/g, '~'));
}

export function getPointer(doc, pointer) {
  let v = doc;
  for (const p of pointerParts(pointer)) {
    if (v === null || typeof v !== 'object') return undefined;
    v = v[Array.isArray(v) ? Number(p) : p];
  }
  return v;
}

export function setPointer(doc, pointer, value) {
  const parts = pointerParts(pointer);
  let v = doc;
  parts.slice(0, -1).forEach((p, k) => {
    if (v[p] === null || typeof v[p] !== 'object') v[p] = /^\d+$/.test(parts[k + 1]) ? [] : {};
    v = v[p];
  });
  const last = parts[parts.length - 1];
  if (value === undefined) {
    if (Array.isArray(v)) v.splice(Number(last), 1);
    else delete v[last];
  } else {
    v[Array.isArray(v) ? Number(last) : last] = value;
  }
}

/** Pretty name of a result key: 'dead_zone_length_m' → ['dead zone length', 'm']. */
export function keyAndUnit(key) {
  const special = { mu_s: ['μs (static friction coefficient)', ''], nu: ['ν (viscosity coefficient)', ''], eta0: ['η0 (similarity constant)', ''] };
  if (special[key]) return special[key];
  const units = [['_m_s', 'm/s'], ['_m3', 'm³'], ['_per_s', '/s'], ['_deg', '°'], ['_m', 'm'], ['_s', 's']];
  for (const [suffix, unit] of units) {
    if (key.endsWith(suffix)) return [key.slice(0, -suffix.length).replace(/_/g, ' '), unit];
  }
  return [key.replace(/_/g, ' '), ''];
}

export function shortId(id) {
  return id ? id.slice(0, 8) : '';
}
