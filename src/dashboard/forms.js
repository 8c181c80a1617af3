// The submission forms. A job: an example or an earlier job's scenario, edited, checked
// with POST /scenarios/validate and submitted. A study: a base scenario and either vary axes
// (pointer + comma-separated values, combined as a grid or zipped) or a one-parameter search
// (study_search_form.js), checked with POST /studies/validate and submitted. 422 errors are
// shown at the offending field.

import { check, postJSON, scenarios, ApiError } from './api.js';
import { ScenarioEditor, validationSummary } from './scenario_form.js';
import { SearchFields } from './study_search_form.js';
import { el, fmt, warningsBox } from './util.js';

function exampleSelect(config, onPick) {
  const select = el('select', { 'aria-label': 'example scenario', id: 'example-select' },
    (config.examples || []).map((x) => el('option', { value: x.id, text: x.title })));
  const button = el('button', { type: 'button', onclick: () => onPick((config.examples || []).find((x) => x.id === select.value)) }, 'Start from this example');
  return el('div', { class: 'controls' }, el('label', {}, 'Example ', select), button);
}

async function startingScenario(config, params) {
  if (params.from) {
    const found = (await scenarios([params.from]))[params.from];
    if (found) return found;
  }
  const examples = config.examples || [];
  const pick = examples.find((x) => x.id === (params.example || 'tiny')) || examples[0];
  return pick ? JSON.parse(JSON.stringify(pick.scenario)) : {};
}

/** A result area: an OK box, or the errors, or a plain message. */
function outcome(box, kind, lines) {
  box.replaceChildren(el('div', { class: kind === 'ok' ? 'ok-box' : kind === 'error' ? 'notice field-error' : 'muted' }, lines.map((l) => el('div', { text: l }))));
}

/** Shows a failed check or submission: 422 at the fields, others as a message. */
function showFailure(e, box, place) {
  if (e instanceof ApiError && e.status === 422 && Array.isArray(e.problem.errors)) {
    place(e.problem.errors);
    outcome(box, 'error', [`The server found ${e.problem.errors.length} problem${e.problem.errors.length === 1 ? '' : 's'}; see the marked fields and the list beside the JSON.`]);
  } else if (e instanceof SyntaxError) {
    outcome(box, 'error', [`The JSON does not parse: ${e.message}`]);
  } else {
    outcome(box, 'error', [e.message]);
  }
}

export async function jobForm(view, { params, config }) {
  view.dataset.title = 'New job';
  const editor = new ScenarioEditor({ prefix: '/inputs', scenario: await startingScenario(config, params) });
  const result = el('div', { id: 'form-result' });
  const submit = el('button', { type: 'submit', class: 'primary', id: 'submit-job' }, 'Submit job');
  const checkButton = el('button', { type: 'button', id: 'check-job' }, 'Check (dry run)');
  const form = el('form', { class: 'card', id: 'job-form', novalidate: true },
    exampleSelect(config, (x) => { if (x) { editor.set(JSON.parse(JSON.stringify(x.scenario))); editor.clearErrors(); } }),
    editor.element,
    el('div', { class: 'controls' }, checkButton, submit, el('span', { class: 'muted small', text: config.token_required ? 'Submitting needs the bearer token (asked for once per tab).' : '' })),
    result);
  view.append(el('div', { class: 'page-head' }, el('h1', { text: 'New job' }),
    params.from ? el('span', { class: 'muted' }, 'from the scenario of job ', el('a', { href: `#/jobs/${params.from}` }, params.from.slice(0, 8))) : null), form);

  const body = () => ({ inputs: editor.value() });
  checkButton.addEventListener('click', async () => {
    editor.clearErrors();
    outcome(result, 'muted', ['Checking…']);
    try {
      const r = await check('/scenarios/validate', body());
      outcome(result, 'ok', ['The scenario is valid.', ...validationSummary(r.body)]);
    } catch (e) { showFailure(e, result, (errors) => editor.showErrors(errors)); }
  });
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    editor.clearErrors();
    submit.disabled = true;
    outcome(result, 'muted', ['Submitting…']);
    try {
      const r = await postJSON('/processes/obstacle-flow/execution', body());
      location.hash = `#/jobs/${r.body.jobID}`;
    } catch (e) {
      showFailure(e, result, (errors) => editor.showErrors(errors));
    } finally {
      submit.disabled = false;
    }
  });
  return null;
}

