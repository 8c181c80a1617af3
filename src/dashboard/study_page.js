// One study: member progress, the results table (sortable by its headers, CSV download),
// the study's plots (images of its plot endpoints) and the comparison of chosen members'
// deposits. Polls the study every 2 s while members are queued or running; the results
// and plots are fetched again only when a member finishes.

import { getJSON, getJSONOr404, del, download, ApiError } from './api.js';
import { Comparison } from './compare.js';
import { unavailable, countsText, studyEta } from './studies_page.js';
import { el, fmt, fmtTime, statusBadge, warningBadge, warningsBox, progressBar, Poller, ACTIVE, shortId, reportError } from './util.js';

const PLOTS = [
  ['dead-zone-collapse', 'Dead-zone length against the theory'],
  ['vacuum', 'Vacuum length against the theory'],
  ['deposits', 'Deposits of the members'],
];

function valuesText(values) {
  return Object.entries(values || {}).map(([p, v]) => `${p.split('/').pop()} = ${fmt(v)}`).join(', ');
}

// A search study's answer, bracket, members and why it stopped; its question's warnings.
function searchSummary(study) {
  const s = study.search;
  if (!s) return [];
  const t = s.target || {};
  const goal = t.at_least !== undefined ? `${t.metric} ≥ ${fmt(t.at_least)}` : `${t.metric} ≤ ${fmt(t.at_most)}`;
  const answer = !s.done ? 'searching…' : s.found ? `answer: ${s.pointer} = ${fmt(s.answer)}` : 'no value in the range meets the target';
  const bracket = `bracket [${(s.bracket || []).map((x) => (x === null ? '—' : fmt(x))).join(', ')}]`;
  const snapped = (s.snapped || []).length ? `, ${s.snapped.length} value(s) not solved (same cells as a member)` : '';
  return [
    el('p', { class: 'search-answer' }, el('strong', { text: answer }), ` · ${goal} · ${bracket} · ${s.evaluations} member(s) solved${snapped}`),
    s.message ? el('p', { class: 'muted small', text: s.message }) : el('span'),
    warningsBox(study.warnings),
  ];
}

