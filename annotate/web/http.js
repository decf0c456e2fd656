// The annotator's JSON API client: forwards the page's ?token= and ?who= (as X-Mogra-User, the
// author the server logs edits under and whose batches Ctrl+Z undoes); errors are ApiError.
const params = new URLSearchParams(location.search);
export const token = params.get('token');
export const author = params.get('who');

export class ApiError extends Error {
  constructor(status, body) { super(body.error || `HTTP ${status}`); this.status = status; this.body = body; }
}

function headers(extra = {}) {
  const h = { ...extra };
  if (token) h.Authorization = `Bearer ${token}`;
  if (author) h['X-Mogra-User'] = author;
  return h;
}

export async function api(method, path, body) {
  const res = await fetch(path, {
    method,
    headers: headers(body === undefined ? {} : { 'Content-Type': 'application/json' }),
    body: body === undefined ? undefined : JSON.stringify(body),
  });
  const text = await res.text();
  let data = {};
  try { data = text ? JSON.parse(text) : {}; } catch { data = { error: text }; }
  if (!res.ok) throw new ApiError(res.status, data);
  return data;
}

// Bytes [lo, hi] of a take's global joint positions (float32, frame-major).
export async function fetchPositions(takeId, lo, hi) {
  const res = await fetch(`/api/takes/${takeId}/frames`, { headers: headers({ Range: `bytes=${lo}-${hi}` }) });
  if (res.status !== 206 && res.status !== 200) throw new Error(`frames: HTTP ${res.status}`);
  return new Float32Array(await res.arrayBuffer());
}
