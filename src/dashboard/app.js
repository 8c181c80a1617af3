// The dashboard's entry point: hash routes under /dashboard, one page at a time (the page
// left behind stops its polling), and the server line in the header.

import { config } from './api.js';
import { clearBanner, reportError } from './util.js';
import { jobsPage } from './jobs_page.js';
import { jobPage } from './job_page.js';
import { studiesPage } from './studies_page.js';
import { studyPage } from './study_page.js';
import { jobForm, studyForm } from './forms.js';

const ROUTES = [
  [/^\/?$/, 'jobs', jobsPage],
  [/^\/jobs\/?$/, 'jobs', jobsPage],
  [/^\/jobs\/([^/]+)$/, 'jobs', jobPage],
  [/^\/studies\/?$/, 'studies', studiesPage],
  [/^\/studies\/([^/]+)$/, 'studies', studyPage],
  [/^\/new\/job$/, 'new-job', jobForm],
  [/^\/new\/study$/, 'new-study', studyForm],
];

let current = null;

async function route() {
  const hash = decodeURIComponent(location.hash.replace(/^#/, ''));
  const [path, query = ''] = hash.split('?');
  const params = Object.fromEntries(new URLSearchParams(query));
  if (current && current.dispose) current.dispose();
  current = null;
  clearBanner();
  const view = document.getElementById('view');
  view.replaceChildren();
  const match = ROUTES.map(([re, nav, page]) => [path.match(re), nav, page]).find(([m]) => m);
  for (const a of document.querySelectorAll('header nav a')) a.classList.toggle('active', match && a.dataset.nav === match[1]);
  if (!match) {
    view.append(Object.assign(document.createElement('p'), { textContent: `No page ${hash}.` }));
    return;
  }
  const [m, , page] = match;
  const cfg = await config();
  try {
    current = await page(view, { id: m[1], params, config: cfg });
  } catch (e) {
    reportError(e);
  }
  document.title = `${view.dataset.title || 'dashboard'} · chuteflow`;
}

async function start() {
  window.addEventListener('unhandledrejection', (e) => reportError(e.reason));
  try {
    const cfg = await config();
    const info = document.getElementById('server-info');
    const threads = `${cfg.workers} worker${cfg.workers === 1 ? '' : 's'} × ${cfg.solver_threads_per_job} solver thread${cfg.solver_threads_per_job === 1 ? '' : 's'}`;
    info.textContent = `v${cfg.version} · ${threads}${cfg.token_required ? ' · token required to submit' : ''}`;
  } catch (e) {
    reportError(e);
  }
  window.addEventListener('hashchange', route);
  route();
}

start();
