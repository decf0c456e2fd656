// mogra tactics board: draw a play on the court (board-editor.js), check it live with the
// server's diagram compiler, synthesise it on the server (progress streamed), watch it in 3D
// (board-view3d.js), edit it and see the change at once. API: docs/board.md.
import { BoardEditor, TOOLS, describeElement, emptyDiagram } from '/board-editor.js';
import { View3D } from '/board-view3d.js';

const params = new URLSearchParams(location.search);
const token = params.get('token');
const $ = (id) => document.getElementById(id);
const withToken = (url) => (token ? `${url}${url.includes('?') ? '&' : '?'}token=${encodeURIComponent(token)}` : url);

class ApiError extends Error {
  constructor(status, body) { super(body.error || `HTTP ${status}`); this.status = status; this.body = body; }
}
async function api(method, path, body, { text = false } = {}) {
  const headers = {};
  if (token) headers.Authorization = `Bearer ${token}`;
  let payload;
  if (body !== undefined) { headers['Content-Type'] = 'application/json'; payload = typeof body === 'string' ? body : JSON.stringify(body); }
  const res = await fetch(path, { method, headers, body: payload });
  const raw = await res.text();
  let data = raw;
  if (!text) { try { data = raw ? JSON.parse(raw) : {}; } catch { data = { error: raw }; } }
  if (!res.ok) throw new ApiError(res.status, typeof data === 'object' ? data : { error: raw });
  return data;
}

// ---------- state ----------
const B = {
  info: null, board: null, editor: null, view: null,
  check: null, checkSeq: 0, run: null, result: null, shownRun: 0,
  synthesised: false, editAtOfRun: new Map(), latencies: [], events: null,
};
window.__board = B;  // for the end-to-end tests and the latency benchmark

