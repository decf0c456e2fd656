// Agreement with a second annotator (?compare=NAME, beside ?track=): the summary from
// GET /api/agreement (kappa, boundaries, counts), the compared track's clips drawn in a strip under
// this track's on the timeline, and the list of disagreements, opened one by one (D, Shift+D),
// ready to fix: the take is opened and the range brought into view; where this track has a clip
// there it is selected (a palette key relabels it), where this track has none the range is marked
// in to out (a palette key creates the missing clip). L loops either.
import { api, track } from './http.js';
import { S, $, hooks } from './state.js';
import { seek, select } from './navigate.js';
import { ensureVisible, drawClipBlock, fx } from './timeline.js';

const params = new URLSearchParams(location.search);
export const compare = params.get('compare');
const A = { report: null, index: -1, clips: [], takeId: null };
window.__agreement = A;  // for the end-to-end tests

const enc = encodeURIComponent;
const takeNumber = (ref) => Number(String(ref).replace(/^take:/, ''));
const label = (symbol) => symbol ?? '(unlabelled)';
const fixed = (v, d = 3) => (v == null ? 'undefined' : v.toFixed(d));
const mine = () => track || S.info.track;

// The compared track's clips of the open take.
export async function refreshCompared(takeId) {
  A.clips = await api('GET', `/api/takes/${takeId}/clips`, undefined, { track: compare });
  A.takeId = takeId;
}

export async function loadAgreement() {
  if (!compare) return;
  $('agreement-next').onclick = (e) => { e.currentTarget.blur(); stepDisagreement(1); };
  $('agreement-prev').onclick = (e) => { e.currentTarget.blur(); stepDisagreement(-1); };
  $('agreement').classList.remove('hidden');
  hooks.drawOverlay = drawCompared;
  // An edit changes the agreement: after hooks.refresh reloads the take's clips, the report too.
  const refresh = hooks.refresh;
  hooks.refresh = async () => { await refresh(); await refreshAgreement(); };
  await refreshAgreement();
}

async function refreshAgreement() {
  A.report = await api('GET', `/api/agreement?who=${enc(mine())}&who=${enc(compare)}`);
  if (A.index >= A.report.disagreements.length) A.index = A.report.disagreements.length - 1;
  render();
}

function render() {
  const r = A.report;
  if (!r) return;
  const o = r.overall, b = r.boundaries;
  $('agreement-tracks').textContent = `A ${r.a} · B ${r.b}`;
  $('agreement-summary').textContent =
    `kappa ${fixed(o.kappa)} over ${o.frames} frames of ${r.takes.length} take(s)` +
    (o.kappa == null ? ` (${o.kappa_undefined})` : ` (${o.agreed_frames} agree)`) +
    `; boundaries: ${b.matched} matched within ${b.tolerance_frames}, mean ${fixed(b.mean_frames, 1)}, ` +
    `p90 ${b.p90_frames ?? '–'} frames, unmatched A ${b.unmatched_a} B ${b.unmatched_b}`;
  const rows = r.categories.map((c) => {
    const tr = document.createElement('tr');
    for (const text of [label(c.symbol), c.frames_a, c.frames_b, c.frames_both, fixed(c.kappa, 2)]) {
      const td = document.createElement('td'); td.textContent = String(text); tr.append(td);
    }
    if (c.kappa == null) tr.title = `kappa undefined: ${c.kappa_undefined}`;
    return tr;
  });
  $('agreement-categories').replaceChildren(...rows);
  const n = r.disagreements.length;
  const d = r.disagreements[A.index];
  $('agreement-current').textContent = n === 0 ? 'no disagreements'
    : d ? `${A.index + 1} / ${n}: ${d.take} [${d.first}, ${d.end}) · A ${label(d.a)} · B ${label(d.b)}`
      : `${n} disagreement(s), ${r.disagreement_frames} frames: D opens the next`;
  document.body.dataset.disagreements = String(n);
  document.body.dataset.disagreement = String(A.index);
}

export async function stepDisagreement(direction) {
  if (!A.report || !A.report.disagreements.length) return;
  const list = A.report.disagreements, n = list.length;
  A.index = A.index < 0 ? (direction > 0 ? 0 : n - 1) : (A.index + direction + n) % n;
  const d = list[A.index];
  const id = takeNumber(d.take);
  if (!S.take || S.take.id !== id) await hooks.openTake(id);
  const pad = Math.max(30, (d.end - d.first) * 2);
  ensureVisible(Math.max(0, d.first - pad), Math.min(S.take.frames, d.end + pad));
  // This track's side of it: its clip there (A's label), or nothing there yet.
  const own = d.a == null ? null : S.clips.find((c) => c.first <= d.first && d.first < c.end && c.symbol === d.a);
  if (own) {
    S.markIn = S.markOut = null;
    select(own.id, { seekTo: false, reveal: false });
  } else {
    S.selected = null;
    S.markIn = d.first; S.markOut = d.end;
    hooks.render();
  }
  seek(d.first, { follow: false });
  render();
}

// Timeline overlay: B's clips in a strip at the bottom of the clip lane, the disagreements of this
// take as red bars along the strip's top.
function drawCompared(ctx, { W, dpr, y0, h }) {
  if (!S.take || A.takeId !== S.take.id) return;
  const strip = 14 * dpr, top = y0 + h - strip;
  ctx.fillStyle = '#15181d';
  ctx.fillRect(0, top - dpr, W, strip + dpr);
  for (const c of A.clips) {
    const a = fx(c.first), w = drawClipBlock(c, top + 2 * dpr, strip - 2 * dpr);
    if (w != null && w > 40 * dpr) {
      ctx.font = `${9 * dpr}px system-ui`;
      ctx.fillStyle = '#fff';
      ctx.fillText(c.symbol, a + 2 * dpr, top + strip - 3 * dpr);
    }
  }
  const ref = `take:${S.take.id}`;
  A.report?.disagreements.forEach((d, i) => {
    if (d.take !== ref) return;
    ctx.fillStyle = i === A.index ? '#ffd54a' : '#ff4d4d';
    ctx.fillRect(fx(d.first), top - dpr, Math.max(fx(d.end) - fx(d.first), dpr), 2 * dpr);
  });
  ctx.font = `600 ${9 * dpr}px system-ui`;
  ctx.fillStyle = '#ccc';
  ctx.fillText(`B ${compare}`, 3 * dpr, top + strip - 3 * dpr);
}
