// Moving around a take: seeking, playback (with a loop over the selected clip), selecting clips
// and stepping through them and through the proposal queue. The timeline follows.
import { S, $, hooks, selectedClip, currentFrame } from './state.js';
import { ensureVisible, followPlayhead, fx } from './timeline.js';

export function seek(frame, { follow = true } = {}) {
  S.frame = Math.max(0, Math.min(S.take.frames - 1, frame));
  if (S.playing) { S.playStart = performance.now(); S.playFrame0 = S.frame; }
  if (follow) ensureVisible(S.frame, S.frame + 1);
}

// The range a loop plays: the in/out marks when both are set, else the selected clip.
function loopRange() {
  if (S.markIn != null && S.markOut != null && S.markOut > S.markIn) return { first: S.markIn, end: S.markOut };
  const c = selectedClip();
  return c ? { first: c.first, end: c.end } : null;
}

export function togglePlay() {
  S.playing = !S.playing;
  if (S.playing && S.loop) {
    const r = loopRange();
    if (r && (S.frame < r.first || S.frame >= r.end)) S.frame = r.first;
  }
  S.playStart = performance.now();
  S.playFrame0 = S.frame;
  $('play').textContent = S.playing ? '❚❚' : '▶';
  document.body.dataset.playing = S.playing ? '1' : '0';
}

export function toggleLoop() {
  S.loop = !S.loop;
  $('loop').checked = S.loop;
  document.body.dataset.loop = S.loop ? '1' : '0';
  const r = S.loop ? loopRange() : null;
  return r;
}

// Advances playback to wall-clock time `now` (the take's true frame rate, not render ticks).
export function advance(now) {
  if (!S.playing) { S.loopRange = S.loop ? loopRange() : null; return; }
  // (a frame's timestamp can precede the key press that started playback: never run backwards)
  const elapsed = Math.max(0, ((now - S.playStart) / 1000) * S.speed / S.take.frame_time);
  const r = S.loop ? loopRange() : null;
  S.loopRange = r;
  if (r) {
    const length = r.end - r.first;
    const start = S.playFrame0 >= r.first && S.playFrame0 < r.end ? S.playFrame0 - r.first : 0;
    S.frame = r.first + ((start + elapsed) % length);
    ensureVisible(r.first, r.end);
  } else {
    S.frame = (S.playFrame0 + elapsed) % S.take.frames;
    followPlayhead();
  }
}

// Selects a clip (or nothing) and brings it into view (`reveal`); with `zoom`, a clip too narrow
// to see at this zoom is zoomed to (proposal review).
export function select(id, { seekTo = true, reveal = true, zoom = false } = {}) {
  S.selected = id;
  const c = selectedClip();
  if (c) {
    if (seekTo) seek(c.first, { follow: false });
    if (reveal) ensureVisible(c.first, c.end);
    if (zoom && fx(c.end) - fx(c.first) < 24 * window.devicePixelRatio) {
      const span = Math.max((c.end - c.first) * 10, 60);
      S.view0 = Math.max(0, Math.min(c.first - span / 3, S.take.frames - span));
      S.view1 = Math.min(S.take.frames, S.view0 + span);
    }
  }
  hooks.render();
  hooks.selectionChanged();
}

export function stepClip(direction) {
  if (!S.clips.length) return;
  const i = S.clips.findIndex((c) => c.id === S.selected);
  let j;
  if (i < 0) {
    // from the playhead: the first clip after it (or the last before it)
    const f = currentFrame();
    j = direction > 0 ? S.clips.findIndex((c) => c.first >= f) : S.clips.findLastIndex((c) => c.first < f);
    if (j < 0) j = direction > 0 ? 0 : S.clips.length - 1;
  } else {
    j = (i + direction + S.clips.length) % S.clips.length;
  }
  select(S.clips[j].id);
}

export function reviewProposal() {
  const p = S.proposals[S.proposalIndex];
  if (!p) { hooks.render(); return; }
  select(p.id, { zoom: true });
}
export function stepProposal(direction) {
  const n = Math.max(S.proposals.length, 1);
  S.proposalIndex = (S.proposalIndex + direction + n) % n;
  reviewProposal();
}
