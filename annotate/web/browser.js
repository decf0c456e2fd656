// The take browser: the database's takes grouped by session and performer, searched, filtered by
// status (unlabelled / proposed / confirmed / invalid by the grammar) with counts, in a list that
// draws only the rows on screen and fetches them a page at a time (GET /api/takes/browse), so
// that 10,000 takes cost what 30 do. U / ⇧U open the next / previous take still to label, J / K
// the next / previous take of the list, T searches (GET /api/takes/next finds them in SQL).
import { api } from './http.js';
import { S, $, setStatus } from './state.js';

const ROW = 34;          // px per row (two lines); the list's rows are absolutely placed
const PAGE = 100;        // rows per request
const OVERSCAN = 10;     // rows drawn above and below the visible ones

const B = {
  q: '', status: '', session: null, performer: null, sort: 'id',
  total: 0, counts: null, groups: [], pages: new Map(), pending: new Map(), generation: 0,
  open: null,  // (row) => opens that take (set by app.js)
};
window.__browser = B;  // for the end-to-end tests

function params(extra = {}) {
  const p = new URLSearchParams();
  if (B.q) p.set('q', B.q);
  if (B.status) p.set('status', B.status);
  if (B.session !== null) p.set('session', B.session);
  if (B.performer !== null) p.set('performer', B.performer);
  p.set('sort', B.sort);
  for (const [k, v] of Object.entries(extra)) p.set(k, String(v));
  return p.toString();
}

// Page `n` of the list (cached until the filters or the database change).
function fetchPage(n) {
  if (B.pages.has(n)) return Promise.resolve(B.pages.get(n));
  if (B.pending.has(n)) return B.pending.get(n);
  const generation = B.generation;
  const started = performance.now();
  const request = api('GET', `/api/takes/browse?${params({ offset: n * PAGE, limit: PAGE })}`).then((page) => {
    B.pending.delete(n);
    if (generation !== B.generation) return null;
    B.pages.set(n, page.takes);
    B.total = page.total; B.counts = page.counts; B.groups = page.groups;
    B.lastFetchMs = performance.now() - started;
    return page.takes;
  });
  B.pending.set(n, request);
  return request;
}

// Drops every cached page and reloads what is on screen (filters changed, or an edit changed a
// take's status). `keepScroll`: the same rows stay in view (a status update after an edit).
// `around`: a take's number; the list scrolls to it (its page comes from ?around=).
export async function reloadTakes({ keepScroll = true, around = null } = {}) {
  B.generation += 1;
  B.pages.clear(); B.pending.clear();
  const list = $('take-list');
  if (!keepScroll) list.scrollTop = 0;
  if (around != null) {
    const page = await api('GET', `/api/takes/browse?${params({ around: `take:${around}`, limit: PAGE })}`);
    B.pages.set(page.offset / PAGE, page.takes);
    B.total = page.total; B.counts = page.counts; B.groups = page.groups;
    renderAll();
    if (page.index != null) { list.scrollTop = Math.max(0, page.index * ROW - list.clientHeight / 3); renderRows(); }
    return;
  }
  await fetchPage(Math.floor(list.scrollTop / ROW / PAGE));
  renderAll();
}

const fmt = (n) => n.toLocaleString('en-US');
const STATUSES = [
  ['', 'all', 'total'], ['unlabelled', 'unlabelled', 'unlabelled'], ['proposed', 'proposed', 'proposed'],
  ['confirmed', 'confirmed', 'confirmed'], ['invalid', 'invalid', 'invalid'],
];

