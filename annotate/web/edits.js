// Edits: every one is one API call (one transaction and one batch of the annotation log), sent
// with the row version the page last saw. A stale edit shows the conflict banner.
import { api, ApiError } from './http.js';
import { S, $, hooks, setStatus, selectedClip, currentFrame, symbolInfo, hasGrammar } from './state.js';
import { reviewProposal, select } from './navigate.js';

function showConflict(err) {
  const el = $('conflict');
  const cur = err.body.current;
  let text = `Conflict: ${err.message}. Your edit was not applied.`;
  if (cur) text += ` Current state: clip:${cur.id} ${cur.symbol} [${cur.first}, ${cur.end}) ${cur.status}, version ${cur.row_version}.`;
  else text += ' The clip no longer exists.';
  el.textContent = text;
  el.classList.remove('hidden');
  el.dataset.clip = cur ? cur.id : '';
}

// Runs one API edit, then `said(out)` (status line, undo hint), then reloads the take's
// annotations. A 409 that carries the clip's current state is a stale edit (banner); any other
// error is said in the status line. body[data-busy] counts the edits in flight (for the tests).
let busy = 0;
async function edit(fn, said = () => {}) {
  document.body.dataset.busy = String(++busy);
  try {
    $('conflict').classList.add('hidden');
    const out = await fn();
    said(out);
    if (out && out.propagation) showPropagation(out.propagation);
    await hooks.refresh();
    return out;
  } catch (err) {
    if (err instanceof ApiError && err.status === 409 && err.body && 'current' in err.body) {
      showConflict(err);
      await hooks.refresh();
    } else {
      // e.g. a duplicate event, or an event someone else changed (409 with current_event)
      setStatus(err.message, 'error');
      if (err instanceof ApiError && err.status === 409) await hooks.refresh();
    }
    return null;
  } finally {
    document.body.dataset.busy = String(--busy);
  }
}

// What the learning loop did after an edit: how many proposals it changed in all takes.
// body[data-propagated] is that count (for the tests).
function showPropagation(p) {
  const el = $('learned');
  if (p.error) {
    el.textContent = `learning loop: ${p.error}`;
    return;
  }
  const relabelled = p.relabelled ? `, ${p.relabelled} relabelled` : '';
  el.textContent = `${p.changed} proposal(s) changed in all takes${relabelled} · ${p.confirmed} of ${p.clips} clips confirmed · ${Math.round(p.ms)} ms`;
  el.classList.toggle('changed', p.changed > 0);
  document.body.dataset.propagated = String(p.changed);
  const status = $('status');
  if (p.changed) status.textContent += ` · ${p.changed} proposal(s) changed${relabelled}`;
}

// An undo hint after edits that lose something (removals, bulk accepts).
let toastTimer = null;
export function toast(text) {
  const el = $('toast');
  $('toast-text').textContent = text;
  el.classList.remove('hidden');
  clearTimeout(toastTimer);
  toastTimer = setTimeout(() => el.classList.add('hidden'), 10000);
}
export function hideToast() { $('toast').classList.add('hidden'); }

export async function assignSymbol(symbol) {
  const info = symbolInfo(symbol);
  const c = selectedClip();
  const note = !info ? ` (new symbol${hasGrammar() ? ', not in the grammar' : ''})` : (!info.inGrammar && hasGrammar() ? ' (not in the grammar)' : '');
  if (S.markIn != null && S.markOut != null && S.markOut > S.markIn) {
    const created = await edit(() => api('POST', '/api/clips', { take: S.take.id, first: S.markIn, end: S.markOut, symbol }),
      (out) => { S.markIn = S.markOut = null; S.selected = out.id; setStatus(`created clip:${out.id} ${symbol} [${out.first}, ${out.end})${note}`); });
    if (created) select(created.id, { seekTo: false });
  } else if (c) {
    // The proposal under review (C) corrected is confirmed too: a correction teaches the
    // learning loop as a confirm does.
    const review = S.proposals[S.proposalIndex];
    const correcting = c.status === 'proposed' && review && review.id === c.id;
    if (c.symbol === symbol && !correcting) { setStatus(`clip:${c.id} is already ${symbol}`); return; }
    await edit(() => api('PATCH', `/api/clips/${c.id}`, { row_version: c.row_version, symbol, confirm: correcting }),
      () => setStatus(correcting ? `corrected clip:${c.id} to ${symbol} (confirmed)${note}` : `labelled clip:${c.id} ${symbol}${note}`));
  } else {
    setStatus('select a clip, or set in and out with [ and ] first', 'error');
  }
}

export async function confirmSelected() {
  const c = selectedClip();
  if (!c) { setStatus('select a clip first (click a block, or Tab)', 'error'); return; }
  if (c.status === 'confirmed') { setStatus(`clip:${c.id} is already confirmed`); return; }
  await edit(() => api('POST', `/api/clips/${c.id}/confirm`, { row_version: c.row_version }),
    () => setStatus(`confirmed clip:${c.id} ${c.symbol}`));
}

export async function splitSelected() {
  const c = selectedClip();
  if (!c) return;
  const frame = currentFrame();
  await edit(() => api('POST', `/api/clips/${c.id}/split`, { row_version: c.row_version, frame }),
    (out) => setStatus(`split clip:${c.id} at ${frame} → clip:${out.added.id}`));
}

