// The studies list: live status, progress bars, member counts and ETA. Without the studies
// API on this server it says so and asks nothing.

import { getJSONOr404 } from './api.js';
import { el, fmtDuration, fmtTime, statusBadge, progressBar, Poller, ACTIVE, shortId } from './util.js';

export function unavailable(view) {
  view.append(el('div', { class: 'notice', id: 'studies-unavailable' },
    'Studies unavailable: this server does not offer the studies API (GET /studies answered 404). Jobs work as usual.'));
}

export function countsText(counts) {
  if (!counts) return '';
  const order = [['successful', 'done'], ['running', 'running'], ['accepted', 'queued'], ['failed', 'failed'], ['dismissed', 'dismissed']];
  return order.filter(([k]) => counts[k]).map(([k, label]) => `${counts[k]} ${label}`).join(' · ') || 'no members';
}

export function studyEta(study) {
  if (!ACTIVE.has(study.status)) return study.status === 'successful' ? 'done' : '—';
  return study.eta_s === null || study.eta_s === undefined ? 'estimating…' : fmtDuration(study.eta_s);
}

export async function studiesPage(view, { config }) {
  view.dataset.title = 'Studies';
  view.append(el('div', { class: 'page-head' }, el('h1', { text: 'Studies' }), el('span', { class: 'spacer' }),
    config.studies ? el('a', { class: 'button primary', href: '#/new/study' }, 'New study') : null));
  if (!config.studies) {
    unavailable(view);
    return null;
  }
  const body = el('tbody');
  const table = el('table', { class: 'data', id: 'studies-table' },
    el('thead', {}, el('tr', {}, ['name', 'status', 'progress', 'members', 'parameters', 'ETA', 'created'].map((h) => el('th', { text: h })))), body);
  const card = el('div', { class: 'card' }, el('div', { class: 'table-wrap' }, table));
  view.append(card);
  let active = false;
  const poller = new Poller(async () => {
    const doc = await getJSONOr404('/studies?limit=50');
    if (!doc) {
      card.remove();
      unavailable(view);
      poller.stop();
      return;
    }
    const studies = doc.studies || [];
    active = studies.some((s) => ACTIVE.has(s.status));
    body.replaceChildren(...studies.map((s) => el('tr', { 'data-study-id': s.studyID, 'data-status': s.status },
      el('td', {}, el('a', { href: `#/studies/${s.studyID}` }, s.name || shortId(s.studyID)), el('div', { class: 'muted small mono', text: shortId(s.studyID) })),
      el('td', {}, statusBadge(s.status)),
      el('td', {}, progressBar(s.progress, s.status)),
      el('td', { text: countsText(s.counts) }),
      el('td', { class: 'mono small', text: (s.parameters || []).join(', ') }),
      el('td', { text: studyEta(s) }),
      el('td', { text: fmtTime(s.created) }))));
    if (!studies.length) body.append(el('tr', {}, el('td', { colspan: 7, class: 'muted' }, 'No studies yet. ', el('a', { href: '#/new/study' }, 'Start one.'))));
  }, () => (active ? 2000 : 8000)).start();
  return { dispose: () => poller.stop() };
}
