// The keyboard: the page's shortcuts (the help overlay, `?`, lists them) and the two type-ahead
// fields, symbols (/ and C) and event kinds (E).
import { S, $, setStatus, selectedClip, currentFrame, hasGrammar, isContact } from './state.js';
import { Picker } from './picker.js';
import { footHeights } from './viewer.js';
import { showAll, zoomAround } from './timeline.js';
import { seek, togglePlay, toggleLoop, stepClip, stepProposal, reviewProposal } from './navigate.js';
import { paletteIndex, renderPanels } from './panels.js';
import * as edits from './edits.js';
import { stepDisagreement } from './agreement.js';
import { stepTake, focusSearch } from './browser.js';

export const symbolPicker = new Picker($('symbol-input'), $('symbol-menu'), {
  noun: 'symbol',
  newValues: 'explicit',
  options: () => S.symbols.map((s) => {
    const outside = !s.inGrammar && hasGrammar();
    const used = s.clips ? `${s.clips} clip(s)` : '';
    return { value: s.name, note: outside ? `not in the grammar${used ? ` · ${used}` : ''}` : used, warn: outside };
  }),
  onCommit: (symbol) => edits.assignSymbol(symbol),
  onError: (message) => { setStatus(message, 'error'); $('symbol-hint').textContent = message; },
  onClose: () => { $('symbol-hint').textContent = ''; },
});

// The clip an event at `frame` belongs to: the selected clip when it holds the frame.
function clipAt(frame) {
  const c = selectedClip();
  if (c && frame >= c.first && frame < c.end) return c;
  return S.clips.find((o) => frame >= o.first && frame < o.end) || null;
}

// What E proposes: an event the clip's terminal requires and the clip lacks, else the kind added
// last, else the foot nearer the ground (a contact), else 'key'.
export function defaultEventKind(frame) {
  const c = clipAt(frame);
  const required = c && S.info.requirements[c.symbol] ? S.info.requirements[c.symbol].events : [];
  const missing = required.find((k) => !S.events.some((e) => e.kind === k && e.frame >= c.first && e.frame < c.end));
  if (missing) return missing;
  if (S.lastEventKind) return S.lastEventKind;
  if (required.length) return required[0];
  const feet = footHeights(frame);
  if (feet) return feet.left <= feet.right ? 'contact_left' : 'contact_right';
  return 'key';
}

let eventFrame = null;  // the frame E was pressed at
export const eventPicker = new Picker($('event-kind'), $('event-menu'), {
  noun: 'kind',
  newValues: 'direct',
  options: () => {
    const kinds = new Map();
    const add = (k, note) => { if (!kinds.has(k)) kinds.set(k, note); };
    const c = clipAt(eventFrame ?? currentFrame());
    if (c && S.info.requirements[c.symbol]) for (const k of S.info.requirements[c.symbol].events) add(k, `required by ${c.symbol}`);
    for (const [sym, r] of Object.entries(S.info.requirements)) for (const k of r.events) add(k, `required by ${sym}`);
    const counts = new Map();
    for (const e of S.events) counts.set(e.kind, (counts.get(e.kind) || 0) + 1);
    for (const [k, n] of [...counts].sort((a, b) => b[1] - a[1])) add(k, `${n} in this take`);
    for (const k of ['contact_left', 'contact_right', 'lift_left', 'lift_right']) add(k, 'foot');
    return [...kinds].map(([value, note]) => ({ value, note }));
  },
  onCommit: (kind) => edits.addEvent(kind, eventFrame ?? currentFrame()),
  onClose: () => { eventFrame = null; $('event-kind').placeholder = 'kind (E)'; $('event-hint').textContent = ''; },
  onError: (message) => { setStatus(message, 'error'); $('event-hint').textContent = message; },
});

export function openSymbolPicker() { symbolPicker.open(''); }
export function openEventPicker() {
  eventFrame = currentFrame();
  $('event-kind').placeholder = `kind at frame ${eventFrame}`;
  eventPicker.open(defaultEventKind(eventFrame));
  setStatus(`event at frame ${eventFrame}: Enter adds ${$('event-kind').value}, or type another kind`);
}

// X: the event at the playhead (keyframe events before contacts).
function removeEventHere() {
  const f = currentFrame();
  const here = S.events.filter((e) => e.frame === f).sort((a, b) => isContact(a.kind) - isContact(b.kind));
  const chosen = here.find((e) => e.id === S.selectedEvent) || here[0];
  if (!chosen) { setStatus(`no event at frame ${f}`, 'error'); return; }
  edits.removeEvent(chosen);
}

