// mogra annotator: loads a take, keeps the page's state in step with the database and runs the
// render loop. The modules: http (API client), state, viewer (three.js), timeline (canvas),
// navigate (seek, play, select), edits (API writes), panels (side panel, palette), picker
// (type-ahead), keys (shortcuts), browser (the take browser).
import { api, author, token, track, fetchPositions } from './http.js';
import { S, $, hooks, setStatus, currentFrame } from './state.js';
import { buildSkeleton, frameCamera, renderViewer, resizeViewer } from './viewer.js';
import { drawTimeline, initTimeline, resizeTimeline } from './timeline.js';
import { advance, seek, select, togglePlay, toggleLoop, stepProposal } from './navigate.js';
import { renderPanels, refreshRelationTargets } from './panels.js';
import * as edits from './edits.js';
import { initKeys, openSymbolPicker, openEventPicker } from './keys.js';
import { compare, loadAgreement, refreshCompared } from './agreement.js';
import { initBrowser, reloadTakes, showCurrent } from './browser.js';

hooks.render = renderPanels;
hooks.selectionChanged = () => refreshRelationTargets();
// After an edit: the take's annotations, and the browser's rows (the take's status may change).
hooks.refresh = async () => { await refreshAnnotations(); reloadTakes(); };
hooks.openTake = (id) => openTake(id);

function resize() { resizeViewer(); resizeTimeline(); }
window.addEventListener('resize', resize);
new ResizeObserver(() => resize()).observe($('viewer'));

// Every symbol the page offers: the grammar's terminals in grammar order, then the database's
// other symbols in name order (so that palette keys and colours do not move as clips change).
async function refreshSymbols() {
  const used = await api('GET', '/api/symbols');
  const byName = new Map(used.map((u) => [u.symbol, u]));
  const grammar = S.info.terminals.map((t) => ({ name: t, inGrammar: true, clips: byName.get(t)?.clips ?? 0, confirmed: byName.get(t)?.confirmed ?? 0 }));
  const others = used.filter((u) => !S.info.terminals.includes(u.symbol))
    .map((u) => ({ name: u.symbol, inGrammar: false, clips: u.clips, confirmed: u.confirmed }));
  S.symbols = [...grammar, ...others];
}

async function loadFrames(take) {
  // Range requests over the whole take, in chunks: playback starts with the first chunk.
  const chunkFrames = 2048;
  for (let first = 0; first < take.frames && S.take === take;) {
    const end = Math.min(take.frames, first + chunkFrames);
    const buf = await fetchPositions(take.id, first * S.stride * 4, end * S.stride * 4 - 1);
    if (S.take !== take) return;
    S.positions.set(buf, first * S.stride);
    S.loadedFrames = end;
    if (first === 0) frameCamera();
    first = end;
  }
}

// Opens a take: a row of the take browser, or a take's number (fetched).
async function openTake(row) {
  const take = typeof row === 'number' ? await api('GET', `/api/takes/${row}`) : row;
  const id = take.id;
  S.playing = false;
  S.take = take;
  S.frame = 0; S.markIn = S.markOut = null; S.selected = null; S.selectedEvent = null; S.proposalIndex = 0;
  document.body.dataset.ready = '0';
  S.skeleton = await api('GET', `/api/takes/${id}/skeleton`);
  S.stride = S.skeleton.joints.length * 3;
  S.positions = new Float32Array(take.frames * S.stride);
  S.loadedFrames = 0;
  buildSkeleton();
  $('scrub').max = String(take.frames - 1);
  $('frame-count').textContent = String(take.frames);
  $('take-info').textContent = `${take.ref} ${take.name} · ${take.frames} frames · ${take.fps.toFixed(1)} fps · ${take.session || 'no session'}${take.performer ? ` · ${take.performer}` : ''}${take.date ? ` · ${take.date}` : ''}`;
  document.body.dataset.take = String(id);
  const url = new URL(location.href);
  url.searchParams.set('take', take.ref);
  url.searchParams.delete('clip'); url.searchParams.delete('frame');
  history.replaceState(null, '', url);
  showCurrent();
  S.view0 = 0; S.view1 = take.frames;
  await refreshAnnotations();
  await loadFrames(take);
  document.body.dataset.ready = '1';
  setStatus(`take:${id} loaded`);
}

