// The side panel (clip, events, grammar, relation, proposals) and the symbol palette under the
// timeline, redrawn from the state after every change.
import { api } from './http.js';
import { S, $, selectedClip, symbolColor, isContact, hasGrammar, currentFrame } from './state.js';
import { shortName } from './timeline.js';
import { seek, select } from './navigate.js';
import { removeEvent, changeEvent, assignSymbol } from './edits.js';

// Palette keys: 1–9 and 0 for the first ten symbols, Shift+1–9 and Shift+0 for the next ten.
export function paletteKey(index) {
  if (index < 10) return String((index + 1) % 10);
  if (index < 20) return `⇧${(index - 9) % 10}`;
  return '';
}
export function paletteIndex(event) {
  const m = /^(?:Digit|Numpad)(\d)$/.exec(event.code || '');
  if (!m) return -1;
  const d = Number(m[1]);
  return (event.shiftKey ? 10 : 0) + (d === 0 ? 9 : d - 1);
}

function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'dataset') Object.assign(e.dataset, v);
    else if (k in e) e[k] = v;
    else e.setAttribute(k, v);
  }
  for (const c of children) e.append(c);
  return e;
}

function renderClip() {
  const c = selectedClip();
  $('clip-info').textContent = c
    ? `clip:${c.id} ${c.symbol} [${c.first}, ${c.end}) ${c.status}${c.confidence != null ? ` conf ${c.confidence.toFixed(2)}` : ''} · v${c.row_version}`
    : 'no clip selected (click a block, or Tab)';
  $('clip-info').dataset.clip = c ? c.id : '';
  const input = $('symbol-input');
  // The field shows the clip's symbol as a hint, never text left over from an earlier edit.
  if (document.activeElement !== input) input.value = '';
  input.placeholder = c ? `${c.symbol}: / to relabel` : 'symbol (/ to type)';
  $('rel-a').textContent = c ? `clip:${c.id} ${c.symbol}` : '(selected clip)';
}

// Events inside the selected clip, or in the timeline's view when no clip is selected.
function renderEvents() {
  if ($('events').contains(document.activeElement)) return;  // a kind being edited
  const c = selectedClip();
  const withContacts = $('show-contacts').checked;
  const [lo, hi] = c ? [c.first, c.end] : [Math.floor(S.view0), Math.ceil(S.view1)];
  const shown = S.events.filter((e) => e.frame >= lo && e.frame < hi && (withContacts || !isContact(e.kind)));
  $('events-scope').textContent = c ? `in clip:${c.id}` : `frames ${lo}–${hi}`;
  const list = $('events');
  list.innerHTML = '';
  const now = currentFrame();
  for (const e of shown.slice(0, 300)) {
    const kind = el('input', { value: e.kind, size: 12, className: 'event-kind', title: 'kind: edit, Enter' });
    kind.addEventListener('keydown', (ev) => {
      ev.stopPropagation();
      if (ev.key === 'Enter') { ev.preventDefault(); const v = kind.value.trim(); kind.blur(); changeEvent(e, v); }
      else if (ev.key === 'Escape') { kind.value = e.kind; kind.blur(); }
    });
    const li = el('li', { dataset: { event: String(e.id), frame: String(e.frame) } },
      el('button', { className: 'frame', textContent: String(e.frame), title: 'go to this frame', onclick: () => { S.selectedEvent = e.id; seek(e.frame); renderPanels(); } }),
      kind,
      el('button', { className: 'remove', textContent: '×', title: 'remove this event', onclick: () => removeEvent(e) }));
    if (e.id === S.selectedEvent) li.classList.add('current');
    if (e.frame === now) li.classList.add('here');
    list.appendChild(li);
  }
  if (shown.length > 300) list.appendChild(el('li', { textContent: `… ${shown.length - 300} more` }));
  if (!shown.length) list.appendChild(el('li', { className: 'empty', textContent: 'no events here (E adds one at the playhead)' }));
  $('event-count').textContent = `(${shown.length} of ${S.events.length})`;
}

