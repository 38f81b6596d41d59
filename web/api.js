// The REST client: the Bearer token from sessionStorage, problem+json
// errors as ApiError, frames as blob: URLs, and the event stream read with
// fetch (EventSource cannot send the Authorization header).

const TOKEN_KEY = 'kenning.token';

export function token() {
  return sessionStorage.getItem(TOKEN_KEY) || '';
}

export function setToken(value) {
  if (value) sessionStorage.setItem(TOKEN_KEY, value);
  else sessionStorage.removeItem(TOKEN_KEY);
}

// An API error carrying the RFC 9457 problem: `detail` is what a person reads.
export class ApiError extends Error {
  constructor(status, problem) {
    const p = problem || {};
    super(p.detail || p.title || `HTTP ${status}`);
    this.status = status;
    this.problem = p;
    this.type = p.type || '';
  }
}

function headers(extra) {
  const h = new Headers(extra || {});
  const t = token();
  if (t) h.set('Authorization', `Bearer ${t}`);
  return h;
}

async function problemOf(response) {
  const text = await response.text().catch(() => '');
  try {
    const body = JSON.parse(text);
    if (body && typeof body === 'object') return body;
  } catch (_) { /* not JSON */ }
  return {title: response.statusText, status: response.status,
    detail: text ? text.slice(0, 300) : `HTTP ${response.status} ${response.statusText}`};
}

export async function request(method, path, body, extraHeaders) {
  const init = {method, headers: headers(extraHeaders), cache: 'no-store'};
  if (body !== undefined) {
    init.headers.set('Content-Type', 'application/json');
    init.body = JSON.stringify(body);
  }
  let response;
  try {
    response = await fetch(path, init);
  } catch (e) {
    throw new ApiError(0, {title: 'network error',
      detail: `the server did not answer (${e.message}); is kenning serve running?`});
  }
  if (!response.ok) throw new ApiError(response.status, await problemOf(response));
  if (response.status === 204) return null;
  const type = response.headers.get('Content-Type') || '';
  return type.includes('json') ? response.json() : response.text();
}

export const get = (path) => request('GET', path);
export const post = (path, body) => request('POST', path, body);
export const put = (path, body) => request('PUT', path, body);
export const del = (path) => request('DELETE', path);

// Query string from an object, skipping empty values.
export function query(params) {
  const q = new URLSearchParams();
  for (const [k, v] of Object.entries(params)) {
    if (v !== undefined && v !== null && v !== '') q.set(k, String(v));
  }
  const s = q.toString();
  return s ? `?${s}` : '';
}

// Fetches a protected binary (a frame, an export) as a Blob.
export async function blob(path) {
  const response = await fetch(path, {headers: headers(), cache: 'no-store'});
  if (!response.ok) throw new ApiError(response.status, await problemOf(response));
  return response.blob();
}

// Object URLs handed out per owner, so a view can revoke its own on re-render.
const urls = new Map();
export async function frameUrl(path, owner = 'default') {
  const url = URL.createObjectURL(await blob(path));
  if (!urls.has(owner)) urls.set(owner, []);
  urls.get(owner).push(url);
  return url;
}
export function revokeFrames(owner = 'default') {
  for (const url of urls.get(owner) || []) URL.revokeObjectURL(url);
  urls.delete(owner);
}

// Reads GET /v1/events as text/event-stream and calls onEvent(name, data)
// for each event. Reconnects with backoff until stop() is called;
// onState('open'|'retrying'|'closed', detail) reports the connection.
export function openEvents(onEvent, onState = () => {}) {
  let stopped = false;
  let controller = null;
  let delay = 500;

  async function run() {
    while (!stopped) {
      controller = new AbortController();
      try {
        const response = await fetch('/v1/events', {headers: headers(
            {Accept: 'text/event-stream'}), signal: controller.signal, cache: 'no-store'});
        if (!response.ok) {
          const p = await problemOf(response);
          if (response.status === 401 || response.status === 403) {
            onState('closed', p.detail || `HTTP ${response.status}`);
            return;
          }
          throw new Error(p.detail || `HTTP ${response.status}`);
        }
        onState('open', '');
        delay = 500;
        await readStream(response.body, onEvent);
        if (!stopped) onState('retrying', 'the event stream ended');
      } catch (e) {
        if (stopped) return;
        onState('retrying', e.message);
      }
      await new Promise((r) => setTimeout(r, delay));
      delay = Math.min(delay * 2, 10000);
    }
  }
  run();
  return {stop() { stopped = true; if (controller) controller.abort(); onState('closed', ''); }};
}

async function readStream(body, onEvent) {
  const reader = body.pipeThrough(new TextDecoderStream()).getReader();
  let buffer = '';
  let name = 'message';
  let data = [];
  for (;;) {
    const {value, done} = await reader.read();
    if (done) return;
    buffer += value;
    let nl;
    while ((nl = buffer.search(/\r\n|\r|\n/)) >= 0) {
      const line = buffer.slice(0, nl);
      buffer = buffer.slice(nl + (buffer.startsWith('\r\n', nl) ? 2 : 1));
      if (line === '') {
        if (data.length) dispatch(onEvent, name, data.join('\n'));
        name = 'message';
        data = [];
      } else if (line.startsWith(':')) {
        // keep-alive comment
      } else {
        const colon = line.indexOf(':');
        const key = colon < 0 ? line : line.slice(0, colon);
        let val = colon < 0 ? '' : line.slice(colon + 1);
        if (val.startsWith(' ')) val = val.slice(1);
        if (key === 'event') name = val;
        else if (key === 'data') data.push(val);
      }
    }
  }
}

function dispatch(onEvent, name, text) {
  let data = text;
  try { data = JSON.parse(text); } catch (_) { /* leave as text */ }
  try { onEvent(name, data); } catch (e) { console.warn('event handler failed', e); }
}
