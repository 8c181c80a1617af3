// The service's HTTP API as the dashboard uses it: JSON reads, writes with the bearer token
// (asked for once, kept in sessionStorage, retried after a 401), raw float32 fields with
// their grid headers, and downloads that need an Accept header. A stored token goes with
// reads too (with CHUTEFLOW_TOKENS_FILE every read needs one; a 401 asks for it); a 403 (a
// reader's token used to write) is reported as such.

const TOKEN_KEY = 'chuteflow-token';

/** A non-2xx answer: `status`, and the problem+json document when there is one. */
export class ApiError extends Error {
  constructor(status, problem, url) {
    const said = problem && (problem.detail || problem.title);
    const text = status === 403
      ? `Not allowed with this token (HTTP 403)${said ? `: ${said}` : ''}. Use a submitter's or admin's token.`
      : said ? `${said} (HTTP ${status})` : `HTTP ${status} for ${url}`;
    super(text);
    this.status = status;
    this.problem = problem || {};
    this.url = url;
  }
}

async function problemOf(response) {
  const type = response.headers.get('content-type') || '';
  if (type.includes('json')) {
    try { return await response.json(); } catch { return null; }
  }
  return null;
}

/** A read, with the stored token if any; a 401 asks for the token once and retries. */
async function request(url, options = {}) {
  for (let attempt = 0; ; attempt += 1) {
    const headers = { ...(options.headers || {}) };
    const token = storedToken();
    if (token) headers.Authorization = `Bearer ${token}`;
    const response = await fetch(url, { cache: 'no-store', ...options, headers });
    if (response.status === 401 && attempt === 0 && await askTokenOnce('This server requires a bearer token to read jobs (401).')) continue;
    if (!response.ok && response.status !== 304) throw new ApiError(response.status, await problemOf(response), url);
    return response;
  }
}

let pendingAsk = null;
/** One token dialog for the reads that answer 401 at the same time. */
function askTokenOnce(reason) {
  if (!pendingAsk) pendingAsk = askToken(reason).finally(() => { pendingAsk = null; });
  return pendingAsk;
}

export async function getJSON(url) {
  const response = await request(url, { headers: { Accept: 'application/json' } });
  return response.json();
}

/** GET that answers null on 404 (a resource that is not there yet, or an API that is absent). */
export async function getJSONOr404(url) {
  try {
    return await getJSON(url);
  } catch (e) {
    if (e instanceof ApiError && e.status === 404) return null;
    throw e;
  }
}

export function storedToken() {
  return sessionStorage.getItem(TOKEN_KEY) || '';
}

/** Opens the token dialog; resolves with the token, or null when cancelled. */
export function askToken(reason) {
  const dialog = document.getElementById('token-dialog');
  const input = document.getElementById('token-input');
  const note = document.getElementById('token-reason');
  note.textContent = reason || 'This server requires a bearer token to create and dismiss jobs.';
  input.value = storedToken();
  return new Promise((resolve) => {
    const enter = (e) => {
      if (e.key === 'Enter') { e.preventDefault(); dialog.close('ok'); }
    };
    input.addEventListener('keydown', enter);
    const done = () => {
      dialog.removeEventListener('close', done);
      input.removeEventListener('keydown', enter);
      if (dialog.returnValue === 'ok' && input.value.trim()) {
        sessionStorage.setItem(TOKEN_KEY, input.value.trim());
        resolve(input.value.trim());
      } else {
        resolve(null);
      }
    };
    dialog.addEventListener('close', done);
    dialog.returnValue = '';
    dialog.showModal();
    input.focus();
  });
}

let configPromise = null;
/** The dashboard's view of the server (`/dashboard/api/config`), fetched once. */
export function config() {
  if (!configPromise) configPromise = getJSON('/dashboard/api/config');
  return configPromise;
}

/**
 * A write (POST or DELETE). A stored token is always sent. With `askFirst` and a server
 * that requires a token, the token dialog opens before the first write; a 401 opens it
 * (unless `interactive` is false) and the request is retried once with the new token.
 * Resolves with `{status, headers, body}`.
 */
