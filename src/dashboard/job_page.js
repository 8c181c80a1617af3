// One job: status and progress, the scenario, the field viewer over every snapshot and the
// deposit, the diagnostics time series growing while it runs, the results beside theory and
// the downloads. Polls every 2 s while the job is queued or running (status, and while it
// runs the time series and snapshot list: 1.5 requests/s), then stops.

import { getJSON, getJSONOr404, quietCheck, scenarios, grainFreeBelow, del, download, ApiError } from './api.js';
import { FieldViewer } from './field_controls.js';
import { timeSeriesPlots, theoryTable, resultGroups } from './job_results.js';
import { summaryTable, scenarioSketch } from './scenario_view.js';
import { jobName, etaText } from './jobs_page.js';
import { el, fmt, fmtTime, fmtDuration, statusBadge, progressBar, Poller, ACTIVE, shortId, reportError, warningsBox } from './util.js';

export async function jobPage(view, { id }) {
  const [first, scenarioMap] = await Promise.all([getJSONOr404(`/jobs/${id}`), scenarios([id]).catch(() => ({}))]);
  if (!first) {
    view.append(el('h1', { text: 'No such job' }), el('p', {}, `The server knows no job ${id}. `, el('a', { href: '#/jobs' }, 'All jobs')));
    return null;
  }
  const scenario = scenarioMap[id] || null;
  const name = jobName(first, scenario);
  view.dataset.title = name;
  const threshold = grainFreeBelow(id);

  const badge = el('span');
  const bar = el('div');
  const eta = el('span', { class: 'muted' });
  const message = el('p', { class: 'muted', id: 'job-message' });
  const warningsLine = el('div', { id: 'job-warnings' });
  const actions = el('span');
  const progressTable = el('tbody');
  view.append(
    el('div', { class: 'page-head' },
      el('h1', { text: name }), badge, bar, eta, el('span', { class: 'spacer' }), actions),
    el('div', { class: 'muted small mono' }, `job ${id}`), message, warningsLine);

  const studyLine = el('p');
  view.append(studyLine);
  const summaryCard = el('div', { class: 'card grow' }, el('h2', { text: 'Scenario' }),
    scenario ? [scenarioSketch(scenario), summaryTable(scenario),
      el('details', {}, el('summary', { text: 'scenario JSON' }), el('pre', { class: 'mono small', text: JSON.stringify(scenario, null, 2) }))]
      : el('p', { class: 'muted', text: 'The scenario is not available.' }));
  const progressCard = el('div', { class: 'card grow' }, el('h2', { text: 'Run' }), el('table', { class: 'kv' }, progressTable));
  view.append(el('div', { class: 'row' }, summaryCard, progressCard));

  const viewer = new FieldViewer({ jobId: id, obstacles: scenario && scenario.obstacles, grainFreeBelow: threshold });
  const fieldsCard = el('div', { class: 'card', id: 'fields-card' }, el('h2', { text: 'Fields' }), viewer.element);
  const plotsBox = el('div');
  const tsCard = el('div', { class: 'card', id: 'timeseries-card' }, el('h2', {}, 'Diagnostics over time ',
    el('span', { class: 'muted small', text: 'sampled at the snapshot interval; dashed: the paper\'s steady prediction; dotted: drainage starts' })), plotsBox);
  const resultsBox = el('div', {}, el('p', { class: 'muted', text: 'Results appear when the job has finished.' }));
  const resultsCard = el('div', { class: 'card', id: 'results-card' }, el('h2', { text: 'Results beside theory' }), resultsBox);
  const downloadsBox = el('div', { class: 'controls' });
  view.append(fieldsCard, tsCard, resultsCard, el('div', { class: 'card' }, el('h2', { text: 'Downloads' }), downloadsBox));

  const drainStart = scenario && scenario.schedule ? scenario.schedule.drain_start_s : null;
  let theory = null;
  let job = first;
  let done = false;
  let samplesSeen = -1;

  if (first.status !== 'successful' && scenario) {
    // The paper's predictions for the dashed lines before the results exist.
    quietCheck('/scenarios/validate', { inputs: scenario }).then((r) => { theory = r.body.theory; samplesSeen = -1; }).catch(() => {});
  }

  function renderStatus() {
    badge.replaceChildren(statusBadge(job.status));
    const p = progressBar(job.progress, job.status);
    p.classList.add('big');
    bar.replaceChildren(p);
    eta.textContent = job.status === 'running' ? `ETA ${etaText(job)}` : etaText(job);
    message.textContent = job.message ? `${job.status === 'failed' ? 'Failed: ' : ''}${job.message}` : '';
    message.classList.toggle('field-error', job.status === 'failed');
    warningsLine.replaceChildren(warningsBox(job.warnings));
    const rows = [
      ['status', job.status], ['created', fmtTime(job.created)], ['started', fmtTime(job.started)], ['finished', fmtTime(job.finished)],
      ['simulated', `${fmt(job.simulated_time_s)} of ${fmt(job.end_time_s)} s`], ['steps', fmt(job.step)],
      ['throughput', job.cell_steps_per_s ? `${fmt(job.cell_steps_per_s / 1e6, 3)} M cell-steps/s` : '—'],
      ['time left', job.status === 'running' ? fmtDuration(job.eta_s) : '—'],
    ];
    if (job.resumed_from_s) rows.push(['resumed from', `${fmt(job.resumed_from_s)} s (after a restart)`]);
    progressTable.replaceChildren(...rows.map(([k, v]) => el('tr', {}, el('td', { text: k }), el('td', { text: v }))));
    studyLine.replaceChildren(...(job.study ? ['Member ', el('strong', { text: `#${job.study.index}` }), ' of study ', el('a', { href: `#/studies/${job.study.studyID}` }, shortId(job.study.studyID))] : []));
    actions.replaceChildren(el('span', {},
      el('a', { class: 'button', href: `#/new/job?from=${id}` }, 'New job from this scenario'), ' ',
      ACTIVE.has(job.status) ? el('button', {
        type: 'button', class: 'danger', onclick: async () => {
          if (!confirm('Dismiss this job? It stops within a second.')) return;
          try { await del(`/jobs/${id}`); poller.kick(); } catch (e) { if (!(e instanceof ApiError && e.status === 401)) reportError(e); }
        },
      }, 'Dismiss') : null));
  }

  async function refreshOutputs(finished) {
    if (job.status === 'dismissed') {
      fieldsCard.replaceChildren(el('h2', { text: 'Fields' }), el('p', { class: 'muted', text: 'The job was dismissed; its outputs are removed.' }));
      return;
    }
    const [ts, snaps] = await Promise.all([getJSONOr404(`/jobs/${id}/timeseries`), getJSONOr404(`/jobs/${id}/snapshots`)]);
    const samples = (ts && ts.samples) || [];
    if (samples.length !== samplesSeen || finished) {
      samplesSeen = samples.length;
      plotsBox.replaceChildren(timeSeriesPlots(samples, theory, drainStart));
    }
    const sources = ((snaps && snaps.snapshots) || []).map((s) => ({
      key: `snapshot${s.index}`,
      label: `snapshot ${s.index} · t = ${fmt(s.time_s)} s`,
      url: (f) => `/jobs/${id}/snapshots/${s.index}/${f}`,
    }));
    if (job.status === 'successful') sources.push({ key: 'deposit', label: `final deposit · t = ${fmt(job.simulated_time_s)} s`, url: (f) => `/jobs/${id}/results/deposit?field=${f}` });
    viewer.setSources(sources);
  }

  async function showResults() {
    let doc;
    try {
      // The `result` output itself: `/results` is presented as the job's execute request asked
      // (raw multipart by default), so it is not always one JSON document.
      doc = await getJSON(`/jobs/${id}/results/result`);
    } catch (e) {
      resultsBox.replaceChildren(el('p', { class: 'field-error', text: e.message }));
      return;
    }
    theory = doc.theory || theory;
    resultsBox.replaceChildren(theoryTable(doc), el('h3', { text: 'All result groups (SI units, as the API gives them)' }), resultGroups(doc));
  }

  function renderDownloads() {
    const items = [
      el('button', { type: 'button', class: 'link', onclick: () => download(`/jobs/${id}/timeseries`, 'text/csv', `${shortId(id)}-timeseries.csv`) }, 'time series (CSV)'),
      el('a', { href: `/jobs/${id}/timeseries`, target: '_blank' }, 'time series (JSON)'),
      el('a', { href: `/jobs/${id}/snapshots`, target: '_blank' }, 'snapshot list (JSON)'),
    ];
    if (job.status === 'successful') {
      items.unshift(el('a', { href: `/jobs/${id}/results/result`, target: '_blank' }, 'results (JSON)'));
      for (const f of ['h', 'u', 'v', 'static']) items.push(el('a', { href: `/jobs/${id}/results/deposit?field=${f}`, download: `${shortId(id)}-deposit-${f}.npy` }, `deposit ${f} (NPY)`));
      items.push(el('button', { type: 'button', class: 'link', onclick: () => download(`/jobs/${id}/results/deposit?field=h`, 'image/png', `${shortId(id)}-deposit-h.png`) }, 'deposit h (PNG)'));
    }
    downloadsBox.replaceChildren(...items);
  }

  async function tick() {
    job = await getJSON(`/jobs/${id}`);
    renderStatus();
    if (job.status === 'accepted') return;
    const finished = !ACTIVE.has(job.status);
    if (finished && !done) {
      done = true;
      if (job.status === 'successful') await showResults();
      else resultsBox.replaceChildren(el('p', { class: 'muted', text: `No results: the job is ${job.status}.` }));
      renderDownloads();
    }
    await refreshOutputs(finished);
  }

  renderStatus();
  renderDownloads();
  const poller = new Poller(tick, () => (ACTIVE.has(job.status) ? 2000 : null)).start();
  return { dispose: () => { poller.stop(); viewer.dispose(); } };
}