export async function mergeSelected() {
  const c = selectedClip();
  if (!c) return;
  const next = S.clips.find((o) => o.id !== c.id && o.symbol === c.symbol && o.first >= c.first && o.first <= c.end);
  if (!next) { setStatus('no adjacent clip of the same symbol to merge with', 'error'); return; }
  await edit(() => api('POST', '/api/clips/merge', { a: c.id, b: next.id, row_version_a: c.row_version, row_version_b: next.row_version }),
    () => setStatus(`merged clip:${next.id} into clip:${c.id}`));
}

export async function removeSelected() {
  const c = selectedClip();
  if (!c) return;
  await edit(() => api('DELETE', `/api/clips/${c.id}?row_version=${c.row_version}`), () => {
    setStatus(`removed clip:${c.id}`);
    toast(`Removed clip:${c.id} ${c.symbol} [${c.first}, ${c.end}) ${c.status}.`);
  });
}

export async function addEvent(kind, frame) {
  const dup = S.events.find((e) => e.frame === frame && e.kind === kind);
  if (dup) {
    S.selectedEvent = dup.id;
    setStatus(`event:${dup.id} ${kind} is already at frame ${frame}`, 'error');
    hooks.render();
    return;
  }
  S.lastEventKind = kind;  // the kind E proposes next
  await edit(() => api('POST', '/api/events', { take: S.take.id, frame, kind }), (out) => {
    S.selectedEvent = out.id;
    setStatus(`event:${out.id} ${kind} at frame ${out.frame}`);
  });
}

export async function removeEvent(event) {
  await edit(() => api('DELETE', `/api/events/${event.id}?row_version=${event.row_version}`), () => {
    setStatus(`removed event:${event.id}`);
    toast(`Removed event:${event.id} ${event.kind} at frame ${event.frame}.`);
  });
}

export async function changeEvent(event, kind) {
  if (!kind || kind === event.kind) return;
  if (S.events.some((e) => e.frame === event.frame && e.kind === kind)) {
    setStatus(`a ${kind} event is already at frame ${event.frame}`, 'error');
    hooks.render();
    return;
  }
  S.lastEventKind = kind;
  await edit(() => api('PATCH', `/api/events/${event.id}`, { row_version: event.row_version, kind }), () => setStatus(`event:${event.id} is now ${kind}`));
}

export async function undo() {
  hideToast();
  await edit(() => api('POST', '/api/undo'), (out) => setStatus(`undid ${out.who}'s '${out.command}' (${out.rows} row(s))`));
  // (nothing of this author's left: the server says so, 404)
}

export async function relate() {
  const c = selectedClip();
  const b = Number($('rel-b').value);
  if (!c || !b) { setStatus('select clip A on the timeline and clip B in the list', 'error'); return; }
  await edit(() => api('POST', '/api/relations', { a: c.id, b, kind: $('rel-kind').value }), (out) => {
    $('rel-result').textContent = `relation:${out.id} ${out.kind}: Δt ${out.dt.toFixed(3)} s, B at x ${out.rel_x.toFixed(2)} m (left), z ${out.rel_z.toFixed(2)} m (ahead), heading ${out.rel_heading_deg.toFixed(1)}°`;
  });
}

export async function acceptProposal() {
  const p = S.proposals[S.proposalIndex];
  if (!p) return;
  S.selected = p.id;
  const out = await edit(() => api('POST', `/api/clips/${p.id}/confirm`, { row_version: p.row_version }),
    () => setStatus(`accepted clip:${p.id} ${p.symbol}`));
  if (out) reviewProposal();
}

// The proposals on screen (overlapping the timeline's view) at or above the threshold, in one
// edit: one batch, so one Ctrl+Z takes them all back.
export function visibleProposals(threshold) {
  return S.proposals.filter((p) => p.confidence != null && p.confidence >= threshold && p.end > S.view0 && p.first < S.view1);
}
export async function acceptVisible() {
  const threshold = Number($('bulk-threshold').value);
  if (!(threshold >= 0 && threshold <= 1)) { setStatus('the confidence threshold is a number in [0, 1]', 'error'); return; }
  const chosen = visibleProposals(threshold);
  if (!chosen.length) { setStatus(`no proposal on screen has confidence ≥ ${threshold.toFixed(2)}`, 'error'); return; }
  await edit(() => api('POST', '/api/clips/confirm', { clips: chosen.map((p) => ({ id: p.id, row_version: p.row_version })) }), (out) => {
    setStatus(`accepted ${out.confirmed.length} proposal(s) with confidence ≥ ${threshold.toFixed(2)}`);
    toast(`Accepted ${out.confirmed.length} proposal(s) on screen with confidence ≥ ${threshold.toFixed(2)}.`);
  });
}

// Label by example (issue 15): the selected clip, with the confirmed clips of its symbol, finds
// segments like it in every take; they arrive as proposals (one batch: Ctrl+Z takes them back).
// body[data-similar] is the number of proposals the last search made (for the tests).
export async function findSimilar() {
  const c = selectedClip();
  if (!c) { setStatus('select a clip first: its symbol is searched for in every take', 'error'); return; }
  setStatus(`searching every take for segments like clip:${c.id} ${c.symbol}…`);
  const out = await edit(() => api('POST', `/api/clips/${c.id}/similar`, {}), (found) => {
    const takes = new Set(found.proposals.map((p) => p.take)).size;
    const failed = found.failed.length ? `; ${found.failed.length} take(s) could not be searched` : '';
    setStatus(`${found.proposals.length} segment(s) like clip:${c.id} ${c.symbol} in ${takes} take(s): ${found.result.added} new proposal(s)${failed}`);
    if (found.result.added) toast(`Proposed ${found.result.added} clip(s) like clip:${c.id} ${c.symbol}.`);
  });
  if (out) document.body.dataset.similar = String(out.proposals.length);
}
