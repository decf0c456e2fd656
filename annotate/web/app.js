// mogra annotator: three.js viewer, timeline, keyboard-first clip editing over the JSON API.
import * as THREE from 'three';
import { OrbitControls } from '/vendor/OrbitControls.js';

const params = new URLSearchParams(location.search);
const token = params.get('token');
const $ = (id) => document.getElementById(id);

// ---------- API ----------
class ApiError extends Error {
  constructor(status, body) { super(body.error || `HTTP ${status}`); this.status = status; this.body = body; }
}
async function api(method, path, body) {
  const headers = {};
  if (token) headers.Authorization = `Bearer ${token}`;
  if (body !== undefined) headers['Content-Type'] = 'application/json';
  const res = await fetch(path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body) });
  const text = await res.text();
  let data = {};
  try { data = text ? JSON.parse(text) : {}; } catch { data = { error: text }; }
  if (!res.ok) throw new ApiError(res.status, data);
  return data;
}

// ---------- state ----------
const S = {
  info: null, takes: [], take: null, skeleton: null, positions: null, loadedFrames: 0, stride: 0,
  clips: [], events: [], validation: null, proposals: [], proposalIndex: 0,
  frame: 0, playing: false, playStart: 0, playFrame0: 0, speed: 1, follow: true,
  markIn: null, markOut: null, selected: null, view0: 0, view1: 1, typeAhead: false,
};
window.__annotator = S;  // for the end-to-end tests

function setStatus(text, kind = '') {
  const el = $('status');
  el.textContent = text;
  el.dataset.kind = kind;
}
function showConflict(err) {
  const el = $('conflict');
  const cur = err.body && err.body.current;
  let text = `Conflict: ${err.message}. Your edit was not applied.`;
  if (cur) text += ` Current state: clip:${cur.id} ${cur.symbol} [${cur.first}, ${cur.end}) ${cur.status}, version ${cur.row_version}.`;
  else text += ' The clip no longer exists.';
  el.textContent = text;
  el.classList.remove('hidden');
  el.dataset.clip = cur ? cur.id : '';
}
async function edit(fn) {
  try {
    $('conflict').classList.add('hidden');
    const out = await fn();
    await refreshAnnotations();
    return out;
  } catch (err) {
    if (err instanceof ApiError && err.status === 409) {
      showConflict(err);
      await refreshAnnotations();
    } else {
      setStatus(err.message, 'error');
    }
    return null;
  }
}

// ---------- colours ----------
function symbolColor(symbol) {
  let h = 0;
  for (const c of symbol) h = (h * 31 + c.charCodeAt(0)) >>> 0;
  return `hsl(${h % 360}, 60%, 55%)`;
}

// ---------- viewer ----------
const viewerEl = $('viewer');
// Without WebGL the timeline and the editing still work; the viewer says why it is empty.
let renderer = null;
try {
  renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  viewerEl.appendChild(renderer.domElement);
} catch (err) {
  viewerEl.insertAdjacentHTML('beforeend', `<p style="padding:2em">No WebGL in this browser (${err.message}): the 3D view is off.</p>`);
}
const scene = new THREE.Scene();
scene.background = new THREE.Color(0x202329);
const camera = new THREE.PerspectiveCamera(45, 1, 0.05, 500);
camera.position.set(3, 2, 4);
const controls = new OrbitControls(camera, renderer ? renderer.domElement : viewerEl);
S.camera = camera;
S.controls = controls;
controls.target.set(0, 1, 0);
// The ground grid as 1 m segments: software rasterisers (headless Chromium, SwiftShader) drop
// long lines that cross the camera plane, so GridHelper's 60 m lines vanish near the camera.
{
  const n = 30, v = [], c = [];
  const minor = new THREE.Color(0x4a505c), major = new THREE.Color(0x8a8f99);
  for (let i = -n; i <= n; ++i) {
    for (let j = -n; j < n; ++j) {
      v.push(i, 0, j, i, 0, j + 1, j, 0, i, j + 1, 0, i);
      const col = i === 0 ? major : minor;
      for (let k = 0; k < 4; ++k) c.push(col.r, col.g, col.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(c, 3));
  scene.add(new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true })));
}
scene.add(new THREE.AxesHelper(0.5));
let bones = null, joints = null;
const footMarkers = [0, 1].map(() => {
  const m = new THREE.Mesh(new THREE.SphereGeometry(0.06, 12, 8), new THREE.MeshBasicMaterial({ color: 0x33dd66 }));
  m.visible = false; scene.add(m); return m;
});
const eventMarker = new THREE.Mesh(new THREE.TorusGeometry(0.25, 0.02, 8, 32), new THREE.MeshBasicMaterial({ color: 0xffd24a }));
eventMarker.rotation.x = Math.PI / 2; eventMarker.visible = false; scene.add(eventMarker);