function setStatus(text, kind = '') { const el = $('status'); el.textContent = text; el.dataset.kind = kind; }
const fmt = (v, d = 2) => (v === null || v === undefined || Number.isNaN(v) ? '–' : Number(v).toFixed(d));
const esc = (s) => String(s).replace(/[&<>"']/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c]));

// ---------- validation and runs ----------
function showCheck(check) {
  B.check = check;
  const el = $('check');
  if (check.feasible) { el.className = 'check ok'; el.textContent = 'feasible'; }
  else { el.className = 'check bad'; el.textContent = check.message || check.reason || check.error; }
  const colours = new Map((check.players || []).filter((p) => p.colour).map((p) => [p.id, p.colour]));
  B.editor.setFault(check.feasible ? null : check.fault, check.ball_holder || null, colours);
  $('roles').innerHTML = (check.players || []).map((p) =>
    `<div><b${/^#[0-9a-f]{6}$/i.test(p.colour || '') ? ` style="color: ${p.colour}"` : ''}>${esc(p.id)}</b> ${esc(p.role.join(' '))}${p.has_ball ? ' <span class="dim">(ball)</span>' : ''}</div>`).join('');
  document.body.dataset.feasible = check.feasible ? '1' : '0';
  renderElements();
}

async function checkDiagram(diagram) {
  const seq = ++B.checkSeq;
  if (!diagram.players.length) {  // the format needs a player: say what to do, ask nothing
    showCheck({ feasible: false, readable: true, message: 'place a player: Attacker (A) or Defender (D), then click the court', fault: null, players: [] });
    return null;
  }
  try {
    const check = await api('POST', '/api/board/check', diagram);
    if (seq === B.checkSeq) showCheck(check);
    return seq === B.checkSeq ? check : null;
  } catch (err) {
    if (seq !== B.checkSeq) return null;
    if (err instanceof ApiError && err.body) { showCheck({ feasible: false, readable: false, message: err.body.error, fault: null }); return null; }
    setStatus(err.message, 'error');
    return null;
  }
}

async function synthesise({ fromPrevious = true, editAt = performance.now() } = {}) {
  const diagram = B.editor.diagram;
  const check = await checkDiagram(diagram);
  if (!check || !check.feasible) return;
  if (B.info.library.state === 'unusable') { setStatus('no usable clip library in this database', 'error'); return; }
  try {
    const seed = Math.max(0, Math.floor(Number($('seed').value) || 0));
    const out = await api('POST', `/api/board/boards/${B.board}/runs`, { diagram, seed, from_previous: fromPrevious });
    B.editAtOfRun.set(out.run, editAt);
    B.synthesised = true;
  } catch (err) {
    if (err instanceof ApiError && err.body && err.body.fault !== undefined) showCheck(err.body);
    else setStatus(err.message, 'error');
  }
}

// What the cameras frame: the rim and the play; an empty court: all of it (setFocus([])).
function focusPoints(diagram) {
  if (!diagram.players.length) return [];
  const pts = [diagram.court.rim];
  for (const p of diagram.players) pts.push(p.start);
  for (const e of diagram.elements) for (const q of e.path || []) pts.push(q);
  return pts;
}

function onEdit(diagram, meta) {
  $('play-name').value = diagram.name || '';
  if (meta.label === 'load') B.view.setFocus(focusPoints(diagram));
  renderElements();
  renderInspector();
  if ($('live').checked && B.synthesised && meta.label !== 'rename') synthesise({ fromPrevious: meta.label !== 'load', editAt: meta.editAt });
  else checkDiagram(diagram);
}

// ---------- progress stream ----------
function openEvents() {
  if (B.events) B.events.close();
  B.events = new EventSource(withToken(`/api/board/boards/${B.board}/events`));
  B.events.addEventListener('board', (ev) => {
    const data = JSON.parse(ev.data);
    B.run = data.run;
    renderProgress();
    if (data.result_included && data.result && data.result.run > B.shownRun) loadResult(data.result);
  });
}

function renderProgress() {
  const r = B.run;
  const el = $('progress');
  if (!r || !r.run) { el.textContent = 'no run yet'; return; }
  const plausible = r.plausible ? '<span class="plausible">plausible</span>' : '<span class="notyet">not plausible yet</span>';
  let text = `run ${r.run} · <b>${r.state}</b>`;
  if (r.state === 'failed') text += ` · <span class="failed">${esc(r.error || '')}</span>`;
  else if (r.state !== 'queued') text += ` · iteration ${r.iteration} · −log P ${fmt(r.neg_log_p, 1)} · ${plausible} · ${fmt(r.seconds, 2)} s`;
  if (r.from_previous) text += ' · from the previous scene';
  el.innerHTML = text;
  document.body.dataset.runState = r.state;
  $('cancel-button').disabled = !(r.state === 'running' || r.state === 'queued');
}

async function loadResult(result) {
  const t0 = performance.now();
  let buffer;
  try {
    const res = await fetch(withToken(`/api/board/boards/${B.board}/files/scene.glb?run=${result.run}`));
    if (res.status === 409) return;  // a newer run replaced it: its own event follows
    if (!res.ok) throw new Error(`scene.glb: HTTP ${res.status}`);
    buffer = await res.arrayBuffer();
  } catch (err) { setStatus(err.message, 'error'); return; }
  if (result.run < B.shownRun) return;
  const t1 = performance.now();
  const wasPlaying = B.view.playing || B.shownRun === 0;
  let t2;
  try { t2 = await B.view.load(buffer); } catch (err) { setStatus(`scene.glb: ${err.message}`, 'error'); return; }
  B.shownRun = result.run;
  B.result = result;
  if (result.run === 1 || !B.view.focus) B.view.setFocus(focusPoints(B.editor.diagram));
  $('view-note').classList.add('hidden');
  const editAt = B.editAtOfRun.get(result.run);
  if (editAt !== undefined) {
    const record = {
      run: result.run, from_previous: result.from_previous, plausible: result.plausible,
      edit_to_frame_ms: t2 - editAt, server_ms: result.times_s.server * 1000, sampler_ms: result.times_s.sampler * 1000,
      fetch_ms: t1 - t0, load_ms: t2 - t1, glb_bytes: buffer.byteLength,
    };
    B.latencies.push(record);
    $('latency').innerHTML = `edit → first frame <b>${fmt(record.edit_to_frame_ms, 0)} ms</b> (server ${fmt(record.server_ms, 0)}, sampler ${fmt(record.sampler_ms, 0)}, load ${fmt(record.load_ms, 0)})`;
  }
  renderActions();
  renderDownloads();
  document.body.dataset.shownRun = String(result.run);
  if (wasPlaying) B.view.play();
}

// ---------- panels ----------
// The number of a "kind:N" reference (or of a bare N).
function refId(ref) { return Number(String(ref).replace(/^[a-z]+:/, '')); }

function renderActions() {
  const r = B.result;
  if (!r) { $('actions').innerHTML = ''; return; }
  const rows = r.players.map((p) => {
    const chips = p.actions.map((a, i) => {
      // a.clip and a.take are references ("clip:6", "take:3"; docs/json.md); the annotator's
      // URL takes their numbers.
      const clipId = refId(a.clip), takeId = refId(a.take);
      const href = withToken(`/?take=${takeId}&frame=${a.take_first}&clip=${clipId}`);
      const inRole = p.role.includes(a.symbol) ? ' role' : '';
      return `<a class="act${inRole}" target="_blank" rel="noopener" href="${href}" data-player="${esc(p.id)}" data-i="${i}" data-start="${a.start_frame}" data-frames="${a.frames}" title="${esc(a.clip)} of ${esc(a.take)} (frames ${a.take_first}–${a.take_first + a.frames - 1}), scene frames ${a.start_frame}–${a.start_frame + a.frames - 1}: open it in the annotator">${esc(a.symbol)}<small>${clipId}</small></a>`;
    }).join('');
    return `<tr><td class="pid ${p.team}">${esc(p.id)}${p.restored ? ' <span class="dim" title="kept from the previous scene">↺</span>' : ''}</td><td>${chips}</td></tr>`;
  }).join('');
  const e = r.constraint_errors;
  const worstPos = Math.max(0, ...e.position_m), worstSynch = Math.max(0, ...e.synch_frames);
  $('actions').innerHTML = `<table>${rows}</table><div class="dim">run ${r.run}: ${r.plausible ? 'plausible' : 'not plausible'}${r.cancelled ? ' (cancelled)' : ''}, −log P ${fmt(r.neg_log_p, 1)}, ${r.iterations} iterations, worst position ${fmt(worstPos, 2)} m, synch ${fmt(worstSynch, 1)} frames, ${e.collision_frames} colliding frames · <code>${esc(r.command)}</code></div>`;
}

function highlightActions(time) {
  if (!B.result) return;
  const frame = Math.floor(time / B.result.frame_time + 1e-6);
  for (const a of document.querySelectorAll('#actions a.act')) {
    const s = Number(a.dataset.start), n = Number(a.dataset.frames);
    a.classList.toggle('now', frame >= s && frame < s + n);
  }
}

function renderDownloads() {
  const r = B.result;
  const links = [];
  links.push(`<a href="#" id="download-diagram" title="the diagram as drawn now">diagram JSON</a>`);
  if (r) {
    for (const [file, label] of [['scene.glb', 'scene.glb'], ['bvh.zip', 'BVHs (zip)'], ['court.svg', 'court.svg'], ['report.json', 'report.json'], ['state.json', 'state.json'], ['diagram.json', "run's diagram"]]) {
      links.push(`<a data-file="${file}" href="${withToken(`/api/board/boards/${B.board}/files/${file}?run=${r.run}&download=1`)}">${label}</a>`);
    }
  }
  $('downloads').innerHTML = links.join(' ');
  $('download-diagram').onclick = (ev) => {
    ev.preventDefault();
    const blob = new Blob([JSON.stringify(B.editor.diagram, null, 2) + '\n'], { type: 'application/json' });
    const a = document.createElement('a');
    a.href = URL.createObjectURL(blob);
    a.download = `${(B.editor.diagram.name || 'play').replace(/[^A-Za-z0-9]+/g, '_').toLowerCase()}.json`;
    a.click();
    setTimeout(() => URL.revokeObjectURL(a.href), 1000);
  };
}

function renderElements() {
  const ed = B.editor;
  if (!ed) return;
  const fault = B.check && !B.check.feasible && B.check.fault ? B.check.fault.element : null;
  const sel = ed.selection && ed.selection.kind === 'element' ? ed.selection.index : -1;
  $('element-list').innerHTML = ed.diagram.elements.map((e, i) => {
    let extra = '';
    if (e.path) extra += ` · ${e.path.length} point${e.path.length === 1 ? '' : 's'}`;
    if (e.style) extra += ` · ${e.style}`;
    if (e.shot) extra += ` · ${e.shot}`;
    if (e.blocked_by) extra += ` · blocked by ${esc(e.blocked_by)}`;
    return `<li data-i="${i}" class="${i === sel ? 'selected' : ''}${i === fault ? ' fault' : ''}">step ${e.step} · ${esc(describeElement(e, i).replace(/^element \d+ /, ''))}${extra}</li>`;
  }).join('');
  for (const li of $('element-list').children) li.onclick = () => ed.select({ kind: 'element', index: Number(li.dataset.i) });
}

function option(value, label, selected) { return `<option value="${esc(value)}"${selected ? ' selected' : ''}>${esc(label)}</option>`; }

function renderInspector() {
  const ed = B.editor;
  const s = ed.selection;
  const el = $('inspector');
  if (!s) { el.textContent = 'nothing selected'; return; }
  const d = ed.diagram;
  const defenders = d.players.filter((p) => p.team === 'defense');
  const attackers = d.players.filter((p) => p.team === 'offense');
  let html = '';
  if (s.kind === 'player') {
    const p = ed.player(s.id);
    if (!p) { el.textContent = 'nothing selected'; return; }
    html += `<div class="row"><label>player</label><b>${esc(p.id)}</b> ${p.team}</div>`;
    html += `<div class="row"><label>at</label>x <input id="ins-x" type="number" step="0.1" value="${p.start[0]}" style="width:5em"> z <input id="ins-z" type="number" step="0.1" value="${p.start[1]}" style="width:5em"></div>`;
    if (p.team === 'defense') {
      html += `<div class="row"><label>marks</label><select id="ins-marks">${option('', 'nobody', !p.marks)}${attackers.map((a) => option(a.id, a.id, p.marks === a.id)).join('')}</select></div>`;
    } else {
      html += `<div class="row"><label>ball</label><label><input id="ins-ball" type="checkbox"${p.ball ? ' checked' : ''}> starts with the ball (else traced from the passes)</label></div>`;
    }
  } else {
    const e = d.elements[s.index];
    if (!e) { el.textContent = 'nothing selected'; return; }
    html += `<div class="row"><label>element</label><b>${esc(describeElement(e, s.index))}</b></div>`;
    html += `<div class="row"><label>step</label><button id="ins-step-down" title="[">−</button><input id="ins-step" type="number" min="1" value="${e.step}" style="width:4em"><button id="ins-step-up" title="]">+</button> <span class="dim">equal steps are simultaneous</span></div>`;
    if (e.type === 'move' || e.type === 'screen') {
      const styles = e.type === 'move' ? ['auto', 'run', 'walk', 'dribble'] : ['auto', 'run', 'walk'];
      html += `<div class="row"><label>style</label><select id="ins-style">${styles.map((v) => option(v, v, (e.style || 'auto') === v)).join('')}</select></div>`;
    }
    if (e.type === 'shoot') {
      html += `<div class="row"><label>shot</label><select id="ins-shot">${['auto', 'shoot', 'layup'].map((v) => option(v, v, (e.shot || 'auto') === v)).join('')}</select></div>`;
      html += `<div class="row"><label>blocked by</label><select id="ins-block">${option('', 'nobody', !e.blocked_by)}${defenders.map((q) => option(q.id, q.id, e.blocked_by === q.id)).join('')}</select></div>`;
    }
    if (e.type === 'feint') {
      html += `<div class="row"><label>pivot</label><select id="ins-pivot">${['left', 'right'].map((v) => option(v, v, (e.pivot || 'left') === v)).join('')}</select> <span class="dim">(the ball holder's rapid pivot)</span></div>`;
    }
    if (e.path) html += `<div class="row"><label>path</label>${e.path.map((q) => `(${q[0]}, ${q[1]})`).join(' → ')}</div>`;
  }
  html += '<div class="row"><button id="ins-delete">delete (Del)</button></div>';
  el.innerHTML = html;
  const on = (id, fn) => { const x = $(id); if (x) x.onchange = (ev) => { fn(ev.target); $('court').focus(); }; };
  on('ins-x', (x) => ed.commit('move player', (dd) => { const p = dd.players.find((q) => q.id === s.id); p.start = [Number(x.value), p.start[1]]; }));
  on('ins-z', (x) => ed.commit('move player', (dd) => { const p = dd.players.find((q) => q.id === s.id); p.start = [p.start[0], Number(x.value)]; }));
  on('ins-marks', (x) => ed.setField('marks', x.value || undefined));
  on('ins-ball', (x) => ed.setField('ball', x.checked ? true : undefined));
  on('ins-step', (x) => ed.setStep(s.index, Math.floor(Number(x.value))));
  on('ins-style', (x) => ed.setField('style', x.value === 'auto' ? undefined : x.value));
  on('ins-shot', (x) => ed.setField('shot', x.value === 'auto' ? undefined : x.value));
  on('ins-block', (x) => ed.setField('blocked_by', x.value || undefined));
  on('ins-pivot', (x) => ed.setField('pivot', x.value === 'left' ? undefined : x.value));
  $('ins-delete').onclick = () => { ed.removeSelection(); $('court').focus(); };
  if (s.kind === 'element') {
    $('ins-step-down').onclick = () => { ed.setStep(s.index, d.elements[s.index].step - 1); $('court').focus(); };
    $('ins-step-up').onclick = () => { ed.setStep(s.index, d.elements[s.index].step + 1); $('court').focus(); };
  }
}

function renderTools() {
  $('tools').innerHTML = Object.entries(TOOLS).map(([tool, t]) =>
    `<button data-tool="${tool}" title="${esc(t.hint)}" class="${B.editor.tool === tool ? 'active' : ''}">${t.label}<kbd>${t.key.toUpperCase()}</kbd></button>`).join('')
    + '<button id="undo-button" title="Ctrl+Z">undo</button><button id="redo-button" title="Ctrl+Y">redo</button>';
  for (const b of $('tools').querySelectorAll('button[data-tool]')) b.onclick = () => { B.editor.setTool(b.dataset.tool); renderTools(); $('court').focus(); };
  $('undo-button').onclick = () => { B.editor.undo(); $('court').focus(); };
  $('redo-button').onclick = () => { B.editor.redo(); $('court').focus(); };
}

// ---------- menus, save, load ----------
async function refreshMenu(selected = '') {
  let saved = [];
  try { saved = await api('GET', '/api/board/diagrams'); } catch (err) { setStatus(err.message, 'error'); }
  const ex = B.info.examples.map((e) => option(`example:${e.file}`, e.name, selected === `example:${e.file}`)).join('');
  const sv = saved.map((d) => option(`saved:${d.name}`, d.title && d.title !== d.name ? `${d.name} (${d.title})` : d.name, selected === `saved:${d.name}`)).join('');
  $('load-menu').innerHTML = option('', '— choose a play —', !selected) + option('new', 'new: empty court', false)
    + `<optgroup label="The paper's plays (Figure 4)">${ex}</optgroup>` + (sv ? `<optgroup label="Saved in this database">${sv}</optgroup>` : '');
}

async function openFromMenu(value) {
  try {
    let diagram;
    if (value === 'new') diagram = emptyDiagram();
    else if (value.startsWith('example:')) diagram = await api('GET', `/api/board/examples/${value.slice(8)}`);
    else if (value.startsWith('saved:')) diagram = await api('GET', `/api/board/diagrams/${encodeURIComponent(value.slice(6))}`);
    else return;
    B.editor.load(diagram);
    setStatus(`opened ${diagram.name || value}`);
    if (value !== 'new' && B.info.library.state !== 'unusable') synthesise({ fromPrevious: false });
  } catch (err) { setStatus(err.message, 'error'); }
}

async function save() {
  const name = ($('play-name').value || B.editor.diagram.name || '').trim();
  if (!name) { setStatus('give the play a name first', 'error'); return; }
  if (name !== B.editor.diagram.name) B.editor.setName(name);
  try {
    const text = JSON.stringify(B.editor.diagram, null, 2) + '\n';
    const out = await api('PUT', `/api/board/diagrams/${encodeURIComponent(name)}`, text);
    setStatus(`saved '${out.saved}' (${out.bytes} bytes) in the database`);
    await refreshMenu(`saved:${out.saved}`);
  } catch (err) { setStatus(`not saved: ${err.message}`, 'error'); }
}

// ---------- keyboard ----------
document.addEventListener('keydown', (ev) => {
  const t = ev.target;
  if (t && (t.tagName === 'INPUT' || t.tagName === 'SELECT' || t.tagName === 'TEXTAREA')) {
    if (ev.key === 'Escape') t.blur();
    return;
  }
  const onControl = t && (t.tagName === 'BUTTON' || t.tagName === 'A');
  if (onControl && (ev.key === 'Enter' || ev.key === ' ' || ev.key === 'Tab')) return;
  const ctrl = ev.ctrlKey || ev.metaKey;
  if (ctrl && ev.key === 'Enter') { ev.preventDefault(); synthesise({ fromPrevious: !ev.shiftKey }); return; }
  if (ctrl && (ev.key === 's' || ev.key === 'S')) { ev.preventDefault(); save(); return; }
  if (!ctrl && ev.key === ' ') { ev.preventDefault(); B.view.toggle(); return; }
  if (!ctrl && ['1', '2', '3'].includes(ev.key)) { setCamera(['broadcast', 'top', 'follow'][Number(ev.key) - 1]); return; }
  if (ev.key === '?') { $('help').classList.toggle('hidden'); return; }
  if (ev.key === 'Escape' && !$('help').classList.contains('hidden')) { $('help').classList.add('hidden'); return; }
  if (B.editor.key(ev)) { ev.preventDefault(); renderTools(); }
});

function setCamera(mode) {
  B.view.setCamera(mode);
  for (const b of document.querySelectorAll('[data-camera]')) b.classList.toggle('active', b.dataset.camera === mode);
}

// ---------- start ----------
async function main() {
  try {
    B.info = await api('GET', '/api/board/info');
  } catch (err) { setStatus(err.message, 'error'); return; }
  $('annotator-link').href = withToken('/');
  B.editor = new BoardEditor($('court'), B.info.court, {
    onChange: onEdit,
    onSelect: () => { renderInspector(); renderElements(); },
    onHint: (text) => { $('hint').textContent = text; },
  });
  B.view = new View3D($('view'), B.info.court);
  B.view.onTime = (time, duration) => {
    $('time').textContent = `${fmt(time)} / ${fmt(duration)} s`;
    if (duration > 0) $('scrub').value = String(Math.round((time / duration) * 1000));
    $('play').textContent = B.view.playing ? '❚❚' : '▶';
    highlightActions(time);
  };
  $('play').onclick = () => B.view.toggle();
  $('scrub').oninput = (ev) => { B.view.pause(); B.view.seek((Number(ev.target.value) / 1000) * B.view.duration); };
  $('speed').onchange = (ev) => { B.view.speed = Number(ev.target.value); ev.target.blur(); };
  for (const b of document.querySelectorAll('[data-camera]')) b.onclick = () => setCamera(b.dataset.camera);
  setCamera('broadcast');
  $('synth-button').onclick = () => synthesise({ fromPrevious: true });
  $('scratch-button').onclick = () => synthesise({ fromPrevious: false });
  $('cancel-button').onclick = async () => { try { await api('POST', `/api/board/boards/${B.board}/cancel`, {}); } catch (err) { setStatus(err.message, 'error'); } };
  $('save-button').onclick = () => save();
  $('play-name').onchange = (ev) => { B.editor.setName(ev.target.value.trim()); ev.target.blur(); };
  $('load-menu').onchange = (ev) => { openFromMenu(ev.target.value); ev.target.blur(); };
  $('file-input').onchange = async (ev) => {
    const file = ev.target.files[0];
    if (!file) return;
    try { B.editor.load(JSON.parse(await file.text())); setStatus(`loaded ${file.name}`); }
    catch (err) { setStatus(`${file.name}: ${err.message}`, 'error'); }
    ev.target.value = '';
  };
  $('help-button').onclick = () => $('help').classList.toggle('hidden');
  renderTools();
  renderDownloads();
  B.editor.setTool('select');
  showLibrary();
  try {
    const board = await api('POST', '/api/board/boards', {});
    B.board = board.board;
    openEvents();
  } catch (err) { setStatus(err.message, 'error'); return; }
  await refreshMenu();
  const wanted = params.get('play');
  if (wanted) { $('load-menu').value = wanted; await openFromMenu(wanted); } else B.editor.load(emptyDiagram());
  $('court').focus();
  document.body.dataset.ready = '1';
}

async function showLibrary() {
  const lib = B.info.library;
  const banner = $('library-banner');
  banner.classList.toggle('hidden', lib.state === 'ready');
  banner.textContent = lib.state === 'loading' ? `Loading the clip library: ${lib.message}…` : `No synthesis: ${lib.message}`;
  banner.dataset.state = lib.state;
  document.body.dataset.library = lib.state;
  if (lib.state === 'loading') {
    setTimeout(async () => {
      try { B.info.library = (await api('GET', '/api/board/info')).library; } catch { /* retried */ }
      showLibrary();
    }, 500);
  }
}

main();
