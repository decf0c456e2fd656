// The drawing: a diagram in the documented JSON format (docs/diagram-format.md) edited on the
// SVG court with the mouse and with the keyboard, with undo/redo. The model *is* the diagram:
// `editor.diagram` is what is saved, downloaded, checked and synthesised.
//
// Keyboard: a court cursor (arrows; Shift ×4, Alt ÷5) and Enter act like a click there, so every
// tool works without the mouse; Tab jumps the cursor to the next player; G grabs the selected
// player or path end, arrows move it and Enter drops it (docs/board.md lists every key).
import {
  svg, drawCourt, pointsAttr, trimmed, arrowHead, zigzag, feintInPlace, midpoint, kPlayerRadius,
} from '/board-court.js';

export const TOOLS = {
  select: { key: 'v', label: 'Select', hint: 'click or drag players and path points' },
  offense: { key: 'a', label: 'Attacker', hint: 'click the court to place an attacker' },
  defense: { key: 'd', label: 'Defender', hint: 'click the court to place a defender (marks the nearest free attacker)' },
  mark: { key: 'k', label: 'Marks', hint: 'click a defender, then the attacker it marks (or the floor: nobody)' },
  move: { key: 'm', label: 'Move', hint: 'click a player, then points; click the last point again to finish' },
  run: { key: 'r', label: 'Run', hint: 'a move with style run: player, points, last point again' },
  walk: { key: 'w', label: 'Walk', hint: 'a move with style walk: player, points, last point again' },
  dribble: { key: 'b', label: 'Dribble', hint: 'the ball holder dribbles: player, points, last point again' },
  pass: { key: 'p', label: 'Pass', hint: 'click the passer, then the receiver' },
  shoot: { key: 's', label: 'Shoot', hint: 'click the shooter' },
  screen: { key: 't', label: 'Screen', hint: 'click the screener, points on the way (optional), then the defender screened' },
  feint: { key: 'z', label: 'Feint', hint: 'click the player, zigzag points (optional), click the last point (or the player) again' },
};
const MOVE_STYLE = { move: undefined, run: 'run', walk: 'walk', dribble: 'dribble' };
const kFinishDistance = 0.2;  // a click this close to the last point finishes a path
const kHitLine = 0.3;

const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);
const round = (v) => Math.round(v * 100) / 100;  // centimetres in the JSON
const clone = (v) => JSON.parse(JSON.stringify(v));
function segmentDistance(p, a, b) {
  const dx = b[0] - a[0], dz = b[1] - a[1], l2 = dx * dx + dz * dz;
  const t = l2 > 0 ? Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / l2)) : 0;
  return Math.hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dz));
}
function polylineDistance(p, pts) {
  let best = Infinity;
  for (let i = 1; i < pts.length; ++i) best = Math.min(best, segmentDistance(p, pts[i - 1], pts[i]));
  return pts.length === 1 ? dist(p, pts[0]) : best;
}

export function actorOf(e) { return e.type === 'pass' ? e.from : e.player; }
export function describeElement(e, i) {
  const n = `element ${i + 1}`;
  switch (e.type) {
    case 'pass': return `${n} (pass ${e.from} → ${e.to})`;
    case 'screen': return `${n} (screen ${e.player} on ${e.defender})`;
    default: return `${n} (${e.type} ${e.player})`;
  }
}

export function emptyDiagram() {
  return { name: 'New play', description: '', court: { rim: [0, 0] }, players: [], elements: [] };
}

// Steps made explicit (the default is the element's 1-based position), so that editing one
// element's step never moves another.
export function normalise(diagram) {
  const d = clone(diagram);
  d.court = d.court || { rim: [0, 0] };
  d.players = d.players || [];
  d.elements = (d.elements || []).map((e, i) => ({ ...e, step: Number.isInteger(e.step) ? e.step : i + 1 }));
  return d;
}