export async function write(method, url, body, { askFirst = true, interactive = true } = {}) {
  const cfg = await config().catch(() => ({}));
  let token = storedToken();
  if (askFirst && interactive && cfg.token_required && !token) {
    token = await askToken();
    if (!token) throw new ApiError(401, { detail: 'a bearer token is needed to do this' }, url);
  }
  for (let attempt = 0; ; attempt += 1) {
    const headers = { Accept: 'application/json' };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    if (token) headers.Authorization = `Bearer ${token}`;
    const response = await fetch(url, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
    if (response.status === 401 && attempt === 0 && interactive) {
      token = await askToken('The server refused the token (401). Enter the bearer token to retry.');
      if (token) continue;
    }
    const parsed = await problemOf(response);
    if (!response.ok) throw new ApiError(response.status, parsed, url);
    return { status: response.status, headers: response.headers, body: parsed };
  }
}

export const postJSON = (url, body) => write('POST', url, body);
export const del = (url) => write('DELETE', url);
/** A dry run: needs no token (asked for only if the server answers 401). */
export const check = (url, body) => write('POST', url, body, { askFirst: false });
/** A dry run in the background: never opens the token dialog. */
export const quietCheck = (url, body) => write('POST', url, body, { interactive: false });

const fieldCache = new Map();
const FIELD_CACHE_SIZE = 48;

/**
 * A stored field as raw float32: `{data, rows, cols, dx, dy, x0, y0}` (x0, y0: centre of
 * cell (0, 0) in metres; row j is y, column i is x). Finished snapshots and deposits never
 * change, so they are cached (a few dozen, least recently used dropped).
 */
export async function getField(url) {
  if (fieldCache.has(url)) {
    const hit = fieldCache.get(url);
    fieldCache.delete(url);
    fieldCache.set(url, hit);
    return hit;
  }
  const promise = (async () => {
    const response = await request(url, { headers: { Accept: 'application/octet-stream' } });
    const pair = (name) => (response.headers.get(name) || '').split(',').map(Number);
    const [rows, cols] = pair('x-array-shape');
    const [dx, dy] = pair('x-grid-spacing');
    const [x0, y0] = pair('x-grid-origin');
    const data = new Float32Array(await response.arrayBuffer());
    if (!(rows > 0 && cols > 0) || data.length !== rows * cols) throw new Error(`field ${url}: ${data.length} values for shape ${rows} × ${cols}`);
    return { data, rows, cols, dx, dy, x0, y0 };
  })();
  fieldCache.set(url, promise);
  promise.catch(() => fieldCache.delete(url));
  while (fieldCache.size > FIELD_CACHE_SIZE) fieldCache.delete(fieldCache.keys().next().value);
  return promise;
}

/** Downloads `url` as `filename`, asking for `accept` (links cannot set Accept headers). */
export async function download(url, accept, filename) {
  const response = await request(url, { headers: { Accept: accept } });
  const blob = await response.blob();
  saveBlob(blob, filename);
}

export function saveBlob(blob, filename) {
  const href = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = href;
  a.download = filename;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(href), 10000);
}

const scenarioCache = new Map();
const grainFreeCache = new Map();

/** The stored scenarios of jobs by id (one request for all the missing ones). */
export async function scenarios(ids) {
  const missing = [...new Set(ids)].filter((id) => id && !scenarioCache.has(id));
  for (let k = 0; k < missing.length; k += 100) {
    const chunk = missing.slice(k, k + 100);
    const doc = await getJSON(`/dashboard/api/scenarios?ids=${chunk.join(',')}`);
    for (const id of chunk) {
      scenarioCache.set(id, doc.scenarios[id] || null);
      grainFreeCache.set(id, (doc.grain_free_below_m || {})[id] || null);
    }
  }
  return Object.fromEntries(ids.map((id) => [id, scenarioCache.get(id) || null]));
}

/**
 * The server's grain-free threshold of a job (m): one grain diameter of its material, as its
 * PNG figures draw it; null before `scenarios([id])` has loaded it or when it is unknown.
 */
export function grainFreeBelow(id) {
  return grainFreeCache.get(id) || null;
}

/** The legend's words for cells below `threshold` (m; null: unknown, none are marked). */
export function grainFreeNote(threshold) {
  if (!threshold) return 'threshold unknown';
  return `h < ${Number((threshold * 1000).toPrecision(3))} mm, one grain`;
}

