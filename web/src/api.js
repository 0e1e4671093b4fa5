// The studio's HTTP API (docs/studio.md) as promises. Every failure becomes an ApiError whose
// message is the server's `{"error": ...}` text when there is one, so callers can show it as is.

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
 * One JSON request. `body` (optional) is sent as JSON; `token` (optional) as a bearer token.
 * Resolves to the parsed reply; rejects with an ApiError.
 */
export async function request(method, path, body, { token } = {}) {
  const headers = {};
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  if (token) headers.Authorization = `Bearer ${token}`;
  let response;
  try {
    response = await fetch(path, {
      method,
      headers,
      body: body === undefined ? undefined : JSON.stringify(body),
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
  createSession: (project) => request('POST', '/api/sessions', { project }),
  session: (s) => request('GET', `/api/sessions/${enc(s)}`),
  slider: (s, environment, feature, value) =>
    request('POST', `/api/sessions/${enc(s)}/events`, { type: 'slider', environment, feature, value }),
  run: (s, environment, weights) => request('POST', `/api/sessions/${enc(s)}/run`, { environment, weights }),
  combine: (s, method) => request('POST', `/api/sessions/${enc(s)}/combine`, { method }),
  job: (id) => request('GET', `/api/jobs/${enc(id)}`),
  exportSession: (s) => request('GET', `/api/sessions/${enc(s)}/export`),
  importDocument: (s, doc) => request('POST', `/api/sessions/${enc(s)}/import`, doc),
};