export class BoardEditor {
  constructor(svgEl, court, { onChange = () => {}, onSelect = () => {}, onHint = () => {} } = {}) {
    this.svg = svgEl;
    this.court = court;
    this.onChange = onChange;
    this.onSelect = onSelect;
    this.onHint = onHint;
    this.diagram = emptyDiagram();
    this.undoStack = [];
    this.redoStack = [];
    this.tool = 'select';
    this.selection = null;  // {kind: 'player', id} | {kind: 'element', index}
    this.pending = null;    // an element being drawn
    this.cursor = [0, 4];
    this.cursorShown = false;
    this.hover = null;      // court point under the mouse
    this.drag = null;
    this.grab = null;
    this.fault = null;      // {element, players} of the last check
    this.ballHolder = null;
    this.layers = {};
    this.build();
    this.render();
  }

  // ---------- setup ----------
  build() {
    const s = this.svg;
    s.innerHTML = '';
    const c = this.court;
    const m = 0.9;
    const x0 = -c.half_width - m, z0 = -c.rim_from_baseline - m;
    s.setAttribute('viewBox', `${x0} ${z0} ${2 * c.half_width + 2 * m} ${c.depth + 2 * m}`);
    for (const name of ['court', 'marks', 'elements', 'labels', 'players', 'handles', 'overlay']) {
      this.layers[name] = svg('g', { class: `layer-${name}` }, s);
    }
    svg('defs', {}, s);
    drawCourt(this.layers.court, c, this.diagram.court.rim);
    s.addEventListener('pointerdown', (e) => this.pointerDown(e));
    s.addEventListener('pointermove', (e) => this.pointerMove(e));
    s.addEventListener('pointerup', (e) => this.pointerUp(e));
    s.addEventListener('pointerleave', () => { this.hover = null; this.renderOverlay(); });
  }

  toCourt(event) {
    const pt = this.svg.createSVGPoint();
    pt.x = event.clientX; pt.y = event.clientY;
    const p = pt.matrixTransform(this.svg.getScreenCTM().inverse());
    return [p.x, p.y];
  }
  // Page coordinates of a court point (the end-to-end tests click there).
  toScreen(p) {
    const pt = this.svg.createSVGPoint();
    pt.x = p[0]; pt.y = p[1];
    const q = pt.matrixTransform(this.svg.getScreenCTM());
    return { x: q.x, y: q.y };
  }

  // ---------- model ----------
  load(diagram, label = 'load') {
    this.diagram = normalise(diagram);
    this.undoStack = [];
    this.redoStack = [];
    this.selection = null;
    this.pending = null;
    this.fault = null;
    this.layers.court.innerHTML = '';
    drawCourt(this.layers.court, this.court, this.diagram.court.rim);
    this.render();
    this.emit(label);
  }
  emit(label) {
    this.onChange(this.diagram, { label, editAt: performance.now() });
  }
  // Applies `mutate` to the diagram as one undoable edit.
  commit(label, mutate) {
    const before = JSON.stringify(this.diagram);
    mutate(this.diagram);
    if (JSON.stringify(this.diagram) === before) { this.render(); return; }
    this.undoStack.push(before);
    if (this.undoStack.length > 500) this.undoStack.shift();
    this.redoStack = [];
    this.render();
    this.emit(label);
  }
  // An edit made live (a drag) whose state before is `before`.
  commitFrom(before, label) {
    if (JSON.stringify(this.diagram) === before) return;
    this.undoStack.push(before);
    this.redoStack = [];
    this.render();
    this.emit(label);
  }
  undo() {
    if (!this.undoStack.length) return false;
    this.redoStack.push(JSON.stringify(this.diagram));
    this.diagram = JSON.parse(this.undoStack.pop());
    this.fixSelection();
    this.render();
    this.emit('undo');
    return true;
  }
  redo() {
    if (!this.redoStack.length) return false;
    this.undoStack.push(JSON.stringify(this.diagram));
    this.diagram = JSON.parse(this.redoStack.pop());
    this.fixSelection();
    this.render();
    this.emit('redo');
    return true;
  }
  fixSelection() {
    const s = this.selection;
    if (!s) return;
    if (s.kind === 'player' && !this.player(s.id)) this.select(null);
    if (s.kind === 'element' && s.index >= this.diagram.elements.length) this.select(null);
  }
  player(id) { return this.diagram.players.find((p) => p.id === id); }
  team(id) { const p = this.player(id); return p ? p.team : null; }
  nextId(team) {
    const prefix = team === 'offense' ? 'A' : 'D';
    for (let n = 1; ; ++n) if (!this.player(prefix + n)) return prefix + n;
  }
  lastStep() { return this.diagram.elements.reduce((m, e) => Math.max(m, e.step || 0), 0); }
  // Where each element starts (its player's circle or previous path end), and where every
  // player is after all elements.
  positions() {
    const at = new Map(this.diagram.players.map((p) => [p.id, p.start]));
    const starts = this.diagram.elements.map((e) => {
      const here = at.get(actorOf(e)) || [0, 0];
      if (e.path && e.path.length) at.set(e.player, e.path[e.path.length - 1]);
      return here;
    });
    return { starts, at };
  }
  // Where a player is once the elements so far are done (a new element starts there).
  endOf(id) { return this.positions().at.get(id); }