const POINTERS = ['/slope_deg', '/inflow/froude', '/obstacles/0/width_m', '/obstacles/0/length_m', '/obstacles/0/front_x_m',
  '/domain/cells_x', '/domain/cells_y', '/material/preset', '/schedule/end_time_s', '/numerics/max_time_step_s'];

/** '32, 34' → [32, 34]; tokens that are not JSON stay strings ('glass_beads'). */
export function parseValues(text) {
  return text.split(',').map((t) => t.trim()).filter((t) => t !== '').map((t) => {
    try { return JSON.parse(t); } catch { return t; }
  });
}

export async function studyForm(view, { params, config }) {
  view.dataset.title = 'New study';
  view.append(el('div', { class: 'page-head' }, el('h1', { text: 'New study' })));
  if (!config.studies) {
    view.append(el('div', { class: 'notice', id: 'studies-unavailable' }, 'Studies unavailable: this server does not offer the studies API (POST /studies).'));
    return null;
  }
  const base = await startingScenario(config, params);
  const editor = new ScenarioEditor({ prefix: '/base', scenario: base });
  const name = el('input', { type: 'text', value: `${base.name || 'study'} study`, 'data-pointer': '/name', size: 40, id: 'study-name' });
  const nameError = el('div', { class: 'field-error' });
  const combine = el('select', { 'data-pointer': '/combine', id: 'study-combine' }, el('option', { value: 'grid', text: 'grid (every combination)' }), el('option', { value: 'zip', text: 'zip (k-th value of each axis together)' }),
    el('option', { value: 'search', text: 'search (smallest value that meets a target)' }));
  const search = new SearchFields();
  const rowsBox = el('div', { id: 'vary-rows' });
  const count = el('span', { class: 'muted', id: 'member-count' });
  const datalist = el('datalist', { id: 'vary-pointers' }, POINTERS.map((p) => el('option', { value: p })));
  const rows = [];

  function addRow(pointer = '', values = '') {
    const p = el('input', { type: 'text', list: 'vary-pointers', value: pointer, placeholder: '/slope_deg', 'aria-label': 'JSON pointer into the base scenario', class: 'vary-pointer' });
    const v = el('input', { type: 'text', value: values, placeholder: '32, 34', 'aria-label': 'values, comma-separated', class: 'vary-values' });
    const row = { p, v, pe: el('div', { class: 'field-error' }), ve: el('div', { class: 'field-error' }) };
    row.element = el('div', { class: 'vary-row' }, el('div', {}, p, row.pe), el('div', {}, v, row.ve),
      el('button', { type: 'button', class: 'small', onclick: () => { rows.splice(rows.indexOf(row), 1); row.element.remove(); updateCount(); } }, 'remove'));
    p.addEventListener('input', updateCount);
    v.addEventListener('input', updateCount);
    rows.push(row);
    rowsBox.append(row.element);
    updateCount();
  }

  function updateCount() {
    const searching = combine.value === 'search';
    varyBox.hidden = searching;
    search.element.hidden = !searching;
    if (searching) { count.textContent = search.membersText(); return; }
    const lengths = rows.map((r) => parseValues(r.v.value).length);
    if (!lengths.length) { count.textContent = 'add at least one axis'; return; }
    count.textContent = combine.value === 'grid'
      ? `${lengths.join(' × ')} = ${lengths.reduce((a, b) => a * b, 1)} members`
      : lengths.every((n) => n === lengths[0]) ? `${lengths[0]} members` : 'zip needs axes of equal length';
  }
  combine.addEventListener('change', updateCount);
  for (const f of search.fields) f.addEventListener('input', updateCount);
  const varyBox = el('div', { id: 'vary-box' },
    el('p', { class: 'muted small', text: 'Each axis: a JSON pointer into the base scenario and its values, comma-separated. Numbers, true/false, null and words (glass_beads) are accepted.' }),
    rowsBox, el('button', { type: 'button', onclick: () => addRow() }, 'add axis'));
  addRow('/slope_deg', '34, 36');
  addRow('/obstacles/0/width_m', '0.06, 0.08');

  const result = el('div', { id: 'form-result' });
  const submit = el('button', { type: 'submit', class: 'primary', id: 'submit-study' }, 'Submit study');
  const checkButton = el('button', { type: 'button', id: 'check-study' }, 'Check (dry run)');
  const form = el('form', { class: 'card', id: 'study-form', novalidate: true },
    el('div', { class: 'controls' }, el('label', {}, 'Study name ', name), nameError),
    el('h3', { text: 'Vary' }),
    el('div', { class: 'controls' }, el('label', {}, 'Mode ', combine), count),
    varyBox, search.element, datalist,
    el('h3', { text: 'Base scenario' }),
    exampleSelect(config, (x) => { if (x) { editor.set(JSON.parse(JSON.stringify(x.scenario))); editor.clearErrors(); } }),
    editor.element,
    el('div', { class: 'controls' }, checkButton, submit),
    result);
  view.append(form);

  const body = () => (combine.value === 'search'
    ? { name: name.value, base: editor.value(), search: search.value() }
    : {
      name: name.value,
      base: editor.value(),
      vary: rows.map((r) => ({ pointer: r.p.value.trim(), values: parseValues(r.v.value) })),
      combine: combine.value,
    });
  function clear() {
    editor.clearErrors();
    name.classList.remove('invalid');
    combine.classList.remove('invalid');
    nameError.textContent = '';
    search.clear();
    for (const r of rows) { for (const x of [r.p, r.v]) x.classList.remove('invalid'); r.pe.textContent = ''; r.ve.textContent = ''; }
  }
  function place(errors) {
    editor.showErrors(errors);
    search.place(errors);
    for (const { pointer, reason } of errors) {
      const m = pointer.match(/^\/vary\/(\d+)(?:\/(pointer|values)(?:\/(\d+))?)?/);
      if (pointer === '/name') { name.classList.add('invalid'); nameError.textContent = reason; }
      else if (pointer === '/combine') combine.classList.add('invalid');
      else if (m && rows[Number(m[1])]) {
        const r = rows[Number(m[1])];
        const onPointer = m[2] === 'pointer';
        const input = onPointer ? r.p : r.v;
        const note = onPointer ? r.pe : r.ve;
        input.classList.add('invalid');
        const text = m[3] !== undefined ? `value ${Number(m[3]) + 1} (${fmt(body().vary[Number(m[1])].values[Number(m[3])])}): ${reason}` : reason;
        note.textContent = note.textContent ? `${note.textContent}; ${text}` : text;
      }
    }
  }
  checkButton.addEventListener('click', async () => {
    clear();
    outcome(result, 'muted', ['Checking…']);
    try {
      const r = await check('/studies/validate', body());
      const cost = r.body.cost || {};
      const time = cost.estimated_seconds !== undefined ? `${fmt(cost.estimated_seconds)} s` : JSON.stringify(cost);
      outcome(result, 'ok', combine.value === 'search'
        ? [`The search is valid: the ends of its range first (${r.body.members} members), then bisection; ${search.membersText()}.`,
          `Estimated solver time of the ends on this server: ${time}.`]
        : [`The study is valid: ${r.body.members} members.`, `Estimated solver time on this server: ${time}.`]);
      result.append(warningsBox(r.body.warnings));
    } catch (e) { showFailure(e, result, place); }
  });
  form.addEventListener('submit', async (event) => {
    event.preventDefault();
    clear();
    submit.disabled = true;
    outcome(result, 'muted', ['Submitting…']);
    try {
      const r = await postJSON('/studies', body());
      const loc = r.headers.get('location');
      location.hash = `#/studies/${(r.body && r.body.studyID) || (loc || '').split('/').pop()}`;
    } catch (e) {
      if (e instanceof ApiError && e.status === 404) outcome(result, 'error', ['Studies unavailable on this server (POST /studies answered 404).']);
      else showFailure(e, result, place);
    } finally {
      submit.disabled = false;
    }
  });
  return { dispose: () => {} };
}

