// The FIBA half court and the diagram's marks as drawing primitives, in diagram coordinates:
// metres, a point is [x, z], the rim at court.rim, the court opening towards +z. The 2D board
// (SVG) and the 3D floor lines both draw from courtShapes; the dimensions come from the server
// (GET /api/board/info → court, synth/court_dimensions.h FibaHalfCourt), the one home of the numbers.

const TAU = Math.PI * 2;

export function arcPoints(cx, cz, r, a0, a1, segments = 48) {
  const out = [];
  for (let i = 0; i <= segments; ++i) {
    const a = a0 + (a1 - a0) * (i / segments);
    out.push([cx + r * Math.cos(a), cz + r * Math.sin(a)]);
  }
  return out;
}

// {lines: [[p, p, ...], ...] (polylines), rim: {center, radius}, bounds: {x0, z0, x1, z1},
// key: [x0, z0, x1, z1]} relative to the rim at [rx, rz].
export function courtShapes(c, rim = [0, 0]) {
  const [rx, rz] = rim;
  const baseline = rz - c.rim_from_baseline;
  const midline = baseline + c.depth;
  const w = c.half_width;
  const lines = [];
  lines.push([[rx - w, baseline], [rx + w, baseline], [rx + w, midline], [rx - w, midline], [rx - w, baseline]]);
  const kx = c.key_half_width, ft = baseline + c.key_depth;
  lines.push([[rx - kx, baseline], [rx - kx, ft], [rx + kx, ft], [rx + kx, baseline]]);
  lines.push(arcPoints(rx, ft, c.free_throw_radius, 0, TAU, 64));
  const corner = Math.sqrt(c.three_radius ** 2 - c.three_side ** 2);
  const side = Math.atan2(corner, c.three_side);
  const three = [[rx + c.three_side, baseline]];
  for (const p of arcPoints(rx, rz, c.three_radius, side, Math.PI - side, 72)) three.push(p);
  three.push([rx - c.three_side, baseline]);
  lines.push(three);
  lines.push(arcPoints(rx, rz, c.restricted_radius, 0, Math.PI, 32));
  lines.push(arcPoints(rx, midline, c.centre_radius, Math.PI, TAU, 32));
  const board = baseline + c.backboard_from_baseline;
  const backboard = [[rx - c.backboard_half_width, board], [rx + c.backboard_half_width, board]];
  return {
    lines, backboard,
    rim: { center: [rx, rz], radius: c.rim_radius },
    key: [rx - kx, baseline, rx + kx, ft],
    bounds: { x0: rx - w, z0: baseline, x1: rx + w, z1: midline },
  };
}

// ---------- SVG helpers ----------
const NS = 'http://www.w3.org/2000/svg';
export function svg(tag, attrs = {}, parent = null) {
  const el = document.createElementNS(NS, tag);
  for (const [k, v] of Object.entries(attrs)) if (v !== undefined && v !== null) el.setAttribute(k, String(v));
  if (parent) parent.appendChild(el);
  return el;
}
const fmt = (v) => (Math.round(v * 1000) / 1000).toString();
export const pointsAttr = (pts) => pts.map((p) => `${fmt(p[0])},${fmt(p[1])}`).join(' ');

export function drawCourt(group, c, rim) {
  const s = courtShapes(c, rim);
  const b = s.bounds;
  svg('rect', { x: b.x0, y: b.z0, width: b.x1 - b.x0, height: b.z1 - b.z0, class: 'floor' }, group);
  svg('rect', { x: s.key[0], y: s.key[1], width: s.key[2] - s.key[0], height: s.key[3] - s.key[1], class: 'paint' }, group);
  for (const line of s.lines) svg('polyline', { points: pointsAttr(line), class: 'court-line' }, group);
  svg('polyline', { points: pointsAttr(s.backboard), class: 'backboard' }, group);
  svg('circle', { cx: s.rim.center[0], cy: s.rim.center[1], r: s.rim.radius, class: 'rim' }, group);
  return s;
}

// ---------- marks ----------
export const kPlayerRadius = 0.38;
const kArrow = 0.34, kArrowHalf = 0.15;

function sub(a, b) { return [a[0] - b[0], a[1] - b[1]]; }
function len(v) { return Math.hypot(v[0], v[1]); }
// The polyline shortened by `a` at its start and `b` at its end (circles are not crossed).
export function trimmed(pts, a, b) {
  if (pts.length < 2) return pts.slice();
  const out = pts.map((p) => p.slice());
  const s = sub(out[1], out[0]), ls = len(s);
  if (ls > a * 1.5) { out[0] = [out[0][0] + s[0] / ls * a, out[0][1] + s[1] / ls * a]; }
  const n = out.length;
  const e = sub(out[n - 1], out[n - 2]), le = len(e);
  if (le > b * 1.5) { out[n - 1] = [out[n - 1][0] - e[0] / le * b, out[n - 1][1] - e[1] / le * b]; }
  return out;
}
export function arrowHead(from, to) {
  const d = sub(to, from), l = len(d) || 1;
  const u = [d[0] / l, d[1] / l], n = [-u[1], u[0]];
  const base = [to[0] - u[0] * kArrow, to[1] - u[1] * kArrow];
  return [[base[0] + n[0] * kArrowHalf, base[1] + n[1] * kArrowHalf], to, [base[0] - n[0] * kArrowHalf, base[1] - n[1] * kArrowHalf]];
}
export function zigzag(pts, amplitude = 0.17, step = 0.24) {
  const out = [pts[0]];
  let side = 1;
  for (let i = 1; i < pts.length; ++i) {
    const a = pts[i - 1], b = pts[i], d = sub(b, a), l = len(d);
    if (l < 1e-6) continue;
    const u = [d[0] / l, d[1] / l], n = [-u[1], u[0]];
    const k = Math.max(2, Math.floor(l / step));
    for (let j = 1; j < k; ++j) {
      const t = j / k;
      out.push([a[0] + d[0] * t + n[0] * amplitude * side, a[1] + d[1] * t + n[1] * amplitude * side]);
      side = -side;
    }
    out.push(b);
  }
  return out;
}
// A feint in place (no path): a short zigzag across the player's facing.
export function feintInPlace(at) {
  return zigzag([[at[0] - 0.55, at[1] + 0.45], [at[0] + 0.55, at[1] + 0.45]], 0.14, 0.2);
}
export function midpoint(pts) {
  let total = 0;
  for (let i = 1; i < pts.length; ++i) total += len(sub(pts[i], pts[i - 1]));
  let half = total / 2;
  for (let i = 1; i < pts.length; ++i) {
    const l = len(sub(pts[i], pts[i - 1]));
    if (half <= l && l > 0) {
      const t = half / l;
      return [pts[i - 1][0] + (pts[i][0] - pts[i - 1][0]) * t, pts[i - 1][1] + (pts[i][1] - pts[i - 1][1]) * t];
    }
    half -= l;
  }
  return pts[pts.length - 1].slice();
}