async function onKey(e) {
  if (!S.take) return;
  const a = document.activeElement;
  if (a && ((a.tagName === 'INPUT' && a.type !== 'range' && a.type !== 'checkbox') || a.tagName === 'TEXTAREA')) return;
  if (a && a.tagName === 'SELECT' && /^Arrow/.test(e.key)) return;
  if ((e.ctrlKey || e.metaKey) && (e.key === 'z' || e.key === 'Z')) { e.preventDefault(); await edits.undo(); return; }
  if (e.ctrlKey || e.metaKey || e.altKey) return;
  const key = e.key;
  const palette = paletteIndex(e);
  if (palette >= 0) {
    e.preventDefault();
    const s = S.symbols[palette];
    if (s) await edits.assignSymbol(s.name);
    else setStatus(`no symbol on palette key ${e.shiftKey ? 'Shift+' : ''}${e.code.slice(-1)}`, 'error');
    return;
  }
  switch (key) {
    case ' ': e.preventDefault(); togglePlay(); break;
    case 'ArrowRight': e.preventDefault(); seek(currentFrame() + (e.shiftKey ? 10 : 1)); break;
    case 'ArrowLeft': e.preventDefault(); seek(currentFrame() - (e.shiftKey ? 10 : 1)); break;
    case 'Home': e.preventDefault(); seek(0); break;
    case 'End': e.preventDefault(); seek(S.take.frames - 1); break;
    case '[': S.markIn = currentFrame(); if (S.markOut != null && S.markOut <= S.markIn) S.markOut = null; S.selected = null; renderPanels(); break;
    case ']': S.markOut = currentFrame() + 1; renderPanels(); break;
    case '/': e.preventDefault(); openSymbolPicker(); break;
    case 's': case 'S': await edits.splitSelected(); break;
    case 'm': case 'M': await edits.mergeSelected(); break;
    case 'e': e.preventDefault(); openEventPicker(); break;
    case 'E': { const f = currentFrame(); await edits.addEvent(defaultEventKind(f), f); break; }
    case 'x': case 'X': removeEventHere(); break;
    case 'Enter': e.preventDefault(); await edits.confirmSelected(); break;
    case 'Delete': case 'Backspace': e.preventDefault(); await edits.removeSelected(); break;
    case 'Tab': e.preventDefault(); stepClip(e.shiftKey ? -1 : 1); break;
    case 'a': await edits.acceptProposal(); break;
    case 'A': await edits.acceptVisible(); break;
    case 'c': case 'C': e.preventDefault(); reviewProposal(); openSymbolPicker(); break;  // no 'c' typed into the field
    case 'n': stepProposal(1); break;
    case 'd': await stepDisagreement(1); break;
    case 'D': await stepDisagreement(-1); break;
    case 'N': case 'p': case 'P': stepProposal(-1); break;
    case 'r': case 'R': await edits.relate(); break;
    case 'g': case 'G': await edits.findSimilar(); break;
    case 'u': await stepTake(1, 'todo'); break;
    case 'U': await stepTake(-1, 'todo'); break;
    case 'j': case 'J': await stepTake(1); break;
    case 'k': case 'K': await stepTake(-1); break;
    case 't': case 'T': e.preventDefault(); focusSearch(); break;
    case 'f': case 'F': S.follow = !S.follow; $('follow').checked = S.follow; break;
    case 'l': case 'L': {
      const r = toggleLoop();
      setStatus(S.loop ? (r ? `looping frames [${r.first}, ${r.end})` : 'loop on: select a clip or set in and out') : 'loop off');
      break;
    }
    case '=': case '+': zoomAround(S.frame, 0.5); break;
    case '-': case '_': zoomAround(S.frame, 2); break;
    case '\\': showAll(); break;
    case '?': $('help').classList.toggle('hidden'); break;
    case 'Escape': $('help').classList.add('hidden'); edits.hideToast(); break;
    default: break;
  }
}

export function initKeys() {
  document.addEventListener('keydown', onKey);
}
for (const [input, hint] of [['symbol-input', 'symbol-hint'], ['event-kind', 'event-hint']]) {
  $(input).addEventListener('input', () => { $(hint).textContent = ''; });
}
