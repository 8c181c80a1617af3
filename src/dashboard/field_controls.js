// The job page's field viewer: choose the field (h, u, v, speed, static) and the time (every
// stored snapshot and the final deposit), follow the newest snapshot while the job runs,
// set the colour range (automatic, shared over all times, or typed in), and download what
// is shown.

import { getField, download, saveBlob, grainFreeNote } from './api.js';
import { FieldPanel, FIELD_INFO, deriveField, autoRange, colourBarLabel } from './field_viewer.js';
import { el } from './util.js';

export class FieldViewer {
  /** sources: [{key, label, url(field)}]; obstacles from the scenario. */
  constructor({ jobId, obstacles, grainFreeBelow }) {
    this.jobId = jobId;
    this.obstacles = obstacles || [];
    this.threshold = grainFreeBelow || 0;
    this.note = grainFreeNote(grainFreeBelow);
    this.sources = [];
    this.index = -1;
    this.kind = 'h';
    this.manual = null; // [min, max] typed in or shared, in display units
    this.seq = 0;
    this.panel = new FieldPanel();

    this.fieldSelect = el('select', { 'aria-label': 'field', onchange: () => { this.kind = this.fieldSelect.value; this.manual = null; this.show(); } },
      Object.entries(FIELD_INFO).map(([k, info]) => el('option', { value: k, text: info.unit ? `${info.name} (${info.unit})` : info.name })));
    this.slider = el('input', { type: 'range', min: 0, max: 0, step: 1, value: 0, 'aria-label': 'time', oninput: () => { this.index = Number(this.slider.value); this.follow.checked = this.index === this.latestSnapshot(); this.show(); } });
    this.timeLabel = el('span', { class: 'time-label' });
    this.follow = el('input', { type: 'checkbox', checked: true });
    this.minInput = el('input', { type: 'number', step: 'any', class: 'range-input', 'aria-label': 'colour minimum', onchange: () => this.typed() });
    this.maxInput = el('input', { type: 'number', step: 'any', class: 'range-input', 'aria-label': 'colour maximum', onchange: () => this.typed() });
    this.unitLabel = el('span', { class: 'muted' });
    this.rangeMode = el('span', { class: 'muted range-mode', text: 'automatic' });
    this.status = el('span', { class: 'muted' });
    this.downloads = el('span', { class: 'downloads' });

    const controls = el('div', { class: 'controls' },
      el('label', {}, 'Field ', this.fieldSelect),
      el('label', { class: 'grow' }, 'Time ', this.slider, this.timeLabel),
      el('label', { title: 'show each new snapshot as it is stored' }, this.follow, ' follow newest'));
    const range = el('div', { class: 'controls' },
      el('span', {}, 'Colour range '),
      el('label', {}, 'min ', this.minInput), el('label', {}, 'max ', this.maxInput), this.unitLabel,
      el('button', { type: 'button', class: 'small', onclick: () => { this.manual = null; this.show(); } }, 'auto (this field)'),
      el('button', { type: 'button', class: 'small', onclick: () => this.shareOverTime() }, 'shared over all times'),
      this.rangeMode, this.status);
    this.element = el('div', { class: 'field-viewer' }, controls, range, this.panel.element, el('div', { class: 'controls' }, this.downloads));
  }

  dispose() { this.panel.dispose(); this.seq += 1; }

  latestSnapshot() {
    let k = -1;
    this.sources.forEach((s, i) => { if (s.key !== 'deposit') k = i; });
    return k;
  }

  /** New list of sources (it only grows); follows the newest when asked to. */
  setSources(sources) {
    const before = this.sources.length;
    const current = this.sources[this.index];
    this.sources = sources;
    this.slider.max = Math.max(0, sources.length - 1);
    if (!sources.length) {
      this.timeLabel.textContent = 'no snapshot stored yet';
      return;
    }
    if (sources.length === before) return;
    const deposit = sources.findIndex((s) => s.key === 'deposit');
    if (this.index < 0) this.index = deposit >= 0 ? deposit : sources.length - 1;
    else if (this.follow.checked) this.index = deposit >= 0 ? deposit : this.latestSnapshot();
    else this.index = Math.max(0, sources.findIndex((s) => current && s.key === current.key));
    this.slider.value = this.index;
    this.show();
  }

  typed() {
    const lo = Number(this.minInput.value);
    const hi = Number(this.maxInput.value);
    if (this.minInput.value === '' || this.maxInput.value === '' || !(hi > lo)) {
      this.status.textContent = 'max must exceed min';
      return;
    }
    this.manual = [lo, hi];
    this.manualHow = 'as typed';
    this.show();
  }

  async load(source, kind) {
    const raw = {};
    await Promise.all(FIELD_INFO[kind].needs.map(async (f) => { raw[f] = await getField(source.url(f)); }));
    return deriveField(kind, raw, this.threshold);
  }

  async show() {
    const source = this.sources[this.index];
    if (!source) return;
    const seq = ++this.seq;
    const kind = this.kind;
    this.timeLabel.textContent = source.label;
    this.status.textContent = 'loading…';
    let field;
    try {
      field = await this.load(source, kind);
    } catch (e) {
      if (seq === this.seq) this.status.textContent = `could not load the field: ${e.message}`;
      return;
    }
    if (seq !== this.seq) return;
    this.status.textContent = '';
    const info = FIELD_INFO[kind];
    const [min, max] = this.manual || autoRange(info.map, [field]);
    if (!this.manual) {
      this.minInput.value = Number(min.toPrecision(3));
      this.maxInput.value = Number(max.toPrecision(3));
    }
    this.rangeMode.textContent = this.manual ? this.manualHow : 'automatic (this field)';
    this.unitLabel.textContent = info.unit;
    this.panel.render({
      field, map: info.map, min, max,
      title: `${info.name[0].toUpperCase()}${info.name.slice(1)} · ${source.label}`,
      label: colourBarLabel(kind), unit: info.unit, quantity: kind === 'speed' ? '|u|' : kind,
      obstacles: this.obstacles, grainFreeNote: this.note,
    });
    this.canvasReady = true;
    this.element.dataset.rendered = `${source.key}:${kind}`;
    this.renderDownloads(source, kind);
  }

  async shareOverTime() {
    const kind = this.kind;
    const fields = [];
    for (let k = 0; k < this.sources.length; k += 1) {
      this.status.textContent = `loading ${k + 1} of ${this.sources.length}…`;
      try { fields.push(await this.load(this.sources[k], kind)); } catch { /* a field that is gone: skip */ }
      if (kind !== this.kind) return;
    }
    this.manual = autoRange(FIELD_INFO[kind].map, fields);
    this.minInput.value = Number(this.manual[0].toPrecision(3));
    this.maxInput.value = Number(this.manual[1].toPrecision(3));
    this.manualHow = `shared over all ${fields.length} times`;
    await this.show();
  }

  renderDownloads(source, kind) {
    const raw = kind === 'speed' ? ['u', 'v'] : [kind];
    const base = `${this.jobId.slice(0, 8)}-${source.key}`;
    this.downloads.replaceChildren(
      'Download: ',
      ...raw.map((f) => el('a', { href: source.url(f), download: `${base}-${f}.npy`, class: 'dl' }, `${f}.npy`)),
      ...raw.map((f) => el('button', { type: 'button', class: 'link', onclick: () => download(source.url(f), 'image/png', `${base}-${f}.png`) }, `${f}.png (server colours)`)),
      el('button', { type: 'button', class: 'link', onclick: async () => saveBlob(await this.panel.toBlob(), `${base}-${kind}-view.png`) }, 'PNG of this view'));
  }
}