function resize() {
  const w = viewerEl.clientWidth, h = viewerEl.clientHeight;
  if (renderer) renderer.setSize(w, h);
  camera.aspect = w / Math.max(h, 1);
  camera.updateProjectionMatrix();
  const tl = $('timeline');
  tl.width = tl.clientWidth * window.devicePixelRatio;
  tl.height = tl.clientHeight * window.devicePixelRatio;
}
window.addEventListener('resize', resize);
new ResizeObserver(() => resize()).observe(viewerEl);

function buildSkeleton() {
  if (bones) { scene.remove(bones); scene.remove(joints); }
  const J = S.skeleton.joints.length;
  // Bones child → parent; not above the pelvis (Bandai Namco's joint_Root stays at the origin).
  const pelvis = S.skeleton.feet ? S.skeleton.feet.pelvis : 0;
  const pairs = S.skeleton.joints.map((j, i) => [i, j.parent]).filter(([i, p]) => p >= 0 && !(i <= pelvis && p < pelvis));
  const bg = new THREE.BufferGeometry();
  bg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(pairs.length * 6), 3));
  bones = new THREE.LineSegments(bg, new THREE.LineBasicMaterial({ color: 0xe0e6f0 }));
  bones.userData.pairs = pairs;
  bones.frustumCulled = false;
  const jg = new THREE.BufferGeometry();
  jg.setAttribute('position', new THREE.BufferAttribute(new Float32Array(J * 3), 3));
  joints = new THREE.Points(jg, new THREE.PointsMaterial({ color: 0x6fb3ff, size: 0.04 }));
  joints.frustumCulled = false;
  scene.add(bones); scene.add(joints);
}

function jointPos(frame, j) {
  const o = frame * S.stride + j * 3;
  return new THREE.Vector3(S.positions[o], S.positions[o + 1], S.positions[o + 2]);
}

// Contact state of a foot at a frame: the last contact_/lift_ event before it.
function inContact(side, frame) {
  let state = false;
  for (const e of S.events) {
    if (e.frame > frame) break;
    if (e.kind === `contact_${side}`) state = true;
    else if (e.kind === `lift_${side}`) state = false;
  }
  return state;
}

function drawPose() {
  if (!S.positions || !bones) return;
  const f = Math.min(Math.floor(S.frame), Math.max(S.loadedFrames - 1, 0));
  const bp = bones.geometry.attributes.position.array;
  bones.userData.pairs.forEach(([a, b], i) => {
    for (let k = 0; k < 3; ++k) {
      bp[i * 6 + k] = S.positions[f * S.stride + a * 3 + k];
      bp[i * 6 + 3 + k] = S.positions[f * S.stride + b * 3 + k];
    }
  });
  bones.geometry.attributes.position.needsUpdate = true;
  joints.geometry.attributes.position.array.set(S.positions.subarray(f * S.stride, (f + 1) * S.stride));
  joints.geometry.attributes.position.needsUpdate = true;
  const feet = S.skeleton.feet;
  if (feet) {
    ['left', 'right'].forEach((side, i) => {
      footMarkers[i].visible = feet[side] >= 0 && inContact(side, f);
      if (footMarkers[i].visible) footMarkers[i].position.copy(jointPos(f, feet[side]));
    });
  }
  const near = S.events.filter((e) => !e.kind.startsWith('contact_') && !e.kind.startsWith('lift_') && Math.abs(e.frame - f) <= 3);
  const root = jointPos(f, feet && feet.pelvis >= 0 ? feet.pelvis : 0);
  eventMarker.visible = near.length > 0;
  if (near.length) eventMarker.position.set(root.x, 0.02, root.z);
  $('event-flash').textContent = near.map((e) => e.kind).join(' ');
  if (S.follow) {
    const delta = root.clone().sub(controls.target);
    delta.y = 0;
    controls.target.add(delta);
    camera.position.add(delta);
  }
}

