// The timeline canvas: the take's clips as blocks coloured by symbol (runs of one symbol labelled
// once, abbreviated to fit), the event ticks above the playhead, the in/out range; wheel zoom,
// drag pan, click select. The view follows the playhead and the selection.
import { S, $, hooks, symbolColor, abbreviations, isContact, symbolNames } from './state.js';

const tl = $('timeline');
const ctx = tl.getContext('2d');
const hatch = (() => {
  const c = document.createElement('canvas'); c.width = c.height = 8;
  const x = c.getContext('2d'); x.strokeStyle = 'rgba(0,0,0,0.45)'; x.lineWidth = 2;
  x.beginPath(); x.moveTo(0, 8); x.lineTo(8, 0); x.stroke();
  return ctx.createPattern(c, 'repeat');
})();
// Lanes, CSS pixels from the top.
const lane = { ruler: 16, clipTop: 20, clipHeight: 48, keyTop: 72, contactTop: 92, bottom: 110 };
const minSpan = 20;

export const fx = (frame) => ((frame - S.view0) / (S.view1 - S.view0)) * tl.width;
export const xf = (x) => S.view0 + (x / tl.width) * (S.view1 - S.view0);

export function resizeTimeline() {
  tl.width = tl.clientWidth * window.devicePixelRatio;
  tl.height = tl.clientHeight * window.devicePixelRatio;
}

function setView(v0, v1) {
  const frames = S.take.frames;
  let span = Math.max(Math.min(v1 - v0, frames), Math.min(minSpan, frames));
  v0 = Math.min(Math.max(0, v0), frames - span);
  S.view0 = v0;
  S.view1 = v0 + span;
}
export function showAll() { setView(0, S.take.frames); }
export function zoomAround(frame, factor) {
  const a = frame - (frame - S.view0) * factor, b = frame + (S.view1 - frame) * factor;
  if (b - a < minSpan) return;
  setView(a, b);
}

// Brings [first, end) into view: pans by the least amount when it fits, else zooms out to it.
export function ensureVisible(first, end) {
  const span = S.view1 - S.view0;
  if (first >= S.view0 && end <= S.view1) return;
  const length = end - first;
  if (length > span * 0.9) {
    const pad = Math.max(length * 0.05, 1);
    setView(first - pad, end + pad);
  } else if (first < S.view0) {
    setView(first - span * 0.05, first - span * 0.05 + span);
  } else {
    setView(end + span * 0.05 - span, end + span * 0.05);
  }
}
// During playback the view pages forward (or back, after a loop) when the playhead leaves it.
export function followPlayhead() {
  const f = S.frame, span = S.view1 - S.view0;
  if (f >= S.view0 && f < S.view1) return;
  setView(f - span * 0.05, f - span * 0.05 + span);
}

// Runs of adjacent clips with one symbol: labelled once ("walk ×12"), so that a long take shows
// its labels without zooming even when each half-cycle block is a few pixels wide.
function labelRuns(clips) {
  const runs = [];
  for (const c of clips) {
    const last = runs[runs.length - 1];
    if (last && last.symbol === c.symbol && c.first <= last.end + 1 && c.first >= last.first) {
      last.end = Math.max(last.end, c.end);
      last.clips.push(c);
    } else {
      runs.push({ symbol: c.symbol, first: c.first, end: c.end, clips: [c] });
    }
  }
  return runs;
}

let abbrev = new Map(), abbrevKey = '';
export function shortName(symbol) {
  const names = symbolNames();
  const key = names.join(' ');
  if (key !== abbrevKey) { abbrev = abbreviations(names); abbrevKey = key; }
  return abbrev.get(symbol) || symbol;
}
// Runs whose every clip has room for the full name are labelled clip by clip instead.
function labelUnits(dpr) {
  const units = [];
  for (const run of labelRuns(S.clips)) {
    const need = ctx.measureText(run.symbol).width + 3 * dpr;
    if (run.clips.length > 1 && run.clips.every((c) => fx(c.end) - fx(c.first) >= need)) {
      for (const c of run.clips) units.push({ symbol: c.symbol, first: c.first, end: c.end, clips: [c] });
    } else {
      units.push(run);
    }
  }
  return units;
}

