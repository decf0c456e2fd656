// A type-ahead field with its own menu, for symbols (/, C) and event kinds (E).
//
// Enter commits only an unambiguous choice: the typed text when it is an option (or, for fields
// that take new values, when it matches none), the only option it is a prefix of, or the option
// picked with ↑/↓ or the mouse. An empty or ambiguous prefix commits nothing and says why. Tab
// completes the longest common prefix. The field owns every key while it has the focus: the
// handler stops the event before any await, so the page's own shortcuts never see it.
export class Picker {
  // options() → [{value, note?, warn?}]; newValues: 'never' | 'explicit' (offered as a last menu
  // entry that must be picked) | 'direct' (Enter on an unknown text commits it);
  // onCommit(value) may be async; onClose() after commit or cancel.
  constructor(input, menu, { options, newValues = 'never', noun = 'symbol', onCommit, onClose = () => {}, onError = () => {} }) {
    Object.assign(this, { input, menu, options, newValues, noun, onCommit, onClose, onError });
    this.items = [];
    this.index = -1;      // highlighted menu entry
    this.picked = false;  // the highlight was moved by the user
    input.addEventListener('input', () => { this.picked = false; this.filtering = true; this.render(); });
    input.addEventListener('keydown', (e) => this.keydown(e));
    input.addEventListener('focus', () => { if (!this.isOpen) this.filtering = true; this.isOpen = true; this.render(); });
    input.addEventListener('blur', () => setTimeout(() => { if (document.activeElement !== input) this.close(false); }, 0));
    menu.addEventListener('mousedown', (e) => {
      const li = e.target.closest('li[data-index]');
      if (!li) return;
      e.preventDefault();
      this.index = Number(li.dataset.index);
      this.picked = true;
      this.commit();
    });
  }

  // With an initial value (selected, so typing replaces it) the menu lists every option until
  // the user types.
  open(initial = '') {
    this.isOpen = true;
    this.filtering = !initial;
    this.input.value = initial;
    this.picked = false;
    this.input.focus();
    this.input.select();
    this.render();
  }

  close(restoreFocus = true) {
    if (!this.isOpen) return;
    this.isOpen = false;
    this.menu.classList.add('hidden');
    this.input.value = '';
    this.picked = false;
    if (restoreFocus && document.activeElement === this.input) this.input.blur();
    this.onClose();
  }

  // The options the typed text is a prefix of (case-insensitive).
  matches(typed) {
    const t = typed.toLowerCase();
    return this.options().filter((o) => o.value.toLowerCase().startsWith(t));
  }

  render() {
    const typed = this.input.value.trim();
    const items = this.filtering ? this.matches(typed) : this.options();
    const exact = items.some((o) => o.value === typed);
    if (typed && !exact && this.newValues !== 'never' && /^[^\s,]+$/.test(typed)) {
      items.push({ value: typed, note: `new ${this.noun}`, isNew: true });
    }
    this.items = items;
    if (!this.picked) {
      // highlight what Enter would commit
      const r = this.resolveTyped();
      this.index = r.value === undefined ? -1 : items.findIndex((o) => o.value === r.value);
    }
    this.menu.innerHTML = '';
    items.slice(0, 50).forEach((o, i) => {
      const li = document.createElement('li');
      li.dataset.index = String(i);
      li.dataset.value = o.value;
      li.setAttribute('role', 'option');
      const name = document.createElement('span');
      name.textContent = o.value;
      li.appendChild(name);
      if (o.note) {
        const note = document.createElement('small');
        note.textContent = o.note;
        li.appendChild(note);
      }
      if (o.warn) li.classList.add('warn');
      if (o.isNew) li.classList.add('new');
      if (i === this.index) { li.classList.add('current'); li.setAttribute('aria-selected', 'true'); }
      this.menu.appendChild(li);
    });
    this.menu.classList.toggle('hidden', items.length === 0 || document.activeElement !== this.input);
    const cur = this.menu.querySelector('li.current');
    if (cur) cur.scrollIntoView({ block: 'nearest' });
  }

  // The value Enter would commit, or {error} saying why nothing is committed.
  resolve() {
    const chosen = this.items[this.index];
    if (this.picked && chosen) return { value: chosen.value };
    return this.resolveTyped();
  }
  resolveTyped() {
    const typed = this.input.value.trim();
    if (!typed) return { error: `type a ${this.noun} (or pick one with ↓), Esc to cancel` };
    const known = this.matches(typed);
    const exact = known.find((o) => o.value === typed);
    if (exact) return { value: exact.value };
    if (known.length === 1) return { value: known[0].value };
    if (known.length > 1) {
      const names = known.slice(0, 6).map((o) => o.value).join(', ') + (known.length > 6 ? ', …' : '');
      return { error: `'${typed}' matches ${known.length} ${this.noun}s (${names}): type more, or pick with ↓` };
    }
    if (this.newValues === 'direct') return { value: typed };
    if (this.newValues === 'explicit') return { error: `no ${this.noun} starts with '${typed}': ↓ Enter adds it as a new ${this.noun}` };
    return { error: `no ${this.noun} starts with '${typed}'` };
  }

  async commit() {
    const r = this.resolve();
    if (r.error) { this.onError(r.error); return; }
    this.close();
    await this.onCommit(r.value);
  }

  keydown(e) {
    // Stop first, synchronously: after an await the page's handler would already have run.
    e.stopPropagation();
    if (e.key === 'Enter') {
      e.preventDefault();
      this.commit();
    } else if (e.key === 'Escape') {
      e.preventDefault();
      this.close();
    } else if (e.key === 'ArrowDown' || e.key === 'ArrowUp') {
      e.preventDefault();
      if (!this.items.length) return;
      const d = e.key === 'ArrowDown' ? 1 : -1;
      this.index = this.index < 0 ? (d > 0 ? 0 : this.items.length - 1) : (this.index + d + this.items.length) % this.items.length;
      this.picked = true;
      this.render();
    } else if (e.key === 'Tab') {
      e.preventDefault();
      const known = this.matches(this.input.value.trim()).map((o) => o.value);
      if (!known.length) return;
      let p = known[0];
      for (const v of known) while (!v.startsWith(p)) p = p.slice(0, -1);
      if (p.length > this.input.value.trim().length) { this.input.value = p; this.picked = false; this.render(); }
    }
  }
}