// ---------- loading ----------
async function loadFrames(take) {
  // Range requests over the whole take, in chunks: playback starts with the first chunk.
  const chunkFrames = 2048;
  const headers = token ? { Authorization: `Bearer ${token}` } : {};
  let first = 0;
  while (first < take.frames && S.take === take) {
    const end = Math.min(take.frames, first + chunkFrames);
    const lo = first * S.stride * 4, hi = end * S.stride * 4 - 1;
    const res = await fetch(`/api/takes/${take.id}/frames`, { headers: { ...headers, Range: `bytes=${lo}-${hi}` } });
    if (res.status !== 206 && res.status !== 200) throw new Error(`frames: HTTP ${res.status}`);
    const buf = new Float32Array(await res.arrayBuffer());
    if (S.take !== take) return;
    S.positions.set(buf, first * S.stride);
    S.loadedFrames = end;
    first = end;
    if (first === end && S.loadedFrames <= chunkFrames) { frameCamera(); drawPose(); }
  }
}

function frameCamera() {
  const feet = S.skeleton.feet;
  const p = jointPos(0, feet && feet.pelvis >= 0 ? feet.pelvis : 0);
  controls.target.set(p.x, 1, p.z);
  camera.position.set(p.x + 3, 2, p.z + 4);
}

async function openTake(id) {
  const take = S.takes.find((t) => t.id === id);
  if (!take) return;
  S.playing = false;
  S.take = take;
  S.frame = 0; S.markIn = S.markOut = null; S.selected = null;
  document.body.dataset.ready = '0';
  S.skeleton = await api('GET', `/api/takes/${id}/skeleton`);
  S.stride = S.skeleton.joints.length * 3;
  S.positions = new Float32Array(take.frames * S.stride);
  S.loadedFrames = 0;
  buildSkeleton();
  $('scrub').max = String(take.frames - 1);
  $('frame-count').textContent = String(take.frames);
  $('take-info').textContent = `${take.name} · ${take.frames} frames · ${take.fps.toFixed(1)} fps · ${take.session || 'no session'}`;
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
    api('GET', `/api/takes/${id}/validation`), api('GET', `/api/proposals?take=${id}`)]);
  S.clips = clips.sort((a, b) => a.first - b.first);
  S.events = events.sort((a, b) => a.frame - b.frame);
  S.validation = validation;
  S.proposals = proposals;
  if (S.selected && !S.clips.find((c) => c.id === S.selected)) S.selected = null;
  document.body.dataset.clips = String(S.clips.length);
  document.body.dataset.events = String(S.events.length);
  renderPanels();
  await refreshRelationTargets();
}

async function refreshRelationTargets() {
  const sel = $('rel-b');
  const prev = sel.value;
  const session = S.take.session;
  const clips = session ? await api('GET', `/api/clips?session=${encodeURIComponent(session)}`) : S.clips;
  sel.innerHTML = '';
  for (const c of clips) {
    if (c.id === S.selected) continue;
    const o = document.createElement('option');
    o.value = c.id;
    o.textContent = `clip:${c.id} take:${c.take} ${c.symbol} [${c.first}, ${c.end})`;
    sel.appendChild(o);
  }
  if (prev && [...sel.options].some((o) => o.value === prev)) sel.value = prev;
}

// ---------- panels ----------
function selectedClip() { return S.clips.find((c) => c.id === S.selected) || null; }