  addPlayer(team, p) {
    const id = this.nextId(team);
    this.commit(`add ${id}`, (d) => {
      const player = { id, team, start: [round(p[0]), round(p[1])] };
      if (team === 'defense') {
        const marked = new Set(d.players.filter((q) => q.marks).map((q) => q.marks));
        const attackers = d.players.filter((q) => q.team === 'offense');
        const free = attackers.filter((q) => !marked.has(q.id));
        const pool = free.length ? free : attackers;
        pool.sort((a, b) => dist(a.start, p) - dist(b.start, p));
        if (pool.length) player.marks = pool[0].id;
      }
      d.players.push(player);
    });
    this.select({ kind: 'player', id });
  }
  addElement(element) {
    const e = { ...element, step: this.lastStep() + 1 };
    this.commit(`add ${e.type}`, (d) => d.elements.push(e));
    this.select({ kind: 'element', index: this.diagram.elements.indexOf(e) });
  }
  removeSelection() {
    const s = this.selection;
    if (!s) return false;
    if (s.kind === 'player') {
      this.commit(`remove ${s.id}`, (d) => {
        d.players = d.players.filter((p) => p.id !== s.id);
        for (const p of d.players) if (p.marks === s.id) delete p.marks;
        d.elements = d.elements.filter((e) => ![e.player, e.from, e.to, e.defender].includes(s.id));
        for (const e of d.elements) if (e.blocked_by === s.id) delete e.blocked_by;
      });
    } else {
      this.commit(`remove element ${s.index + 1}`, (d) => d.elements.splice(s.index, 1));
    }
    this.select(null);
    return true;
  }
  // Changes a selected element's step and keeps the list in time order (stable).
  setStep(index, step) {
    const e = this.diagram.elements[index];
    if (!e || !Number.isInteger(step) || step < 1 || step > 9999) return;
    this.commit(`step ${step}`, (d) => {
      d.elements[index].step = step;
      const order = d.elements.map((x, i) => [x, i]).sort((a, b) => a[0].step - b[0].step || a[1] - b[1]);
      d.elements = order.map(([x]) => x);
    });
    this.select({ kind: 'element', index: this.diagram.elements.indexOf(e) });
  }
  // Sets (or, with undefined, removes) a field of the selected player or element.
  setField(field, value) {
    const s = this.selection;
    if (!s) return;
    this.commit(`set ${field}`, (d) => {
      const target = s.kind === 'player' ? d.players.find((p) => p.id === s.id) : d.elements[s.index];
      if (!target) return;
      if (value === undefined || value === '' || value === null) delete target[field];
      else target[field] = value;
      if (field === 'ball' && value) for (const p of d.players) if (p !== target) delete p.ball;
    });
  }
  setName(name) { this.commit('rename', (d) => { d.name = name; }); }

