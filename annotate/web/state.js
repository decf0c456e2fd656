// The page's state, shared by the modules, and the small helpers every module uses.
export const $ = (id) => document.getElementById(id);

export const S = {
  info: null, takes: [], take: null, skeleton: null, positions: null, loadedFrames: 0, stride: 0,
  clips: [], events: [], validation: null, proposals: [], proposalIndex: 0,
  // Every symbol the page offers: the grammar's terminals (grammar order), then the database's
  // other symbols (most used first). {name, inGrammar, clips, confirmed}.
  symbols: [],
  frame: 0, playing: false, playStart: 0, playFrame0: 0, speed: 1, follow: true, loop: false,
  markIn: null, markOut: null, selected: null, view0: 0, view1: 1,
  lastEventKind: null,
  drawnLabels: [],  // the timeline's block labels as last drawn (for the tests)
};
window.__annotator = S;  // for the end-to-end tests

// Set by app.js: re-render the panels, reload the take's annotations.
export const hooks = { render: () => {}, refresh: async () => {} };

export function setStatus(text, kind = '') {
  const el = $('status');
  el.textContent = text;
  el.dataset.kind = kind;
}

export const isContact = (kind) => kind.startsWith('contact_') || kind.startsWith('lift_');
export const selectedClip = () => S.clips.find((c) => c.id === S.selected) || null;
export const currentFrame = () => Math.floor(S.frame);
export const symbolNames = () => S.symbols.map((s) => s.name);
export const symbolInfo = (name) => S.symbols.find((s) => s.name === name) || null;
export const hasGrammar = () => Boolean(S.info && S.info.grammar);

// Colours: a fixed palette of well-separated hues by the symbol's place in S.symbols, so that
// walk-left and walk-right never come out as near twins; unknown symbols hash into it.
const palette = ['#4e79a7', '#f28e2b', '#e15759', '#76b7b2', '#59a14f', '#edc948', '#b07aa1',
  '#ff9da7', '#9c755f', '#bab0ac', '#86bcb6', '#d37295', '#a0cbe8', '#ffbe7d', '#8cd17d',
  '#f1ce63', '#d4a6c8', '#fabfd2', '#b6992d', '#499894'];
export function symbolColor(symbol) {
  let i = S.symbols.findIndex((s) => s.name === symbol);
  if (i < 0) {
    let h = 0;
    for (const c of symbol) h = (h * 31 + c.charCodeAt(0)) >>> 0;
    i = h;
  }
  return palette[i % palette.length];
}

// Short forms for narrow timeline blocks: the initials of the name's parts (walk-back → wb,
// pivot_left → pl, run → r), lengthened from the first part until every symbol's is unique.
export function abbreviations(names) {
  const parts = (n) => n.split(/[-_]/).filter(Boolean);
  const form = (n, k) => { const p = parts(n); return p.length ? p[0].slice(0, k) + p.slice(1).map((x) => x[0]).join('') : n; };
  const out = new Map();
  const length = new Map(names.map((n) => [n, 1]));
  for (let round = 0; round < 12; ++round) {
    const seen = new Map();
    for (const n of names) {
      const f = form(n, length.get(n));
      seen.set(f, [...(seen.get(f) || []), n]);
    }
    let clash = false;
    for (const [f, ns] of seen) {
      if (ns.length === 1) { out.set(ns[0], f); continue; }
      clash = true;
      for (const n of ns) length.set(n, length.get(n) + 1);
    }
    if (!clash) break;
  }
  for (const n of names) if (!out.has(n)) out.set(n, n);
  return out;
}