function renderPanels() {
  const c = selectedClip();
  $('clip-info').textContent = c
    ? `clip:${c.id} ${c.symbol} [${c.first}, ${c.end}) ${c.status}${c.confidence != null ? ` conf ${c.confidence.toFixed(2)}` : ''} · v${c.row_version}`
    : 'no clip selected (click a block)';
  $('clip-info').dataset.clip = c ? c.id : '';
  $('rel-a').textContent = c ? `clip:${c.id} ${c.symbol}` : '(selected clip)';
  if (c) {
    const info = S.info.requirements[c.symbol];
    if (info && info.events.length && document.activeElement !== $('event-kind')) $('event-kind').value = info.events[0];
  }
  const v = S.validation;
  const gs = $('grammar-status');
  if (v) {
    gs.textContent = v.actions.length === 0 ? 'no confirmed clips yet' : (v.valid ? 'valid' : v.message);
    gs.className = v.valid ? 'valid' : 'invalid';
    const acts = $('grammar-actions');
    acts.innerHTML = '';
    v.actions.forEach((a, i) => {
      const s = document.createElement('span');
      s.textContent = a;
      if (v.violation && v.violation.index === i) s.className = 'bad';
      acts.appendChild(s);
    });
    $('grammar-suggest').textContent = v.suggestions.join(', ') + (v.complete ? ' (or end)' : '');
  }
  const list = $('proposals');
  list.innerHTML = '';
  $('proposal-count').textContent = `(${S.proposals.length})`;
  S.proposalIndex = Math.min(S.proposalIndex, Math.max(S.proposals.length - 1, 0));
  S.proposals.forEach((p, i) => {
    const li = document.createElement('li');
    li.textContent = `clip:${p.id} ${p.symbol} [${p.first}, ${p.end}) ${p.confidence != null ? p.confidence.toFixed(2) : '–'}`;
    if (i === S.proposalIndex) li.className = 'current';
    li.onclick = () => { S.proposalIndex = i; reviewProposal(); };
    list.appendChild(li);
  });
  const cur = S.proposals[S.proposalIndex];
  $('proposal-current').textContent = cur ? `reviewing clip:${cur.id} ${cur.symbol}` : 'no proposals';
  $('inout').textContent = `in ${S.markIn ?? '–'} out ${S.markOut ?? '–'}`;
  const legend = S.info.terminals.slice(0, 9).map((t, i) => `${i + 1} ${t}`).join(' · ');
  $('legend').textContent = legend;
}

function reviewProposal() {
  const p = S.proposals[S.proposalIndex];
  if (!p) return;
  S.selected = p.id;
  seek(p.first);
  S.view0 = Math.max(0, p.first - (p.end - p.first));
  S.view1 = Math.min(S.take.frames, p.end + (p.end - p.first));
  renderPanels();
}

// ---------- timeline ----------
const tl = $('timeline');
const tctx = tl.getContext('2d');
const hatch = (() => {
  const c = document.createElement('canvas'); c.width = c.height = 8;
  const x = c.getContext('2d'); x.strokeStyle = 'rgba(0,0,0,0.45)'; x.lineWidth = 2;
  x.beginPath(); x.moveTo(0, 8); x.lineTo(8, 0); x.stroke();
  return tctx.createPattern(c, 'repeat');
})();
const fx = (frame) => ((frame - S.view0) / (S.view1 - S.view0)) * tl.width;
const xf = (x) => S.view0 + (x / tl.width) * (S.view1 - S.view0);

function drawTimeline() {
  const W = tl.width, H = tl.height, dpr = window.devicePixelRatio;
  tctx.clearRect(0, 0, W, H);
  if (!S.take) return;
  tctx.font = `${11 * dpr}px system-ui`;
  // ruler
  tctx.fillStyle = '#888';
  const span = S.view1 - S.view0;
  const step = Math.pow(10, Math.ceil(Math.log10(span / 10)));
  for (let f = Math.ceil(S.view0 / step) * step; f < S.view1; f += step) {
    tctx.fillRect(fx(f), 0, 1, 6 * dpr);
    tctx.fillText(String(f), fx(f) + 2, 14 * dpr);
  }
  // in/out
  if (S.markIn != null) {
    const a = fx(S.markIn), b = S.markOut != null ? fx(S.markOut) : fx(S.frame);
    tctx.fillStyle = 'rgba(120,180,255,0.18)';
    tctx.fillRect(Math.min(a, b), 18 * dpr, Math.abs(b - a), H - 18 * dpr);
  }
  // clips
  const y0 = 22 * dpr, h = 50 * dpr;
  const bad = S.validation && S.validation.violation ? S.validation.violation.clip : null;
  for (const c of S.clips) {
    const a = fx(c.first), b = fx(c.end);
    if (b < 0 || a > W) continue;
    tctx.globalAlpha = c.status === 'confirmed' ? 1 : 0.55;
    tctx.fillStyle = symbolColor(c.symbol);
    tctx.fillRect(a, y0, b - a - 1, h);
    if (c.status !== 'confirmed') { tctx.fillStyle = hatch; tctx.fillRect(a, y0, b - a - 1, h); }
    tctx.globalAlpha = 1;
    if (c.id === S.selected) { tctx.strokeStyle = '#fff'; tctx.lineWidth = 2 * dpr; tctx.strokeRect(a + 1, y0 + 1, b - a - 3, h - 2); }
    if (c.id === bad) { tctx.strokeStyle = '#ff3030'; tctx.lineWidth = 3 * dpr; tctx.strokeRect(a + 2, y0 + 2, b - a - 5, h - 4); }
    tctx.fillStyle = '#111';
    if (b - a > 20) tctx.fillText(c.symbol, a + 3, y0 + 16 * dpr, b - a - 6);
  }
  // events
  for (const e of S.events) {
    const x = fx(e.frame);
    if (x < 0 || x > W) continue;
    const contact = e.kind.startsWith('contact_') || e.kind.startsWith('lift_');
    tctx.fillStyle = contact ? (e.kind.endsWith('left') ? '#3a8' : '#38a') : '#ffd24a';
    const ey = contact ? (e.kind.endsWith('left') ? 80 : 88) * dpr : 76 * dpr;
    tctx.fillRect(x, ey, contact ? 1 : 2 * dpr, contact ? 6 * dpr : 20 * dpr);
  }
  // playhead
  tctx.fillStyle = '#f44';
  tctx.fillRect(fx(S.frame), 0, 2, H);
}

