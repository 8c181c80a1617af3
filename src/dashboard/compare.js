// Side-by-side deposits of 2–4 chosen study members on one colour scale, and the
// difference map of two of them (its own symmetric diverging scale).

import { getField, scenarios, grainFreeBelow, grainFreeNote } from './api.js';
import { FieldPanel, FIELD_INFO, deriveField, differenceField, autoRange, colourBarLabel } from './field_viewer.js';
import { el } from './util.js';

/** Factor from the dashboard's unit of a stored field to its SI unit (h is shown in mm). */
const TO_SI = { h: 1e-3, u: 1, v: 1 };

/** The legend's words for a difference of two members with these thresholds (m). */
function bothNote(a, b) {
  return a === b ? grainFreeNote(a) : `${grainFreeNote(a)} / ${grainFreeNote(b)}`;
}

export class Comparison {
  constructor({ describe }) {
    this.describe = describe; // member → label
    this.members = [];
    this.kind = 'h';
    this.panels = [];
    this.seq = 0;
    this.fieldSelect = el('select', { 'aria-label': 'compared field', onchange: () => { this.kind = this.fieldSelect.value; this.draw(); } },
      Object.entries(FIELD_INFO).map(([k, info]) => el('option', { value: k, text: info.name })));
    this.diffA = el('select', { 'aria-label': 'difference minuend', onchange: () => this.draw() });
    this.diffB = el('select', { 'aria-label': 'difference subtrahend', onchange: () => this.draw() });
    this.status = el('span', { class: 'muted' });
    this.grid = el('div', { class: 'compare-grid', id: 'compare-grid' });
    this.element = el('div', { id: 'comparison' },
      el('div', { class: 'controls' }, el('label', {}, 'Field ', this.fieldSelect),
        el('label', {}, 'Difference ', this.diffA), ' − ', this.diffB, this.status),
      this.grid);
    this.setMembers([]);
  }

  dispose() { for (const p of this.panels) p.dispose(); this.seq += 1; }

  /** Members: [{index, jobID, values}] (successful ones), at most 4. */
  setMembers(members) {
    this.members = members.slice(0, 4);
    const options = (sel, pick) => {
      sel.replaceChildren(...this.members.map((m, k) => el('option', { value: k, text: `#${m.index}`, selected: k === pick })));
    };
    options(this.diffA, Math.min(1, this.members.length - 1));
    options(this.diffB, 0);
    this.draw();
  }

  async draw() {
    const seq = ++this.seq;
    for (const p of this.panels) p.dispose();
    this.panels = [];
    if (this.members.length < 2) {
      this.grid.replaceChildren(el('p', { class: 'muted', text: 'Tick 2 to 4 successful members in the table above to compare their deposits.' }));
      return;
    }
    this.status.textContent = 'loading…';
    const kind = this.kind;
    const info = FIELD_INFO[kind];
    let fields;
    let scen;
    try {
      scen = await scenarios(this.members.map((m) => m.jobID));
      fields = await Promise.all(this.members.map(async (m) => {
        const raw = {};
        await Promise.all(info.needs.map(async (f) => { raw[f] = await getField(`/jobs/${m.jobID}/results/deposit?field=${f}`); }));
        return deriveField(kind, raw, grainFreeBelow(m.jobID) || 0);
      }));
    } catch (e) {
      if (seq === this.seq) this.status.textContent = `could not load the deposits: ${e.message}`;
      return;
    }
    if (seq !== this.seq) return;
    this.status.textContent = '';
    const [min, max] = autoRange(info.map, fields);
    this.grid.replaceChildren();
    this.members.forEach((m, k) => {
      const panel = new FieldPanel({ maxHeight: 300, minWidth: 340 });
      this.panels.push(panel);
      this.grid.append(panel.element);
      const s = scen[m.jobID];
      panel.render({
        field: fields[k], map: info.map, min, max, label: colourBarLabel(kind), unit: info.unit,
        quantity: kind === 'speed' ? '|u|' : kind, obstacles: s && s.obstacles, grainFreeNote: grainFreeNote(grainFreeBelow(m.jobID)),
        title: `Deposit ${kind} · ${this.describe(m)}`,
      });
      // The server's PNG figure of the same field on this shared scale (vmin/vmax in SI).
      const si = TO_SI[kind];
      if (si && max > min) {
        const href = `/jobs/${m.jobID}/results/deposit?field=${kind}&f=png&vmin=${min * si}&vmax=${max * si}`;
        panel.element.append(el('a', { href, target: '_blank', class: 'png-link', text: 'PNG on this scale' }));
      }
    });
    const a = Number(this.diffA.value);
    const b = Number(this.diffB.value);
    const panel = new FieldPanel({ maxHeight: 300, minWidth: 340 });
    this.panels.push(panel);
    this.grid.append(panel.element);
    const diff = a !== b ? differenceField(fields[a], fields[b]) : null;
    if (!diff) {
      panel.element.replaceChildren(el('p', { class: 'notice', text: a === b ? 'Choose two different members for the difference map.' : `No difference map: the grids differ (${fields[a].grid.cols} × ${fields[a].grid.rows} against ${fields[b].grid.cols} × ${fields[b].grid.rows}).` }));
      return;
    }
    const [dmin, dmax] = autoRange('diverging', [diff]);
    const sa = scen[this.members[a].jobID];
    const sb = scen[this.members[b].jobID];
    panel.render({
      field: diff, map: 'diverging', min: dmin, max: dmax,
      label: `Δ${kind}${info.unit ? ` (${info.unit})` : ''}`, unit: info.unit, quantity: `Δ${kind}`,
      obstacles: [...((sa && sa.obstacles) || []), ...((sb && sb.obstacles) || [])], grainFreeNote: `${bothNote(grainFreeBelow(this.members[a].jobID), grainFreeBelow(this.members[b].jobID))} in both`,
      title: `Difference #${this.members[a].index} − #${this.members[b].index}`,
    });
    this.element.dataset.rendered = String(this.members.length);
  }
}