function drawLabels(dpr) {
  S.drawnLabels = [];
  const W = tl.width;
  ctx.font = `600 ${11 * dpr}px system-ui`;
  ctx.lineJoin = 'round';
  for (const run of labelUnits(dpr)) {
    const a = Math.max(fx(run.first), 0), b = Math.min(fx(run.end), W);
    const room = b - a - 3 * dpr;
    if (room <= 0) continue;
    const n = run.clips.length;
    const texts = [...(n > 1 ? [`${run.symbol} ×${n}`] : []), run.symbol, shortName(run.symbol)];
    const text = texts.find((t) => ctx.measureText(t).width <= room);
    if (!text) continue;
    const y = (lane.clipTop + 15) * dpr;
    ctx.strokeStyle = 'rgba(0,0,0,0.75)'; ctx.lineWidth = 3 * dpr;
    ctx.strokeText(text, a + 2 * dpr, y);
    ctx.fillStyle = '#fff';
    ctx.fillText(text, a + 2 * dpr, y);
    S.drawnLabels.push({ text, symbol: run.symbol, first: run.first, end: run.end, ids: run.clips.map((c) => c.id) });
  }
}

// A clip's block at rows [y, y + h) of the canvas: its symbol's colour, hatched and dim while
// proposed. Returns its width, or null when it is off screen.
export function drawClipBlock(c, y, h) {
  const a = fx(c.first), b = fx(c.end);
  if (b < 0 || a > tl.width) return null;
  const w = Math.max(b - a - 1, 1);
  ctx.globalAlpha = c.status === 'confirmed' ? 1 : 0.55;
  ctx.fillStyle = symbolColor(c.symbol);
  ctx.fillRect(a, y, w, h);
  if (c.status !== 'confirmed') { ctx.fillStyle = hatch; ctx.fillRect(a, y, w, h); }
  ctx.globalAlpha = 1;
  return w;
}

export function drawTimeline() {
  const W = tl.width, H = tl.height, dpr = window.devicePixelRatio;
  ctx.clearRect(0, 0, W, H);
  if (!S.take) return;
  ctx.font = `${11 * dpr}px system-ui`;
  // ruler
  ctx.fillStyle = '#888';
  const span = S.view1 - S.view0;
  // about ten ticks, at 1, 2 or 5 × 10^k frames
  const raw = span / 10, unit = Math.pow(10, Math.floor(Math.log10(Math.max(raw, 1))));
  const step = Math.max(1, [1, 2, 5, 10].map((m) => m * unit).find((v) => v >= raw));
  for (let f = Math.ceil(S.view0 / step) * step; f < S.view1; f += step) {
    ctx.fillRect(fx(f), 0, 1, 6 * dpr);
    ctx.fillText(String(f), fx(f) + 2, 14 * dpr);
  }
  // in/out
  if (S.markIn != null) {
    const a = fx(S.markIn), b = S.markOut != null ? fx(S.markOut) : fx(S.frame);
    ctx.fillStyle = 'rgba(120,180,255,0.18)';
    ctx.fillRect(Math.min(a, b), lane.ruler * dpr, Math.abs(b - a), H - lane.ruler * dpr);
  }
  // clips
  const y0 = lane.clipTop * dpr, h = lane.clipHeight * dpr;
  const bad = S.validation && S.validation.violation ? S.validation.violation.clip : null;  // "clip:N" (docs/json.md)
  for (const c of S.clips) {
    const a = fx(c.first), w = drawClipBlock(c, y0, h);
    if (w == null) continue;
    if (c.ref === bad) { ctx.strokeStyle = '#ff3030'; ctx.lineWidth = 3 * dpr; ctx.strokeRect(a + 2, y0 + 2, w - 4, h - 4); }
  }
  const sel = S.clips.find((c) => c.id === S.selected);
  if (sel) {
    const a = fx(sel.first), b = fx(sel.end);
    ctx.strokeStyle = '#fff'; ctx.lineWidth = 2 * dpr;
    ctx.strokeRect(a + 1, y0 + 1, Math.max(b - a - 3, 1), h - 2);
  }
  drawLabels(dpr);
  if (hooks.drawOverlay) hooks.drawOverlay(ctx, { W, dpr, y0, h });  // a compared track (agreement.js)
  // loop range
  if (S.loop && S.loopRange) {
    const a = fx(S.loopRange.first), b = fx(S.loopRange.end);
    ctx.fillStyle = '#7fd3ff';
    ctx.fillRect(a, y0 + h + 1 * dpr, b - a, 2 * dpr);
  }
  // playhead line, under the event marks so that a new event at the current frame shows
  const px = fx(S.frame);
  ctx.fillStyle = '#f44';
  ctx.fillRect(px - dpr, 0, 2 * dpr, H);
  // events
  for (const e of S.events) {
    const x = fx(e.frame);
    if (x < -8 * dpr || x > W + 8 * dpr) continue;
    if (isContact(e.kind)) {
      const left = e.kind.endsWith('left');
      ctx.fillStyle = left ? '#3c9' : '#39c';
      ctx.fillRect(x - dpr / 2, (lane.contactTop + (left ? 0 : 8)) * dpr, Math.max(dpr, 1), 7 * dpr);
    } else {
      // a downward triangle with a dark outline and a stem: wider than the playhead
      const top = lane.keyTop * dpr, r = 5 * dpr;
      ctx.beginPath();
      ctx.moveTo(x - r, top); ctx.lineTo(x + r, top); ctx.lineTo(x, top + 2 * r); ctx.closePath();
      ctx.fillStyle = e.id === S.selectedEvent ? '#fff' : '#ffd24a';
      ctx.strokeStyle = '#111'; ctx.lineWidth = dpr;
      ctx.fill(); ctx.stroke();
      ctx.fillRect(x - dpr / 2, top + 2 * r, dpr, (lane.contactTop - lane.keyTop - 10) * dpr);
    }
  }
  // the playhead's head on the ruler
  ctx.fillStyle = '#f44';
  ctx.beginPath();
  ctx.moveTo(px - 5 * dpr, 0); ctx.lineTo(px + 5 * dpr, 0); ctx.lineTo(px, 7 * dpr); ctx.closePath();
  ctx.fill();
}