let drag = null;
tl.addEventListener('wheel', (e) => {
  e.preventDefault();
  const dpr = window.devicePixelRatio;
  const at = xf(e.offsetX * dpr);
  const k = e.deltaY > 0 ? 1.25 : 0.8;
  let a = at - (at - S.view0) * k, b = at + (S.view1 - at) * k;
  if (b - a < 20) return;
  S.view0 = Math.max(0, a); S.view1 = Math.min(S.take.frames, b);
}, { passive: false });
tl.addEventListener('mousedown', (e) => { drag = { x: e.offsetX, v0: S.view0, v1: S.view1, moved: false }; });
window.addEventListener('mousemove', (e) => {
  if (!drag) return;
  const dx = (e.offsetX - drag.x) * window.devicePixelRatio;
  if (Math.abs(dx) > 3) drag.moved = true;
  if (!drag.moved) return;
  const df = (dx / tl.width) * (drag.v1 - drag.v0);
  const span = drag.v1 - drag.v0;
  S.view0 = Math.min(Math.max(0, drag.v0 - df), S.take.frames - span);
  S.view1 = S.view0 + span;
});
window.addEventListener('mouseup', (e) => {
  if (drag && !drag.moved && e.target === tl) {
    const f = Math.round(xf(e.offsetX * window.devicePixelRatio));
    const hit = S.clips.find((c) => f >= c.first && f < c.end);
    S.selected = hit ? hit.id : null;
    seek(f);
    renderPanels();
    refreshRelationTargets();
  }
  drag = null;
});

// ---------- playback ----------
function seek(frame) {
  S.frame = Math.max(0, Math.min(S.take.frames - 1, frame));
  if (S.playing) { S.playStart = performance.now(); S.playFrame0 = S.frame; }
}
function togglePlay() {
  S.playing = !S.playing;
  S.playStart = performance.now();
  S.playFrame0 = S.frame;
  $('play').textContent = S.playing ? '❚❚' : '▶';
  document.body.dataset.playing = S.playing ? '1' : '0';
}
function tick(now) {
  if (S.take) {
    if (S.playing) {
      const f = S.playFrame0 + ((now - S.playStart) / 1000) * S.speed / S.take.frame_time;
      S.frame = f % S.take.frames;
    }
    const f = Math.floor(S.frame);
    $('frame').textContent = String(f);
    $('time').textContent = `${(f * S.take.frame_time).toFixed(2)} s`;
    if (document.activeElement !== $('scrub')) $('scrub').value = String(f);
    drawPose();
    drawTimeline();
  }
  controls.update();
  if (renderer) renderer.render(scene, camera);
  requestAnimationFrame(tick);
}

// ---------- edits ----------
function current() { return Math.floor(S.frame); }