function renderFilters() {
  const c = B.counts || { total: 0, unlabelled: 0, proposed: 0, confirmed: 0, invalid: 0 };
  $('status-filter').replaceChildren(...STATUSES.map(([value, label, key]) => {
    const b = document.createElement('button');
    b.dataset.status = value;
    b.className = `status-${value || 'all'}${B.status === value ? ' on' : ''}`;
    b.title = {
      '': 'every take', unlabelled: 'takes with no clip', proposed: 'takes with clips to review',
      confirmed: 'takes whose clips are all confirmed', invalid: 'confirmed takes whose action string the grammar rejects',
    }[value];
    b.innerHTML = `${label} <b>${fmt(c[key])}</b>`;
    if (value === 'invalid' && !S.info?.grammar) { b.disabled = true; b.title = 'no grammar: the server runs without one'; }
    b.onclick = () => { b.blur(); B.status = B.status === value ? '' : value; reloadTakes({ keepScroll: false }); };
    return b;
  }));
}

// Sessions with their performers, each with its takes and how many are left to label.
function renderGroups() {
  const el = $('take-groups');
  const sessions = new Map();
  for (const g of B.groups) {
    const key = g.session ?? '';
    if (!sessions.has(key)) sessions.set(key, { session: g.session, total: 0, todo: 0, performers: [] });
    const s = sessions.get(key);
    s.total += g.counts.total; s.todo += g.counts.unlabelled + g.counts.proposed;
    s.performers.push(g);
  }
  const item = (label, total, todo, level, session, performer) => {
    const li = document.createElement('li');
    li.className = `level${level}`;
    const on = B.session === session && B.performer === performer;
    if (on) li.classList.add('on');
    li.dataset.session = session ?? ''; li.dataset.performer = performer ?? '';
    li.innerHTML = `<span class="label"></span><span class="n">${fmt(total)}${todo ? ` <small>· ${fmt(todo)} to do</small>` : ''}</span>`;
    li.querySelector('.label').textContent = label;
    li.onclick = () => { B.session = session; B.performer = performer; reloadTakes({ keepScroll: false }); };
    return li;
  };
  const all = B.groups.reduce((n, g) => n + g.counts.total, 0);
  const allTodo = B.groups.reduce((n, g) => n + g.counts.unlabelled + g.counts.proposed, 0);
  const items = [item('all sessions', all, allTodo, 0, null, null)];
  for (const s of sessions.values()) {
    items.push(item(s.session ?? '(no session)', s.total, s.todo, 1, s.session ?? '', null));
    if (s.performers.length > 1 || s.performers[0].performer != null) {
      for (const g of s.performers) {
        items.push(item(g.performer ?? '(no performer)', g.counts.total, g.counts.unlabelled + g.counts.proposed, 2, s.session ?? '', g.performer ?? ''));
      }
    }
  }
  el.replaceChildren(...items);
}

const STATUS_MARK = { unlabelled: '○', proposed: '◐', confirmed: '●' };

function rowElement(t, index) {
  const div = document.createElement('div');
  div.className = 'take-row';
  div.style.top = `${index * ROW}px`;
  if (!t) { div.classList.add('loading'); div.textContent = '…'; return div; }
  div.dataset.take = String(t.id);
  div.classList.add(t.status);
  const invalid = t.status === 'confirmed' && t.parses === false;
  if (invalid) div.classList.add('invalid');
  if (S.take && S.take.id === t.id) div.classList.add('current');
  const meta = [t.ref, t.session, t.performer, t.date].filter(Boolean).join(' · ');
  const clips = t.clips ? `${t.confirmed_clips}/${t.clips}` : '–';
  div.title = `${t.ref} ${t.name}: ${t.status}${invalid ? ', invalid by the grammar' : ''}, ${t.confirmed_clips} of ${t.clips} clip(s) confirmed`;
  div.innerHTML = `<span class="mark"></span><span class="name"></span><span class="clips"></span><span class="meta"></span>`;
  div.querySelector('.mark').textContent = invalid ? '✕' : STATUS_MARK[t.status];
  div.querySelector('.name').textContent = t.name;
  div.querySelector('.clips').textContent = clips;
  div.querySelector('.meta').textContent = meta;
  div.onclick = () => B.open && B.open(t);
  return div;
}

