// The jobs list: live status, progress bars and ETA, newest first, a page of 25 at a time.
// Polls every 2 s while a listed job is queued or running, every 8 s otherwise.

import { getJSON, scenarios, del, ApiError } from './api.js';
import { el, fmt, fmtDuration, fmtTime, statusBadge, progressBar, Poller, ACTIVE, shortId, reportError } from './util.js';

const PAGE = 25;
const FILTERS = [
  ['', 'all'],
  ['accepted,running', 'queued or running'],
  ['successful', 'successful'],
  ['failed', 'failed'],
  ['dismissed', 'dismissed'],
];

/** The name of a job: a study member's label (`study #4: slope 35°, width 0.08 m`: every
 * member's scenario has the base's name), else its scenario's name, else its short id. */
export function jobName(job, scenario) {
  if (job.study && job.study.label) return job.study.label;
  if (scenario && scenario.name) return scenario.name;
  return shortId(job.jobID);
}

/** A member's scenario name, shown smaller beside its label ('' where the name is the label). */
function scenarioBeside(job, scenario) {
  if (!(job.study && job.study.label && scenario && scenario.name)) return '';
  return el('span', { class: 'muted small scenario-name', title: "the scenario's own name (the study's base)", text: scenario.name });
}

export function gridOf(scenario) {
  return scenario && scenario.domain ? `${scenario.domain.cells_x} × ${scenario.domain.cells_y}` : '';
}

export function etaText(job) {
  if (job.status === 'accepted') return 'queued';
  if (job.status !== 'running') return job.finished ? `${job.status === 'successful' ? 'done' : job.status} ${fmtTime(job.finished)}` : '—';
  return job.eta_s === null || job.eta_s === undefined ? 'estimating…' : fmtDuration(job.eta_s);
}

export async function jobsPage(view, { params }) {
  view.dataset.title = 'Jobs';
  let filter = params.status || '';
  const cursors = [null];
  let next = null;
  const filterSelect = el('select', { 'aria-label': 'filter by status', onchange: () => { filter = filterSelect.value; cursors.length = 1; poller.kick(); } },
    FILTERS.map(([v, label]) => el('option', { value: v, text: label, selected: v === filter })));
  const counts = el('span', { class: 'muted' });
  const body = el('tbody');
  const older = el('button', { type: 'button', onclick: () => { if (next) { cursors.push(next); poller.kick(); } } }, 'older →');
  const newer = el('button', { type: 'button', onclick: () => { if (cursors.length > 1) { cursors.pop(); poller.kick(); } } }, '← newer');
  const table = el('table', { class: 'data', id: 'jobs-table' },
    el('thead', {}, el('tr', {},
      ['name', 'status', 'progress', 'simulated', 'ETA', 'grid', 'throughput', 'created', 'study', ''].map((h) => el('th', { text: h })))),
    body);
  view.append(
    el('div', { class: 'page-head' }, el('h1', { text: 'Jobs' }), el('label', {}, 'Show ', filterSelect), counts,
      el('span', { class: 'spacer' }), el('a', { class: 'button primary', href: '#/new/job' }, 'New job')),
    el('div', { class: 'card' }, el('div', { class: 'table-wrap' }, table), el('div', { class: 'controls' }, newer, older)));

  let active = false;
  async function refresh() {
    const cursor = cursors[cursors.length - 1];
    const q = new URLSearchParams({ limit: String(PAGE) });
    if (filter) q.set('status', filter);
    if (cursor) q.set('cursor', cursor);
    const doc = await getJSON(`/jobs?${q}`);
    const nextLink = (doc.links || []).find((l) => l.rel === 'next');
    next = nextLink ? new URL(nextLink.href, location.origin).searchParams.get('cursor') : null;
    older.disabled = !next;
    newer.disabled = cursors.length <= 1;
    const names = await scenarios(doc.jobs.map((j) => j.jobID));
    active = doc.jobs.some((j) => ACTIVE.has(j.status));
    const running = doc.jobs.filter((j) => j.status === 'running').length;
    const queued = doc.jobs.filter((j) => j.status === 'accepted').length;
    counts.textContent = `${doc.jobs.length} shown${running ? ` · ${running} running` : ''}${queued ? ` · ${queued} queued` : ''}`;
    body.replaceChildren(...doc.jobs.map((job) => jobRow(job, names[job.jobID], () => poller.kick())));
    if (!doc.jobs.length) body.append(el('tr', {}, el('td', { colspan: 10, class: 'muted' }, 'No jobs yet. ', el('a', { href: '#/new/job' }, 'Submit one.'))));
  }

  const poller = new Poller(refresh, () => (active ? 2000 : 8000)).start();
  return { dispose: () => poller.stop() };
}

function jobRow(job, scenario, changed) {
  const link = el('a', { href: `#/jobs/${job.jobID}`, class: 'job-name' }, jobName(job, scenario));
  const study = job.study ? el('a', { href: `#/studies/${job.study.studyID}` }, `${shortId(job.study.studyID)} #${job.study.index}`) : '';
  const dismiss = ACTIVE.has(job.status)
    ? el('button', {
      type: 'button', class: 'small danger', title: 'cancel this job',
      onclick: async () => {
        if (!confirm(`Dismiss job ${jobName(job, scenario)}? It stops within a second.`)) return;
        try { await del(`/jobs/${job.jobID}`); } catch (e) { if (!(e instanceof ApiError && e.status === 401)) reportError(e); }
        changed();
      },
    }, 'dismiss')
    : '';
  return el('tr', { 'data-job-id': job.jobID, 'data-status': job.status },
    el('td', {}, link, scenarioBeside(job, scenario), el('div', { class: 'muted small mono', text: shortId(job.jobID) })),
    el('td', {}, statusBadge(job.status)),
    el('td', {}, progressBar(job.progress, job.status)),
    el('td', { class: 'num', text: `${fmt(job.simulated_time_s)} / ${fmt(job.end_time_s)} s` }),
    el('td', { text: etaText(job) }),
    el('td', { class: 'num', text: gridOf(scenario) }),
    el('td', { class: 'num', text: job.cell_steps_per_s ? `${fmt(job.cell_steps_per_s / 1e6, 3)} M cell-steps/s` : '—' }),
    el('td', { text: fmtTime(job.created) }),
    el('td', {}, study),
    el('td', {}, dismiss));
}