async function assignSymbol(symbol) {
  if (!S.info.terminals.includes(symbol)) { setStatus(`'${symbol}' is not a terminal of the grammar`, 'error'); return; }
  const c = selectedClip();
  if (S.markIn != null && S.markOut != null && S.markOut > S.markIn) {
    const created = await edit(() => api('POST', '/api/clips', { take: S.take.id, first: S.markIn, end: S.markOut, symbol }));
    if (created) { S.selected = created.id; S.markIn = S.markOut = null; setStatus(`created clip:${created.id} ${symbol}`); renderPanels(); }
  } else if (c) {
    const out = await edit(() => api('PATCH', `/api/clips/${c.id}`, { row_version: c.row_version, symbol }));
    if (out) setStatus(`labelled clip:${c.id} ${symbol}`);
  } else {
    setStatus('select a clip, or set in and out with [ and ] first', 'error');
  }
}
async function confirmSelected() {
  const c = selectedClip();
  if (!c) return;
  const out = await edit(() => api('POST', `/api/clips/${c.id}/confirm`, { row_version: c.row_version }));
  if (out) setStatus(`confirmed clip:${c.id}`);
}
async function splitSelected() {
  const c = selectedClip();
  if (!c) return;
  const out = await edit(() => api('POST', `/api/clips/${c.id}/split`, { row_version: c.row_version, frame: current() }));
  if (out) setStatus(`split clip:${c.id} at ${current()} → clip:${out.added.id}`);
}
async function mergeSelected() {
  const c = selectedClip();
  if (!c) return;
  const next = S.clips.find((o) => o.id !== c.id && o.symbol === c.symbol && o.first >= c.first && o.first <= c.end);
  if (!next) { setStatus('no adjacent clip of the same symbol to merge with', 'error'); return; }
  const out = await edit(() => api('POST', '/api/clips/merge', { a: c.id, b: next.id, row_version_a: c.row_version, row_version_b: next.row_version }));
  if (out) setStatus(`merged clip:${next.id} into clip:${c.id}`);
}
async function removeSelected() {
  const c = selectedClip();
  if (!c) return;
  const out = await edit(() => api('DELETE', `/api/clips/${c.id}?row_version=${c.row_version}`));
  if (out) setStatus(`removed clip:${c.id} (Ctrl+Z brings it back)`);
}
async function addEvent() {
  const kind = $('event-kind').value.trim() || 'key';
  const out = await edit(() => api('POST', '/api/events', { take: S.take.id, frame: current(), kind }));
  if (out) setStatus(`event ${kind} at frame ${out.frame}`);
}
async function undo() {
  const out = await edit(() => api('POST', '/api/undo'));
  if (out) setStatus(`undid '${out.command}' (${out.rows} row(s))`);
}
async function relate() {
  const c = selectedClip();
  const b = Number($('rel-b').value);
  if (!c || !b) { setStatus('select clip A on the timeline and clip B in the list', 'error'); return; }
  const out = await edit(() => api('POST', '/api/relations', { a: c.id, b, kind: $('rel-kind').value }));
  if (out) {
    $('rel-result').textContent = `relation:${out.id} ${out.kind}: Δt ${out.dt.toFixed(3)} s, B at x ${out.rel_x.toFixed(2)} m (left), z ${out.rel_z.toFixed(2)} m (ahead), heading ${out.rel_heading_deg.toFixed(1)}°`;
  }
}
async function acceptProposal() {
  const p = S.proposals[S.proposalIndex];
  if (!p) return;
  S.selected = p.id;
  const out = await edit(() => api('POST', `/api/clips/${p.id}/confirm`, { row_version: p.row_version }));
  if (out) { setStatus(`accepted clip:${p.id} ${p.symbol}`); reviewProposal(); }
}
function correctProposal() {
  reviewProposal();
  openTypeAhead();
}

function openTypeAhead() {
  const input = $('symbol-input');
  input.value = '';
  input.focus();
}
$('symbol-input').addEventListener('keydown', async (e) => {
  if (e.key === 'Enter') {
    e.preventDefault();
    const typed = e.target.value.trim();
    const match = S.info.terminals.find((t) => t === typed) || S.info.terminals.find((t) => t.startsWith(typed));
    e.target.blur();
    if (match) await assignSymbol(match);
    else setStatus(`no terminal starts with '${typed}'`, 'error');
  } else if (e.key === 'Escape') {
    e.target.blur();
  }
  e.stopPropagation();
});
$('event-kind').addEventListener('keydown', (e) => { if (e.key === 'Enter' || e.key === 'Escape') e.target.blur(); e.stopPropagation(); });