// Draws the rows on screen (and a few around them); pages not yet fetched show "…" and are asked for.
function renderRows() {
  const list = $('take-list');
  $('take-list-spacer').style.height = `${B.total * ROW}px`;
  const first = Math.max(0, Math.floor(list.scrollTop / ROW) - OVERSCAN);
  const last = Math.min(B.total, Math.ceil((list.scrollTop + list.clientHeight) / ROW) + OVERSCAN);
  const rows = [];
  const missing = new Set();
  for (let i = first; i < last; ++i) {
    const page = B.pages.get(Math.floor(i / PAGE));
    if (!page) missing.add(Math.floor(i / PAGE));
    rows.push(rowElement(page ? page[i % PAGE] : null, i));
  }
  $('take-list-rows').replaceChildren(...rows);
  B.drawn = rows.length;
  for (const n of missing) fetchPage(n).then((p) => { if (p) renderRows(); });
  const shown = B.total ? `${fmt(first + 1)}–${fmt(Math.min(last, B.total))} of ` : '';
  $('take-list-info').textContent = `${shown}${fmt(B.total)} take(s)${B.lastFetchMs != null ? ` · ${Math.round(B.lastFetchMs)} ms` : ''}`;
}

function renderAll() {
  renderFilters();
  renderGroups();
  renderRows();
}

// Keeps row `index` on screen.
function reveal(index) {
  const list = $('take-list');
  const top = index * ROW;
  if (top < list.scrollTop) list.scrollTop = top;
  else if (top + ROW > list.scrollTop + list.clientHeight) list.scrollTop = top + ROW - list.clientHeight;
}

// The current take changed: mark it, and scroll it into view (its place comes from the server).
export async function showCurrent(index) {
  if (index == null && S.take) {
    for (const [n, page] of B.pages) {
      const i = page.findIndex((t) => t.id === S.take.id);
      if (i >= 0) { index = n * PAGE + i; break; }
    }
  }
  if (index != null) reveal(index);
  renderRows();
}

// U / ⇧U (want 'todo': unlabelled or proposed) and J / K (the list's own filter): the take after
// or before the current one in the list's order.
export async function stepTake(direction, want) {
  if (!S.take) return;
  const wanted = want || B.status || 'unlabelled,proposed,confirmed';
  const answer = await api('GET', `/api/takes/next?${params({ from: S.take.ref, direction, want: wanted })}`);
  if (!answer.take) { setStatus(want === 'todo' ? 'no take left to label in this list' : 'no take in this list', 'error'); return; }
  if (answer.take.id === S.take.id) { setStatus(want === 'todo' ? 'this is the only take left to label in this list' : 'this is the only take in the list'); return; }
  await B.open(answer.take);
  await showCurrent(answer.index);
}

export function focusSearch() {
  document.body.classList.remove('no-browser');
  $('take-search').focus();
  $('take-search').select();
}

export function initBrowser(open) {
  B.open = open;
  let timer = null;
  $('take-search').addEventListener('input', (e) => {
    clearTimeout(timer);
    timer = setTimeout(() => { B.q = e.target.value.trim(); reloadTakes({ keepScroll: false }); }, 150);
  });
  $('take-search').addEventListener('keydown', (e) => {
    if (e.key === 'Escape') { e.preventDefault(); e.target.blur(); }
    if (e.key === 'Enter' || e.key === 'ArrowDown') {
      // Enter opens the first match; ↓ moves to the list for J / K
      e.preventDefault();
      clearTimeout(timer);
      B.q = e.target.value.trim();
      e.target.blur();
      reloadTakes({ keepScroll: false }).then(() => {
        const first = B.pages.get(0)?.[0];
        if (e.key === 'Enter' && first) B.open(first);
      });
    }
  });
  $('take-sort').addEventListener('change', (e) => { B.sort = e.target.value; e.target.blur(); reloadTakes({ keepScroll: false }); });
  $('take-list').addEventListener('scroll', () => requestAnimationFrame(renderRows));
  new ResizeObserver(() => renderRows()).observe($('take-list'));
  $('browser-toggle').onclick = (e) => { e.currentTarget.blur(); document.body.classList.toggle('no-browser'); };
}