  select(selection) {
    this.selection = selection;
    this.render();
    this.onSelect(selection);
  }
  setTool(tool) {
    if (!TOOLS[tool]) return;
    this.tool = tool;
    this.pending = null;
    this.grab = null;
    this.onHint(TOOLS[tool].hint);
    this.render();
  }
  // The last check's fault, ball holder and players' kits (id → '#rrggbb': the server's one
  // palette, as in scene.glb; until a check answers, the team colours of board.css).
  setFault(fault, ballHolder, colours) {
    this.fault = fault;
    this.ballHolder = ballHolder;
    if (colours) this.colours = colours;
    this.render();
  }

  // The circle's attributes: a player's kit colour when the check gave one.
  kit(id, attrs) {
    const colour = this.colours && this.colours.get(id);
    if (colour && /^#[0-9a-f]{6}$/i.test(colour)) attrs.style = `fill: ${colour}`;
    return attrs;
  }

  // ---------- hit testing ----------
  // Where a click finds each player: its circle, and, for the tools that add an element, also
  // where it will be at the new element's step (the end of its last move or dribble), which is
  // where a coach clicks the receiver or the next passer. [{id, at}], later players first.
  pickPoints() {
    const d = this.diagram;
    const points = [];
    const ends = this.tool === 'select' ? null : this.positions().at;
    for (let i = d.players.length - 1; i >= 0; --i) {
      const pl = d.players[i];
      points.push({ id: pl.id, at: pl.start });
      const end = ends && ends.get(pl.id);
      if (end && dist(end, pl.start) > 1e-6) points.push({ id: pl.id, at: end });
    }
    return points;
  }
  // The player under court point p (the nearest pick point within reach), or null.
  playerAt(p) {
    let best = null, bestDistance = kPlayerRadius * 1.15;
    for (const q of this.pickPoints()) {
      const dd = dist(p, q.at);
      if (dd <= bestDistance) { best = q.id; bestDistance = dd; }
    }
    return best;
  }
  hit(p) {
    const d = this.diagram;
    const id = this.playerAt(p);
    if (id) return { kind: 'player', id };
    if (this.tool === 'select') {
      for (let i = d.elements.length - 1; i >= 0; --i) {
        const e = d.elements[i];
        for (let k = (e.path || []).length - 1; k >= 0; --k) {
          if (dist(p, e.path[k]) <= 0.28) return { kind: 'point', index: i, point: k };
        }
      }
    }
    const { starts } = this.positions();
    let best = null, bestDistance = kHitLine;
    d.elements.forEach((e, i) => {
      const dd = polylineDistance(p, this.elementPoints(e, starts[i]));
      if (dd < bestDistance) { best = { kind: 'element', index: i }; bestDistance = dd; }
    });
    return best;
  }
  elementPoints(e, start) {
    if (e.type === 'pass') return [start, this.endOfPassReceiver(e)];
    if (e.type === 'shoot') return [start, this.diagram.court.rim];
    return [start, ...(e.path || [])];
  }
  endOfPassReceiver(e) {
    // The receiver is where it stands when the pass is made.
    const at = new Map(this.diagram.players.map((p) => [p.id, p.start]));
    for (const x of this.diagram.elements) {
      if (x === e) break;
      if (x.path && x.path.length) at.set(x.player, x.path[x.path.length - 1]);
    }
    return at.get(e.to) || [0, 0];
  }

  // ---------- tools ----------
  // A click (or Enter at the cursor) at court point p.
  act(p) {
    const target = this.hit(p);
    const team = target && target.kind === 'player' ? this.team(target.id) : null;
    const t = this.tool;
    if (t === 'select') {
      if (!target) this.select(null);
      else if (target.kind === 'point') this.select({ kind: 'element', index: target.index });
      else this.select(target);
      return;
    }
    if (t === 'offense' || t === 'defense') {
      if (target && target.kind === 'player') this.select(target);
      else this.addPlayer(t, p);
      return;
    }
    if (t === 'mark') {
      if (!this.pending) {
        if (team === 'defense') { this.pending = { type: 'mark', player: target.id }; this.onHint(`${target.id} marks… (click an attacker, or the floor for nobody)`); this.render(); }
        else this.onHint('marks: click a defender first');
        return;
      }
      const defender = this.pending.player;
      this.pending = null;
      this.commit(`${defender} marks`, (d) => {
        const q = d.players.find((x) => x.id === defender);
        if (!q) return;
        if (team === 'offense') q.marks = target.id; else delete q.marks;
      });
      this.select({ kind: 'player', id: defender });
      return;
    }
    if (t === 'shoot') {
      if (team === 'offense') this.addElement({ type: 'shoot', player: target.id });
      else this.onHint('shoot: click an attacker');
      return;
    }
    if (t === 'pass') {
      if (!this.pending) {
        if (team === 'offense') { this.pending = { type: 'pass', from: target.id }; this.onHint(`${target.id} passes to… (click the receiver)`); this.render(); }
        else this.onHint('pass: click the passer (an attacker)');
        return;
      }
      if (team === 'offense' && target.id !== this.pending.from) {
        const from = this.pending.from;
        this.pending = null;
        this.addElement({ type: 'pass', from, to: target.id });
      } else {
        this.onHint('pass: click the receiver (another attacker); Esc cancels');
      }
      return;
    }
    // Paths: move / run / walk / dribble / screen / feint.
    if (!this.pending) {
      if (!target || target.kind !== 'player') { this.onHint(`${TOOLS[t].label.toLowerCase()}: click a player first`); return; }
      const type = t === 'screen' ? 'screen' : t === 'feint' ? 'feint' : 'move';
      this.pending = { type, player: target.id, path: [] };
      if (type === 'move' && MOVE_STYLE[t]) this.pending.style = MOVE_STYLE[t];
      this.onHint(type === 'screen' ? `${target.id} screens: points on the way, then click the defender`
        : `${target.id}: click points; click the last one again to finish`);
      this.render();
      return;
    }
    const pend = this.pending;
    if (pend.type === 'screen' && team === 'defense') {
      this.pending = null;
      const e = { type: 'screen', player: pend.player, defender: target.id };
      if (pend.path.length) e.path = pend.path;
      this.addElement(e);
      return;
    }
    const last = pend.path.length ? pend.path[pend.path.length - 1] : null;
    const onSelf = target && target.kind === 'player' && target.id === pend.player;
    const finishing = (last && dist(p, last) <= kFinishDistance) || (pend.type === 'feint' && onSelf && !last);
    if (finishing) {
      if (pend.type === 'screen') { this.onHint('screen: finish on the defender screened'); return; }
      this.pending = null;
      const e = { type: pend.type, player: pend.player };
      if (pend.path.length) e.path = pend.path;
      if (pend.style) e.style = pend.style;
      this.addElement(e);
      return;
    }
    if (onSelf && !last) return;
    pend.path.push([round(p[0]), round(p[1])]);
    if (pend.path.length >= 64) { this.act(pend.path[pend.path.length - 1]); return; }
    this.render();
  }
  cancel() {
    if (this.grab) { this.diagram = JSON.parse(this.grab.before); this.grab = null; this.render(); return true; }
    if (this.pending) { this.pending = null; this.onHint(TOOLS[this.tool].hint); this.render(); return true; }
    if (this.tool !== 'select') { this.setTool('select'); return true; }
    if (this.selection) { this.select(null); return true; }
    return false;
  }

  // ---------- mouse ----------
  pointerDown(ev) {
    if (ev.button !== 0) return;
    const p = this.toCourt(ev);
    this.cursorShown = false;
    this.cursor = p;
    if (this.tool === 'select') {
      const target = this.hit(p);
      if (target && (target.kind === 'player' || target.kind === 'point')) {
        this.drag = { target, before: JSON.stringify(this.diagram), from: p, moved: false };
        this.svg.setPointerCapture(ev.pointerId);
        this.select(target.kind === 'point' ? { kind: 'element', index: target.index } : target);
        return;
      }
    }
    this.act(p);
  }
  pointerMove(ev) {
    const p = this.toCourt(ev);
    this.hover = p;
    if (this.drag) {
      const d = this.drag;
      if (!d.moved && dist(p, d.from) < 0.03) return;
      d.moved = true;
      this.moveTarget(d.target, p);
      this.render();
      return;
    }
    if (this.pending) this.renderOverlay();
  }
  pointerUp(ev) {
    if (!this.drag) return;
    const d = this.drag;
    this.drag = null;
    if (this.svg.hasPointerCapture(ev.pointerId)) this.svg.releasePointerCapture(ev.pointerId);
    if (d.moved) this.commitFrom(d.before, d.target.kind === 'player' ? `move ${d.target.id}` : 'move path point');
  }
  moveTarget(target, p) {
    const q = [round(p[0]), round(p[1])];
    if (target.kind === 'player') { const pl = this.player(target.id); if (pl) pl.start = q; }
    else if (target.kind === 'point') { const e = this.diagram.elements[target.index]; if (e && e.path) e.path[target.point] = q; }
  }

  // ---------- keyboard ----------
  // Returns true when the key was the editor's.
  key(ev) {
    const k = ev.key;
    const ctrl = ev.ctrlKey || ev.metaKey;
    if (ctrl && (k === 'z' || k === 'Z')) { if (ev.shiftKey) this.redo(); else this.undo(); return true; }
    if (ctrl && (k === 'y' || k === 'Y')) { this.redo(); return true; }
    if (ctrl || ev.altKey && !k.startsWith('Arrow')) return false;
    if (k.startsWith('Arrow')) {
      const step = ev.shiftKey ? 1.0 : ev.altKey ? 0.05 : 0.25;
      const dx = k === 'ArrowLeft' ? -step : k === 'ArrowRight' ? step : 0;
      const dz = k === 'ArrowUp' ? -step : k === 'ArrowDown' ? step : 0;
      this.cursor = [round(this.cursor[0] + dx), round(this.cursor[1] + dz)];
      this.cursorShown = true;
      if (this.grab) { this.moveTarget(this.grab.target, this.cursor); this.render(); }
      else this.renderOverlay();
      return true;
    }
    if (k === 'Enter') {
      this.cursorShown = true;
      if (this.grab) { const g = this.grab; this.grab = null; this.commitFrom(g.before, 'move (keyboard)'); return true; }
      this.act(this.cursor);
      return true;
    }
    if (k === 'Escape') return this.cancel();
    if (k === 'Tab') {
      const players = this.diagram.players;
      if (!players.length) return true;
      const current = this.cursorPlayer();
      let i = current ? players.indexOf(current) : -1;
      i = (i + (ev.shiftKey ? players.length - 1 : 1) + players.length) % players.length;
      // Drawing, the cursor goes where the player will be at the new element's step.
      const at = this.tool === 'select' ? players[i].start : (this.endOf(players[i].id) || players[i].start);
      this.cursor = at.slice();
      this.cursorShown = true;
      if (this.tool === 'select') this.select({ kind: 'player', id: players[i].id });
      else this.renderOverlay();
      return true;
    }
    if (k === 'Delete' || k === 'Backspace') {
      if (this.pending && this.pending.path && this.pending.path.length) { this.pending.path.pop(); this.render(); return true; }
      return this.removeSelection();
    }
    if (k === 'g' || k === 'G') return this.startGrab();
    if (k === '[' || k === ']') {
      const s = this.selection;
      if (s && s.kind === 'element') this.setStep(s.index, this.diagram.elements[s.index].step + (k === ']' ? 1 : -1));
      return true;
    }
    if (k === 'e' || k === 'E') {
      const n = this.diagram.elements.length;
      if (!n) return true;
      const s = this.selection;
      const i = s && s.kind === 'element' ? s.index : -1;
      this.select({ kind: 'element', index: (i + (ev.shiftKey ? n - 1 : 1) + n) % n });
      return true;
    }
    for (const [tool, spec] of Object.entries(TOOLS)) {
      if (k.toLowerCase() === spec.key && !ev.shiftKey) { this.setTool(tool); return true; }
    }
    return false;
  }
  cursorPlayer() {
    const q = this.pickPoints().find((x) => dist(x.at, this.cursor) < 0.05);
    return q ? this.player(q.id) : null;
  }
  // G: the selected player, or the selected element's path end, follows the cursor keys.
  startGrab() {
    const s = this.selection;
    let target = null, at = null;
    if (s && s.kind === 'player') { target = s; at = this.player(s.id).start; }
    if (s && s.kind === 'element') {
      const e = this.diagram.elements[s.index];
      if (e.path && e.path.length) { target = { kind: 'point', index: s.index, point: e.path.length - 1 }; at = e.path[e.path.length - 1]; }
    }
    if (!target) { this.onHint('G grabs the selected player or path end: select one first'); return true; }
    this.grab = { target, before: JSON.stringify(this.diagram) };
    this.cursor = at.slice();
    this.cursorShown = true;
    this.onHint('arrows move it, Enter drops it, Esc puts it back');
    this.render();
    return true;
  }

  // ---------- drawing ----------
  render() {
    const L = this.layers;
    for (const name of ['marks', 'elements', 'labels', 'players', 'handles']) L[name].innerHTML = '';
    const d = this.diagram;
    const faultElement = this.fault && Number.isInteger(this.fault.element) ? this.fault.element : -1;
    const faultPlayers = new Set(this.fault ? this.fault.players || [] : []);
    // Who marks whom: a thin dotted line.
    for (const p of d.players) {
      const q = p.marks && this.player(p.marks);
      if (q) svg('line', { x1: p.start[0], y1: p.start[1], x2: q.start[0], y2: q.start[1], class: 'marks-line' }, L.marks);
    }
    const { starts } = this.positions();
    d.elements.forEach((e, i) => {
      const selected = this.selection && this.selection.kind === 'element' && this.selection.index === i;
      const cls = `element el-${e.type}${selected ? ' selected' : ''}${i === faultElement ? ' fault' : ''}`;
      const g = svg('g', { class: cls, 'data-index': i }, L.elements);
      this.drawElement(g, e, starts[i]);
      const pts = this.elementPoints(e, starts[i]);
      const mid = e.type === 'feint' && !(e.path && e.path.length) ? [starts[i][0] + 0.75, starts[i][1] + 0.45] : midpoint(pts);
      const lg = svg('g', { class: `step-label${i === faultElement ? ' fault' : ''}` }, L.labels);
      svg('circle', { cx: mid[0], cy: mid[1], r: 0.24 }, lg);
      svg('text', { x: mid[0], y: mid[1] + 0.1 }, lg).textContent = String(e.step);
    });
    for (const p of d.players) {
      const selected = this.selection && this.selection.kind === 'player' && this.selection.id === p.id;
      const g = svg('g', { class: `player ${p.team}${selected ? ' selected' : ''}${faultPlayers.has(p.id) ? ' fault' : ''}`, 'data-id': p.id }, L.players);
      svg('circle', this.kit(p.id, { cx: p.start[0], cy: p.start[1], r: kPlayerRadius }), g);
      svg('text', { x: p.start[0], y: p.start[1] + 0.14 }, g).textContent = p.id;
      if (p.id === this.ballHolder) svg('circle', { cx: p.start[0] + 0.3, cy: p.start[1] - 0.3, r: 0.13, class: 'ball' }, g);
    }
    if (this.tool !== 'select') {  // where each moved player will be: pickable there too
      const { at } = this.positions();
      for (const p of d.players) {
        const end = at.get(p.id);
        if (!end || dist(end, p.start) <= 1e-6) continue;
        const g = svg('g', { class: `player ghost ${p.team}`, 'data-id': p.id }, L.players);
        svg('circle', this.kit(p.id, { cx: end[0], cy: end[1], r: kPlayerRadius }), g);
        svg('text', { x: end[0], y: end[1] + 0.14 }, g).textContent = p.id;
      }
    }
    if (this.tool === 'select') {
      d.elements.forEach((e, i) => (e.path || []).forEach((q, k) => {
        const isEnd = k === e.path.length - 1;
        svg('rect', { x: q[0] - 0.11, y: q[1] - 0.11, width: 0.22, height: 0.22, class: `handle${isEnd ? ' end' : ''}`, 'data-index': i, 'data-point': k }, L.handles);
      }));
    }
    this.renderOverlay();
  }
  drawElement(g, e, start) {
    const r = kPlayerRadius;
    if (e.type === 'pass') {
      const to = this.endOfPassReceiver(e);
      const pts = trimmed([start, to], r, r + 0.05);
      svg('polyline', { points: pointsAttr(pts), class: 'stroke dashed' }, g);
      svg('polygon', { points: pointsAttr(arrowHead(pts[0], pts[1])), class: 'head' }, g);
      return;
    }
    if (e.type === 'shoot') {
      const pts = trimmed([start, this.diagram.court.rim], r, this.court.rim_radius + 0.05);
      svg('polyline', { points: pointsAttr(pts), class: 'stroke shot' }, g);
      svg('polygon', { points: pointsAttr(arrowHead(pts[0], pts[1])), class: 'head' }, g);
      return;
    }
    const path = [start, ...(e.path || [])];
    if (e.type === 'feint') {
      const pts = path.length > 1 ? zigzag(trimmed(path, r, 0.05)) : feintInPlace(start);
      svg('polyline', { points: pointsAttr(pts), class: 'stroke' }, g);
      return;
    }
    if (path.length < 2) {  // a screen in place: the T at the player
      const def = this.player(e.defender);
      const dir = def ? [def.start[0] - start[0], def.start[1] - start[1]] : [0, 1];
      this.tEnd(g, start, dir, r + 0.12);
      return;
    }
    const pts = trimmed(path, r, 0.02);
    const drawn = e.style === 'dribble' ? zigzag(pts, 0.07, 0.28) : pts;
    svg('polyline', { points: pointsAttr(drawn), class: `stroke${e.style === 'walk' ? ' walk' : ''}` }, g);
    const n = pts.length;
    if (e.type === 'screen') this.tEnd(g, pts[n - 1], [pts[n - 1][0] - pts[n - 2][0], pts[n - 1][1] - pts[n - 2][1]], 0);
    else svg('polygon', { points: pointsAttr(arrowHead(pts[n - 2], pts[n - 1])), class: 'head' }, g);
  }
  tEnd(g, at, dir, offset) {
    const l = Math.hypot(dir[0], dir[1]) || 1;
    const u = [dir[0] / l, dir[1] / l], n = [-u[1], u[0]];
    const c = [at[0] + u[0] * offset, at[1] + u[1] * offset];
    svg('line', { x1: c[0] - n[0] * 0.34, y1: c[1] - n[1] * 0.34, x2: c[0] + n[0] * 0.34, y2: c[1] + n[1] * 0.34, class: 'stroke tbar' }, g);
  }
  renderOverlay() {
    const O = this.layers.overlay;
    O.innerHTML = '';
    const pend = this.pending;
    const aim = this.cursorShown ? this.cursor : this.hover;
    if (pend) {
      const from = pend.type === 'pass' ? this.endOf(pend.from) : this.endOf(pend.player);
      if (from) {
        const pts = [from, ...(pend.path || [])];
        if (aim) pts.push(aim);
        svg('polyline', { points: pointsAttr(pts), class: `preview${pend.type === 'pass' ? ' dashed' : ''}` }, O);
        for (const q of pend.path || []) svg('circle', { cx: q[0], cy: q[1], r: 0.08, class: 'preview-point' }, O);
      }
    }
    if (this.cursorShown) {
      const [x, z] = this.cursor;
      const g = svg('g', { class: 'cursor' }, O);
      svg('line', { x1: x - 0.35, y1: z, x2: x + 0.35, y2: z }, g);
      svg('line', { x1: x, y1: z - 0.35, x2: x, y2: z + 0.35 }, g);
      svg('circle', { cx: x, cy: z, r: 0.16 }, g);
    }
  }
}