document.addEventListener('keydown', async (e) => {
  if (!S.take) return;
  const tag = document.activeElement && document.activeElement.tagName;
  if (tag === 'INPUT' && document.activeElement.type !== 'range') return;
  if (e.ctrlKey && (e.key === 'z' || e.key === 'Z')) { e.preventDefault(); await undo(); return; }
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const key = e.key;
  if (key === ' ') { e.preventDefault(); togglePlay(); }
  else if (key === 'ArrowRight') { e.preventDefault(); seek(current() + (e.shiftKey ? 10 : 1)); }
  else if (key === 'ArrowLeft') { e.preventDefault(); seek(current() - (e.shiftKey ? 10 : 1)); }
  else if (key === '[') { S.markIn = current(); if (S.markOut != null && S.markOut <= S.markIn) S.markOut = null; S.selected = null; renderPanels(); }
  else if (key === ']') { S.markOut = current() + 1; renderPanels(); }
  else if (/^[1-9]$/.test(key)) { const t = S.info.terminals[Number(key) - 1]; if (t) await assignSymbol(t); }
  else if (key === '/') { e.preventDefault(); openTypeAhead(); }
  else if (key === 's' || key === 'S') await splitSelected();
  else if (key === 'm' || key === 'M') await mergeSelected();
  else if (key === 'e' || key === 'E') await addEvent();
  else if (key === 'Enter') { e.preventDefault(); await confirmSelected(); }
  else if (key === 'Delete' || key === 'Backspace') await removeSelected();
  else if (key === 'Tab') {
    e.preventDefault();
    const i = S.clips.findIndex((c) => c.id === S.selected);
    const next = S.clips[(i + 1) % Math.max(S.clips.length, 1)];
    if (next) { S.selected = next.id; seek(next.first); renderPanels(); await refreshRelationTargets(); }
  }
  else if (key === 'a' || key === 'A') await acceptProposal();
  else if (key === 'c' || key === 'C') correctProposal();
  else if (key === 'n' || key === 'N') { S.proposalIndex = (S.proposalIndex + 1) % Math.max(S.proposals.length, 1); reviewProposal(); }
  else if (key === 'r' || key === 'R') await relate();
  else if (key === 'f' || key === 'F') { S.follow = !S.follow; $('follow').checked = S.follow; }
  else if (key === '?') $('help').classList.toggle('hidden');
  else if (key === 'Escape') $('help').classList.add('hidden');
});

// ---------- controls ----------
$('play').onclick = () => togglePlay();
$('scrub').oninput = (e) => seek(Number(e.target.value));
$('speed').onchange = (e) => { S.speed = Number(e.target.value); seek(current()); e.target.blur(); };
$('follow').onchange = (e) => { S.follow = e.target.checked; e.target.blur(); };
$('help-button').onclick = () => $('help').classList.toggle('hidden');
$('label-button').onclick = () => { const v = $('symbol-input').value.trim(); if (v) assignSymbol(v); };
$('confirm-button').onclick = () => confirmSelected();
$('event-button').onclick = () => addEvent();
$('relate-button').onclick = () => relate();
$('accept-button').onclick = () => acceptProposal();
$('correct-button').onclick = () => correctProposal();
$('skip-button').onclick = () => { S.proposalIndex = (S.proposalIndex + 1) % Math.max(S.proposals.length, 1); reviewProposal(); };
$('take-select').onchange = (e) => openTake(Number(e.target.value));

async function main() {
  if (token) $('board-link').href = `/board.html?token=${encodeURIComponent(token)}`;
  resize();
  requestAnimationFrame(tick);
  try {
    S.info = await api('GET', '/api/info');
    const dl = $('terminals');
    for (const t of S.info.terminals) { const o = document.createElement('option'); o.value = t; dl.appendChild(o); }
    S.takes = await api('GET', '/api/takes');
    const sel = $('take-select');
    for (const t of S.takes) {
      const o = document.createElement('option');
      o.value = t.id; o.textContent = `take:${t.id} ${t.name}`;
      sel.appendChild(o);
    }
    if (!S.takes.length) { setStatus('the database has no takes; mogra import some first'); return; }
    const wanted = Number(params.get('take')) || S.takes[0].id;
    sel.value = String(wanted);
    await openTake(wanted);
    // A link from the tactics board names the clip an action came from: select it and go there.
    const clip = Number(params.get('clip')), frame = Number(params.get('frame'));
    if (clip && S.clips.some((c) => c.id === clip)) { S.selected = clip; renderPanels(); }
    if (params.has('frame') && frame >= 0) seek(frame);
  } catch (err) {
    setStatus(err.message, 'error');
  }
}
main();
