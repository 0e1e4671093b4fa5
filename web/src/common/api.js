// The studio's HTTP API (docs/studio.md) as promises, for all three pages. Every failure
// becomes an ApiError whose message is the server's `{"error": ...}` text when there is one,
// so callers can show it as is.

/** A failed API call: `status` is the HTTP status (0 when the server did not answer). */
export class ApiError extends Error {
  constructor(status, message, path) {
    super(message);
    this.name = 'ApiError';
    this.status = status;
    this.path = path;
  }
}

/**
 * One JSON request. `body` (optional) is sent as JSON; `token` (optional) as a bearer token;
 * `keepalive` lets it outlive the page. Resolves to the parsed reply; rejects with an ApiError.
 */
export async function request(method, path, body, { token, keepalive } = {}) {
  const headers = {};
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  if (token) headers.Authorization = `Bearer ${token}`;
  let response;
  try {
    response = await fetch(path, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
      keepalive,
    });
  } catch (e) {
    throw new ApiError(0, `The studio server did not answer (${e.message}). Is \`ird studio\` still running?`, path);
  }
  const text = await response.text();
  let data = null;
  if (text) {
    try {
      data = JSON.parse(text);
    } catch {
      data = undefined;
    }
  }
  if (!response.ok) {
    const message = data && typeof data.error === 'string'
      ? data.error
      : `${method} ${path}: HTTP ${response.status} ${response.statusText}`.trim();
    throw new ApiError(response.status, message, path);
  }
  if (data === undefined) throw new ApiError(response.status, `${method} ${path}: the reply is not JSON`, path);
  return data;
}

const enc = encodeURIComponent;

/** The designer's routes. `s` is a session token, `environment` a name or null (joint). */
export const api = {
  projects: () => request('GET', '/api/projects'),
  project: (id) => request('GET', `/api/projects/${enc(id)}`),
  /** The plans of `weights` in every training environment of a project (the goal; no session). */
  goal: (project, weights) => request('POST', `/api/projects/${enc(project)}/plan`, { weights }),
  createSession: (project) => request('POST', '/api/sessions', { project }),
  session: (s) => request('GET', `/api/sessions/${enc(s)}`),
  slider: (s, environment, feature, value) =>
    request('POST', `/api/sessions/${enc(s)}/events`, { type: 'slider', environment, feature, value }),
  run: (s, environment, weights) => request('POST', `/api/sessions/${enc(s)}/run`, { environment, weights }),
  /** `mode`: "independent" or "joint" (IRD-augmented). */
  combine: (s, mode) => request('POST', `/api/sessions/${enc(s)}/combine`, { mode }),
  /** A job's state; with `wait` (seconds, ≤ 5) the server answers once it is done, or after that. */
  job: (id, wait) => request('GET', `/api/jobs/${enc(id)}${wait ? `?wait=${wait}` : ''}`),
  exportSession: (s) => request('GET', `/api/sessions/${enc(s)}/export`),
  importDocument: (s, doc) => request('POST', `/api/sessions/${enc(s)}/import`, doc),
};

/** The admin's routes, every call with the admin token `token()`. */
export function adminApi(token) {
  const call = (method, path, body) => request(method, path, body, { token: token() });
  // A file download: downloads need the bearer header, so the reply is fetched as a Blob.
  async function file(path) {
    let r;
    try {
      r = await fetch(path, { headers: { Authorization: `Bearer ${token()}` } });
    } catch (e) {
      throw new ApiError(0, `The studio server did not answer (${e.message}).`, path);
    }
    if (!r.ok) {
      let message = `HTTP ${r.status}`;
      try {
        message = (await r.json()).error ?? message;
      } catch { /* not JSON */ }
      throw new ApiError(r.status, message, path);
    }
    return r.blob();
  }
  return {
    projects: () => request('GET', '/api/projects'),
    project: (id) => request('GET', `/api/projects/${enc(id)}`),
    studies: () => call('GET', '/api/admin/studies'),
    study: (id) => call('GET', `/api/admin/studies/${enc(id)}`),
    createStudy: (body) => call('POST', '/api/admin/studies', body),
    addParticipants: (id, count) => call('POST', `/api/admin/studies/${enc(id)}/participants`, { count }),
    /** The export as a Blob (`format`: "csv" or "json"), for a download. */
    exportFile: (id, format) => file(`/api/admin/studies/${enc(id)}/export?format=${enc(format)}`),
    /** The results per participant and, once enough are complete, the analysis and figures. */
    analysis: (id) => call('GET', `/api/admin/studies/${enc(id)}/analysis`),
    /** The analysis report (report.html) as a Blob, for a download. */
    reportFile: (id) => file(`/api/admin/studies/${enc(id)}/report`),
  };
}

/** A participant's routes; `token` is the link's capability. */
export function studyApi(token) {
  const base = `/api/study/${enc(token)}`;
  return {
    state: () => request('GET', base),
    /** `consent`: the participant agreed to the study's consent text. */
    start: (consent = false) => request('POST', `${base}/start`, consent ? { consent: true } : {}),
    slider: (environment, feature, value, { keepalive } = {}) =>
      request('POST', `${base}/events`, { type: 'slider', environment, feature, value }, { keepalive }),
    run: (environment, weights) => request('POST', `${base}/run`, weights ? { environment, weights } : { environment }),
    submit: (body) => request('POST', `${base}/submit`, body),
    questionnaire: (body) => request('POST', `${base}/questionnaire`, body),
  };
}