function renderGrammar() {
  const v = S.validation;
  const gs = $('grammar-status');
  const acts = $('grammar-actions');
  acts.innerHTML = '';
  if (!hasGrammar()) {
    gs.textContent = 'no grammar (started with --grammar "")';
    gs.className = '';
    $('grammar-suggest').textContent = '–';
  }
  if (!v) return;
  if (hasGrammar()) {
    gs.textContent = v.actions.length === 0 ? 'no confirmed clips yet' : (v.valid ? 'valid' : v.message);
    gs.className = v.valid ? 'valid' : 'invalid';
    $('grammar-suggest').textContent = v.suggestions.join(', ') + (v.complete ? ' (or end)' : '');
  }
  v.actions.forEach((a, i) => {
    const chip = el('span', { className: 'chip', textContent: a });
    chip.style.borderColor = symbolColor(a);
    if (v.violation && v.violation.index === i) chip.classList.add('bad');
    acts.appendChild(chip);
  });
  const bad = acts.querySelector('.bad');
  if (bad) bad.scrollIntoView({ block: 'nearest' });
}

function renderProposals() {
  const list = $('proposals');
  list.innerHTML = '';
  $('proposal-count').textContent = `(${S.proposals.length})`;
  S.proposalIndex = Math.min(S.proposalIndex, Math.max(S.proposals.length - 1, 0));
  S.proposals.forEach((p, i) => {
    const li = el('li', { dataset: { clip: String(p.id) } },
      el('span', { className: 'n', textContent: `${i + 1}.` }),
      el('span', { className: 'swatch' }),
      el('span', { className: 'what', textContent: `clip:${p.id} ${p.symbol} [${p.first}, ${p.end})` }),
      el('span', { className: 'conf', textContent: p.confidence != null ? p.confidence.toFixed(2) : '–' }));
    li.querySelector('.swatch').style.background = symbolColor(p.symbol);
    if (i === S.proposalIndex) li.classList.add('current');
    li.onclick = () => { S.proposalIndex = i; select(p.id, { zoom: true }); };
    list.appendChild(li);
  });
  const cur = S.proposals[S.proposalIndex];
  $('proposal-current').textContent = cur ? `reviewing ${S.proposalIndex + 1} of ${S.proposals.length}: clip:${cur.id} ${cur.symbol}` : 'no proposals';
  const li = list.querySelector('li.current');
  if (li) li.scrollIntoView({ block: 'nearest' });
}

// The palette: every symbol with its colour, short form, key and count in this take; symbols of
// the database that the grammar does not have are marked. A click assigns.
function renderPalette() {
  const bar = $('legend');
  bar.innerHTML = '';
  const counts = new Map();
  for (const c of S.clips) counts.set(c.symbol, (counts.get(c.symbol) || 0) + 1);
  S.symbols.forEach((s, i) => {
    const swatch = el('span', { className: 'swatch', textContent: shortName(s.name) });
    swatch.style.background = symbolColor(s.name);
    const chip = el('button', { className: 'chip', dataset: { symbol: s.name }, title: `${s.name}: ${s.clips} clip(s) in the database, ${s.confirmed} confirmed${!s.inGrammar && hasGrammar() ? '; not a terminal of the grammar' : ''}` },
      el('kbd', { textContent: paletteKey(i) }), swatch, el('span', { className: 'name', textContent: s.name }));
    const n = counts.get(s.name) || 0;
    if (n) chip.append(el('small', { textContent: `×${n}` }));
    if (!s.inGrammar && hasGrammar()) chip.classList.add('outside');
    if (!n) chip.classList.add('unused');
    chip.onclick = () => { chip.blur(); assignSymbol(s.name); };
    bar.appendChild(chip);
  });
}

export async function refreshRelationTargets() {
  const sel = $('rel-b');
  const prev = sel.value;
  const session = S.take.session;
  const clips = session ? await api('GET', `/api/clips?session=${encodeURIComponent(session)}`) : S.clips;
  sel.innerHTML = '';
  for (const c of clips) {
    if (c.id === S.selected) continue;
    sel.appendChild(el('option', { value: c.id, textContent: `${c.ref} ${c.take} ${c.symbol} [${c.first}, ${c.end})` }));
  }
  if (prev && [...sel.options].some((o) => o.value === prev)) sel.value = prev;
}

export function renderPanels() {
  if (!S.info) return;
  renderClip();
  renderEvents();
  renderGrammar();
  renderProposals();
  renderPalette();
  $('inout').textContent = `in ${S.markIn ?? '–'} out ${S.markOut ?? '–'}`;
}