export async function studyPage(view, { id, config }) {
  if (!config.studies) { unavailable(view); return null; }
  const first = await getJSONOr404(`/studies/${id}`);
  if (!first) {
    view.append(el('h1', { text: 'No such study' }), el('p', {}, `The server knows no study ${id}. `, el('a', { href: '#/studies' }, 'All studies')));
    return null;
  }
  let study = first;
  view.dataset.title = study.name || 'study';
  const badge = el('span');
  const bar = el('div');
  const eta = el('span', { class: 'muted' });
  const actions = el('span');
  view.append(el('div', { class: 'page-head' }, el('h1', { text: study.name || shortId(id) }), badge, bar, eta, el('span', { class: 'spacer' }), actions),
    el('div', { class: 'muted small mono' }, `study ${id} · created ${fmtTime(study.created)} · varies ${(study.parameters || []).join(', ')}`));

  const chosen = new Set();
  const membersBody = el('tbody');
  const membersHead = el('thead');
  const countsLine = el('p', { class: 'muted' });
  const searchBox = el('div', { id: 'search-answer' });
  const resultsBox = el('div', { class: 'table-wrap' }, el('p', { class: 'muted', text: 'Results appear as members finish.' }));
  const plotsBox = el('div', { class: 'study-plots', id: 'study-plots' });
  const metricSelect = el('select', { 'aria-label': 'metric' });
  const paramSelect = el('select', { 'aria-label': 'parameter' });
  const comparison = new Comparison({ describe: (m) => `#${m.index}: ${valuesText(m.values)}` });
  view.append(
    el('div', { class: 'card' }, el('h2', { text: 'Members' }), countsLine, searchBox, el('div', { class: 'table-wrap' }, el('table', { class: 'data', id: 'members-table' }, membersHead, membersBody))),
    el('div', { class: 'card', id: 'study-results-card' }, el('h2', {}, 'Results ',
      el('button', { type: 'button', class: 'small', onclick: () => download(`/studies/${id}/results`, 'text/csv', `study-${shortId(id)}.csv`).catch(reportError) }, 'CSV')),
      el('p', { class: 'muted small', text: 'Click a column header to sort. Lengths in m, thicknesses in m, times in s (as the API gives them).' }), resultsBox),
    el('div', { class: 'card' }, el('h2', { text: 'Plots' }),
      el('div', { class: 'controls' }, el('label', {}, 'Metric ', metricSelect), el('label', {}, 'against ', paramSelect)), plotsBox),
    el('div', { class: 'card', id: 'compare-card' }, el('h2', { text: 'Compare deposits' }), comparison.element));

  let sort = { column: 0, dir: 1 };
  let results = null;
  let finishedSeen = -1;
  const objectUrls = [];

  function renderHead() {
    badge.replaceChildren(statusBadge(study.status));
    const p = progressBar(study.progress, study.status);
    p.classList.add('big');
    bar.replaceChildren(p);
    eta.textContent = ACTIVE.has(study.status) ? `ETA ${studyEta(study)}` : studyEta(study);
    countsLine.textContent = countsText(study.counts);
    searchBox.replaceChildren(...searchSummary(study));
    actions.replaceChildren(el('span', {}, ACTIVE.has(study.status) ? el('button', {
      type: 'button', class: 'danger', onclick: async () => {
        if (!confirm('Dismiss every member of this study?')) return;
        try { await del(`/studies/${id}`); poller.kick(); } catch (e) { if (!(e instanceof ApiError && e.status === 401)) reportError(e); }
      },
    }, 'Dismiss study') : null));
  }

  function renderMembers() {
    const params = study.parameters || [];
    membersHead.replaceChildren(el('tr', {}, ['compare', '#', 'job', 'status', 'progress', ...params, ''].map((h) => el('th', { text: h }))));
    membersBody.replaceChildren(...(study.members || []).map((m) => {
      const box = el('input', {
        type: 'checkbox', 'aria-label': `compare member ${m.index}`, checked: chosen.has(m.index), disabled: m.status !== 'successful',
        onchange: () => {
          if (box.checked) { if (chosen.size >= 4) { box.checked = false; return; } chosen.add(m.index); } else chosen.delete(m.index);
          comparison.setMembers(study.members.filter((x) => chosen.has(x.index)));
        },
      });
      return el('tr', { 'data-index': m.index, 'data-status': m.status },
        el('td', {}, box), el('td', { class: 'num', text: m.index }),
        el('td', {}, el('a', { href: `#/jobs/${m.jobID}`, class: 'mono' }, shortId(m.jobID))),
        el('td', {}, statusBadge(m.status)), el('td', {}, progressBar(m.progress, m.status)),
        ...params.map((p) => el('td', { class: 'num', text: fmt((m.values || {})[p]) })),
        el('td', { class: 'muted small', text: m.reused ? 'reused an identical earlier job' : '' }));
    }));
  }

  function renderResults() {
    if (!results || !results.rows) {
      resultsBox.replaceChildren(el('p', { class: 'muted', text: 'No results yet.' }));
      return;
    }
    const cols = results.columns;
    const rows = results.rows.slice().sort((a, b) => {
      const x = a[sort.column];
      const y = b[sort.column];
      if (x === y) return 0;
      if (x === null || x === undefined) return 1;
      if (y === null || y === undefined) return -1;
      return (typeof x === 'number' && typeof y === 'number' ? x - y : String(x).localeCompare(String(y))) * sort.dir;
    });
    const head = el('tr', {}, cols.map((c, k) => el('th', {
      class: `sortable num ${k === sort.column ? (sort.dir > 0 ? 'sorted-asc' : 'sorted-desc') : ''}`, 'data-column': c, title: `sort by ${c}`,
      onclick: () => { sort = { column: k, dir: k === sort.column ? -sort.dir : 1 }; renderResults(); },
    }, c.replace(/_/g, '_\u200b'))));
    const body = rows.map((r) => el('tr', { 'data-index': r[cols.indexOf('index')] }, r.map((v, k) => {
      const raw = v === null || v === undefined ? 'null' : String(v);
      if (cols[k] === 'jobID' && v) return el('td', { 'data-value': raw }, el('a', { href: `#/jobs/${v}`, class: 'mono' }, shortId(v)));
      if (cols[k] === 'status' && v) return el('td', { 'data-value': raw }, statusBadge(v));
      if (cols[k] === 'warnings') return el('td', { 'data-value': raw }, ...(v ? String(v).split(' ') : []).map((code) => warningBadge({ code })));
      return el('td', { class: 'num', 'data-value': raw, text: fmt(v) });
    })));
    resultsBox.replaceChildren(el('table', { class: 'data', id: 'study-results' }, el('thead', {}, head), el('tbody', {}, body)));
  }

  function plotOptions() {
    if (!results) return;
    const params = study.parameters || [];
    const skip = new Set(['index', 'jobID', 'status', ...params]);
    const metrics = results.columns.filter((c) => !skip.has(c));
    const keep = (sel, list, preferred) => {
      const current = sel.value || preferred;
      sel.replaceChildren(...list.map((c) => el('option', { value: c, text: c, selected: c === current })));
    };
    keep(metricSelect, metrics, metrics.includes('dead_zone_length_m') ? 'dead_zone_length_m' : metrics[0]);
    keep(paramSelect, params, params[0]);
  }

  async function loadPlot(img, name, query) {
    const url = `/studies/${id}/plots/${name}?format=svg${query || ''}`;
    try {
      const response = await fetch(url, { cache: 'no-store', headers: { Accept: 'image/svg+xml' } });
      if (!response.ok) throw new Error(`HTTP ${response.status}`);
      const href = URL.createObjectURL(await response.blob());
      objectUrls.push(href);
      img.src = href;
    } catch (e) {
      img.replaceWith(el('p', { class: 'muted', text: `plot ${name} unavailable (${e.message})` }));
    }
  }

  function renderPlots() {
    const figures = [];
    const metric = metricSelect.value;
    const param = paramSelect.value;
    const list = PLOTS.slice();
    if (metric && param) list.splice(2, 0, ['metric-vs-parameter', `${metric} against ${param}`, `&metric=${encodeURIComponent(metric)}&parameter=${encodeURIComponent(param)}`]);
    for (const [name, caption, query] of list) {
      const img = el('img', { alt: caption, 'data-plot': name });
      figures.push(el('figure', {}, img, el('figcaption', { class: 'muted small' }, `${caption} · `,
        el('a', { href: `/studies/${id}/plots/${name}?format=png${query || ''}`, download: `study-${shortId(id)}-${name}.png` }, 'PNG'), ' · ',
        el('a', { href: `/studies/${id}/plots/${name}?format=svg${query || ''}`, target: '_blank' }, 'SVG'))));
      loadPlot(img, name, query);
    }
    for (const u of objectUrls.splice(0, objectUrls.length)) setTimeout(() => URL.revokeObjectURL(u), 5000);
    plotsBox.replaceChildren(...figures);
  }
  metricSelect.addEventListener('change', renderPlots);
  paramSelect.addEventListener('change', renderPlots);

  async function tick() {
    study = await getJSON(`/studies/${id}`);
    renderHead();
    renderMembers();
    const c = study.counts || {};
    const finished = (c.successful || 0) + (c.failed || 0) + (c.dismissed || 0);
    if (finished !== finishedSeen) {
      finishedSeen = finished;
      results = await getJSONOr404(`/studies/${id}/results`);
      renderResults();
      plotOptions();
      if (c.successful) renderPlots();
      else plotsBox.replaceChildren(el('p', { class: 'muted', text: 'The plots appear when a member has finished.' }));
      if (!chosen.size) {
        for (const m of (study.members || []).filter((x) => x.status === 'successful').slice(0, 2)) chosen.add(m.index);
        if (chosen.size >= 2) { renderMembers(); comparison.setMembers(study.members.filter((x) => chosen.has(x.index))); } else chosen.clear();
      }
    }
  }

  renderHead();
  const poller = new Poller(tick, () => (ACTIVE.has(study.status) ? 2000 : null)).start();
  return { dispose: () => { poller.stop(); comparison.dispose(); for (const u of objectUrls) URL.revokeObjectURL(u); } };
}
