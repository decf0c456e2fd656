// The annotator's JSON API client: forwards the page's ?token=, ?who= (as X-Mogra-User, the
// author the server logs edits under and whose batches Ctrl+Z undoes) and ?track= (as
// X-Mogra-Track, the label track the page reads and edits); errors are ApiError.
const params = new URLSearchParams(location.search);
export const token = params.get('token');
export const author = params.get('who');
export const track = params.get('track');

export class ApiError extends Error {
  constructor(status, body) { super(body.error || `HTTP ${status}`); this.status = status; this.body = body; }
}

function headers(extra = {}, trackName = track) {
  const h = { ...extra };
  if (token) h.Authorization = `Bearer ${token}`;
  if (author) h['X-Mogra-User'] = author;
  if (trackName) h['X-Mogra-Track'] = trackName;
  return h;
}

// `options.track`: read another label track than the page's (the compared annotator's clips).
export async function api(method, path, body, options = {}) {
  const res = await fetch(path, {
    method,
    headers: headers(body === undefined ? {} : { 'Content-Type': 'application/json' }, options.track ?? track),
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