// Pointer: wheel zooms around the pointer, drag pans, a click selects the clip under it and seeks.
export function initTimeline(onClick) {
  let drag = null;
  tl.addEventListener('wheel', (e) => {
    e.preventDefault();
    if (!S.take) return;
    zoomAround(xf(e.offsetX * window.devicePixelRatio), e.deltaY > 0 ? 1.25 : 0.8);
  }, { passive: false });
  // A tooltip names the clip and the events under the pointer (blocks too narrow for a label).
  tl.addEventListener('mousemove', (e) => {
    if (!S.take || drag) return;
    const f = Math.floor(xf(e.offsetX * window.devicePixelRatio));
    const c = S.clips.find((o) => f >= o.first && f < o.end);
    const near = S.events.filter((ev) => Math.abs(fx(ev.frame) - e.offsetX * window.devicePixelRatio) <= 4 * window.devicePixelRatio);
    const parts = [`frame ${f}`];
    if (c) parts.push(`clip:${c.id} ${c.symbol} [${c.first}, ${c.end}) ${c.status}`);
    for (const ev of near.slice(0, 4)) parts.push(`event:${ev.id} ${ev.kind} at ${ev.frame}`);
    tl.title = parts.join('\n');
  });
  tl.addEventListener('mousedown', (e) => { drag = { x: e.clientX, v0: S.view0, v1: S.view1, moved: false }; });
  window.addEventListener('mousemove', (e) => {
    if (!drag || !S.take) return;
    const dx = (e.clientX - drag.x) * window.devicePixelRatio;
    if (Math.abs(dx) > 3) drag.moved = true;
    if (!drag.moved) return;
    const df = (dx / tl.width) * (drag.v1 - drag.v0);
    setView(drag.v0 - df, drag.v1 - df);
  });
  window.addEventListener('mouseup', (e) => {
    if (drag && !drag.moved && e.target === tl && S.take) {
      const f = Math.round(xf(e.offsetX * window.devicePixelRatio));
      onClick(f);
    }
    drag = null;
  });
}