async function refreshAnnotations() {
  if (!S.take) return;
  const id = S.take.id;
  const [clips, events, validation, proposals] = await Promise.all([
    api('GET', `/api/takes/${id}/clips`), api('GET', `/api/takes/${id}/events`),
    api('GET', `/api/takes/${id}/validation`), api('GET', `/api/proposals?take=${id}`), refreshSymbols(),
    compare ? refreshCompared(id) : null]);
  S.clips = clips.sort((a, b) => a.first - b.first);
  S.events = events.sort((a, b) => a.frame - b.frame || a.id - b.id);
  S.validation = validation;
  S.proposals = proposals;
  if (S.selected && !S.clips.find((c) => c.id === S.selected)) S.selected = null;
  if (S.selectedEvent && !S.events.find((e) => e.id === S.selectedEvent)) S.selectedEvent = null;
  document.body.dataset.clips = String(S.clips.length);
  document.body.dataset.events = String(S.events.length);
  renderPanels();
  await refreshRelationTargets();
}

function tick(now) {
  if (S.take) {
    advance(now);
    const f = currentFrame();
    $('frame').textContent = String(f);
    $('time').textContent = `${(f * S.take.frame_time).toFixed(2)} s`;
    if (document.activeElement !== $('scrub')) $('scrub').value = String(f);
    drawTimeline();
  }
  renderViewer();
  requestAnimationFrame(tick);
}

// ---------- controls ----------
// A clicked button gives the keyboard back to the page (space and Enter are shortcuts).
document.addEventListener('click', (e) => { const b = e.target.closest && e.target.closest('button'); if (b) b.blur(); });
function blurAfter(fn) { return (e) => { e.currentTarget.blur(); fn(e); }; }
$('play').onclick = blurAfter(() => togglePlay());
$('scrub').oninput = (e) => seek(Number(e.target.value));
$('speed').onchange = (e) => { S.speed = Number(e.target.value); seek(currentFrame()); e.target.blur(); };
$('follow').onchange = (e) => { S.follow = e.target.checked; e.target.blur(); };
$('loop').onchange = (e) => { e.target.blur(); if (e.target.checked !== S.loop) toggleLoop(); };
$('show-contacts').onchange = (e) => { e.target.blur(); renderPanels(); };
$('help-button').onclick = blurAfter(() => $('help').classList.toggle('hidden'));
$('label-button').onclick = blurAfter(() => openSymbolPicker());
$('confirm-button').onclick = blurAfter(() => edits.confirmSelected());
$('event-button').onclick = blurAfter(() => openEventPicker());
$('relate-button').onclick = blurAfter(() => edits.relate());
$('similar-button').onclick = blurAfter(() => edits.findSimilar());
$('accept-button').onclick = blurAfter(() => edits.acceptProposal());
$('accept-visible-button').onclick = blurAfter(() => edits.acceptVisible());
$('correct-button').onclick = blurAfter(() => { stepProposal(0); openSymbolPicker(); });
$('skip-button').onclick = blurAfter(() => stepProposal(1));
$('toast-undo').onclick = blurAfter(() => edits.undo());

initTimeline((frame) => {
  const hit = S.clips.find((c) => frame >= c.first && frame < c.end);
  seek(frame, { follow: false });
  select(hit ? hit.id : null, { seekTo: false, reveal: false });
});
initKeys();
initBrowser((row) => openTake(row).catch((err) => setStatus(err.message, 'error')));

async function main() {
  if (token) $('board-link').href = `/board.html?token=${encodeURIComponent(token)}`;
  resize();
  requestAnimationFrame(tick);
  try {
    S.info = await api('GET', '/api/info');
    $('who').textContent = `as ${author || S.info.who} · track ${track || S.info.track}`;
    $('grammar-name').textContent = S.info.grammar ? S.info.grammar_name || S.info.grammar : 'none';
    // Relation kinds: the grammar's required ones first, then the paper's.
    const kinds = [...new Set([...Object.values(S.info.requirements).flatMap((r) => r.relations), 'pass->catch', 'shoot->block', 'screen->push'])];
    $('rel-kind').replaceChildren(...kinds.map((k) => Object.assign(document.createElement('option'), { textContent: k })));
    const params = new URLSearchParams(location.search);
    // ?take= and ?clip= take a reference ("take:3") or its number, as the API does.
    const idParam = (name) => Number(String(params.get(name) ?? '').replace(/^[a-z]+:/, ''));
    // The list opens where the wanted take is (?around=), else at the top.
    await reloadTakes({ keepScroll: false, around: idParam('take') || null });
    const B = window.__browser;
    if (!B.total) { setStatus('the database has no takes; mogra import some first'); return; }
    const wanted = idParam('take') || B.pages.get(0)[0].id;
    await openTake(wanted);
    // A link from the tactics board names the clip an action came from: select it and go there.
    const clip = idParam('clip'), frame = Number(params.get('frame'));
    if (clip && S.clips.some((c) => c.id === clip)) select(clip, { zoom: true });
    if (params.has('frame') && frame >= 0) seek(frame);
    await loadAgreement();
  } catch (err) {
    setStatus(err.message, 'error');
  }
}
main();
