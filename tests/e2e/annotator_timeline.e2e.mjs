// End-to-end: a long take on the timeline and the side panel (issue 22): labels without zoom, the
// colour legend, the view following the playhead and the selection (item 18); proposal numbers,
// grammar chips, a symbol field without stale text (19); events asked for, listed, edited and
// deleted, a new tick above the playhead (20); `--grammar ""` (17). Screenshots in E2E_OUT.
import path from 'node:path';
import { setUp, startServer, browserContext, openPage, check, finish, out, grammarPath, annotator, waitFor, seekTo, apiGet, settled } from './harness.mjs';

// The take: Bandai Namco's dance-short, 1,901 frames; a walk for the second take.
const env = await setUp(['dataset-1_dance-short_normal_001.bvh', 'dataset-1_walk_normal_001.bvh']);
env.run('segment', '--all', '--method', 'contacts');
env.run('confirm', '--above', '0.7');
const { url } = await startServer(env, ['--grammar', grammarPath('locomotion.mg')]);

// The canvas pixel (device pixels) at a frame and a CSS y.
const pixel = (page, frame, y) => page.evaluate(([f, cssY]) => {
  const S = window.__annotator, tl = document.getElementById('timeline');
  const x = Math.round(((f + 0.5 - S.view0) / (S.view1 - S.view0)) * tl.width);
  const d = tl.getContext('2d').getImageData(x, Math.round(cssY * window.devicePixelRatio), 1, 1).data;
  return [d[0], d[1], d[2]];
}, [frame, y]);
const hex = (rgb) => '#' + rgb.map((v) => v.toString(16).padStart(2, '0')).join('');
const inView = (s, first, end) => first >= s.view0 && end <= s.view1;

await finish(env, async () => {
  const page = await openPage(await browserContext(env), url);
  // A long take is labelled with the take browser hidden (☰ takes): the timeline gets the
  // window's width, which is what the label and colour checks below are about.
  await page.click('#browser-toggle');
  await page.waitForTimeout(300);
  const s0 = await annotator(page);
  check(s0.clips.length > 40 && s0.view1 - s0.view0 === 1901, `take:1 shows all 1901 frames with ${s0.clips.length} clips`);
  await page.waitForTimeout(200);
  await page.screenshot({ path: path.join(out, 'timeline-long-take.png') });

  // Item 18: labels without zooming: runs of one symbol labelled once, abbreviated to fit.
  // Every block 20 px wide or more (room for any short form) is labelled, and most blocks are;
  // narrower ones have the colour, the legend and the tooltip.
  const labels = await page.evaluate(() => window.__annotator.drawnLabels || []);
  const labelled = new Set(labels.flatMap((l) => l.ids));
  const share = labelled.size / s0.clips.length;
  const width = await page.evaluate(() => document.getElementById('timeline').clientWidth);
  const runs = [];  // adjacent clips of one symbol
  for (const c of [...s0.clips].sort((a, b) => a.first - b.first)) {
    const last = runs[runs.length - 1];
    if (last && last.symbol === c.symbol && c.first <= last.end + 1) { last.end = Math.max(last.end, c.end); last.ids.push(c.id); }
    else runs.push({ symbol: c.symbol, first: c.first, end: c.end, ids: [c.id] });
  }
  const wide = runs.filter((r) => ((r.end - r.first) / 1901) * width >= 20);
  const missed = wide.filter((r) => !r.ids.every((id) => labelled.has(id))).map((r) => `${r.symbol} [${r.first}, ${r.end})`);
  check(share >= 0.5 && wide.length >= 3 && missed.length === 0,
    `${(100 * share).toFixed(0)}% of the ${s0.clips.length} clips carry a label at full view, all ${wide.length} runs ≥ 20 px wide (unlabelled: ${missed}); ${labels.length} labels: ${labels.slice(0, 8).map((l) => l.text).join(', ')}…`);
  // The colour legend: a chip per symbol of the take, its swatch the colour of its blocks.
  const confirmed = s0.clips.filter((c) => c.status === 'confirmed');
  for (const symbol of [...new Set(confirmed.map((c) => c.symbol))]) {
    const c = confirmed.filter((x) => x.symbol === symbol).sort((a, b) => (b.end - b.first) - (a.end - a.first))[0];
    const onCanvas = hex(await pixel(page, Math.floor((c.first + c.end) / 2), 60));
    const swatch = await page.$eval(`#legend .chip[data-symbol="${symbol}"] .swatch`, (e) => getComputedStyle(e).backgroundColor).catch(() => 'none');
    const rgb = (swatch.match(/\d+/g) || []).slice(0, 3).map(Number);
    check(rgb.length === 3 && hex(rgb) === onCanvas, `legend swatch of ${symbol} ${swatch} is the colour of clip:${c.id} on the timeline (${onCanvas})`);
  }

  // Item 18: zoomed in at the end, a new clip at frames 0–11 comes into view.
  const box = await page.locator('#timeline').boundingBox();
  await page.mouse.move(box.x + box.width - 5, box.y + 50);
  for (let i = 0; i < 12; ++i) { await page.mouse.wheel(0, -100); await page.waitForTimeout(20); }
  let s = await annotator(page);
  check(s.view0 > 1000, `zoomed in at the end: view [${s.view0.toFixed(0)}, ${s.view1.toFixed(0)})`);
  await page.keyboard.press('Home');
  s = await annotator(page);
  check(inView(s, 0, 1), `Home brings the playhead into view: [${s.view0.toFixed(0)}, ${s.view1.toFixed(0)})`);
  // Mark 0–11 over an existing clip's frames, pan away, then assign: the new clip is shown.
  await page.keyboard.press('BracketLeft');
  await seekTo(page, 10);
  await page.keyboard.press('BracketRight');
  await page.evaluate(() => { const S = window.__annotator; const span = S.view1 - S.view0; S.view0 = 1901 - span; S.view1 = 1901; });
  const count = s.clips.length;
  await page.keyboard.press('1');
  await settled(page);
  await waitFor(page, (n) => window.__annotator.clips.length === n + 1, count, 'the new clip');
  s = await annotator(page);
  const made = s.clips.find((c) => c.id === s.selected);
  check(made && made.first === 0 && made.end === 11 && inView(s, 0, 11), `new clip:${made && made.id} [0, 11) is in view [${s.view0.toFixed(0)}, ${s.view1.toFixed(0)})`);
  // …and the view follows the playhead during playback (at 4×: past the view within 2 s).
  await page.selectOption('#speed', '4');
  await page.keyboard.press('Space');
  let followed = true;
  for (let i = 0; i < 20; ++i) {
    await page.waitForTimeout(100);
    const p = await annotator(page);
    followed = followed && p.frame >= Math.floor(p.view0) && p.frame <= Math.ceil(p.view1);
  }
  await page.keyboard.press('Space');
  await page.selectOption('#speed', '1');
  s = await annotator(page);
  check(followed && s.frame > s.view1 - s.view0, `the view followed the playhead to frame ${s.frame} ([${s.view0.toFixed(0)}, ${s.view1.toFixed(0)}))`);

  // Item 19: proposal numbers are whole, inside the panel.
  await page.keyboard.press('Backslash');
  const numbers = await page.$$eval('#proposals li', (lis) => {
    const side = document.getElementById('side').getBoundingClientRect();
    return lis.map((li) => { const n = li.querySelector('.n'); const r = n ? n.getBoundingClientRect() : null; return { text: n && n.textContent, inside: r && r.left >= side.left && r.right <= side.right && n.scrollWidth <= n.clientWidth + 1 }; });
  });
  check(numbers.length >= 10 && numbers.every((n, i) => n.text === `${i + 1}.` && n.inside), `${numbers.length} proposal numbers 1.–${numbers.length}. shown whole`);
  // Grammar chips: each on one line, inside the panel.
  const chips = await page.$$eval('#grammar-actions .chip', (els) => {
    const side = document.getElementById('side'), r0 = side.getBoundingClientRect();
    return els.map((e) => ({ text: e.textContent, lines: e.getClientRects().length, right: e.getBoundingClientRect().right, limit: r0.right - 4 }));
  });
  const hyphenated = chips.filter((c) => c.text.includes('-'));
  check(chips.length >= 10 && chips.every((c) => c.lines === 1 && c.right <= c.limit), `${chips.length} grammar chips (${hyphenated.length} hyphenated) each on one line inside the panel`);
  // The symbol field keeps no stale text.
  await page.keyboard.press('Tab');
  await page.keyboard.press('Slash');
  await page.keyboard.type('wal');
  await page.keyboard.press('Escape');
  check(await page.inputValue('#symbol-input') === '', 'Esc leaves the symbol field empty');
  const placeholder = await page.getAttribute('#symbol-input', 'placeholder');
  s = await annotator(page);
  check(placeholder.startsWith(s.clips.find((c) => c.id === s.selected).symbol), `the field's hint is the selected clip's symbol: '${placeholder}'`);
  await page.screenshot({ path: path.join(out, 'side-panel.png') });

  // Item 20: E asks for the kind, proposing the foot nearer the ground on a locomotion clip.
  s = await annotator(page);
  const clip = s.clips.find((c) => c.id === s.selected);
  const frame = clip.first + 3;
  await seekTo(page, frame);
  await page.keyboard.press('e');
  check(await page.evaluate(() => document.activeElement.id) === 'event-kind', 'E opens the kind field');
  const proposed = await page.inputValue('#event-kind');
  const lower = await page.evaluate((f) => {
    const S = window.__annotator, feet = S.skeleton.feet, y = (j) => S.positions[f * S.stride + j * 3 + 1];
    return y(feet.left) <= y(feet.right) ? 'contact_left' : 'contact_right';
  }, frame);
  check(proposed === lower, `E proposes '${proposed}' (the lower foot: ${lower}), not 'key'`);
  const kinds = await page.$$eval('#event-menu li', (lis) => lis.map((li) => li.dataset.value));
  check(['contact_left', 'contact_right', 'lift_left', 'lift_right'].every((k) => kinds.includes(k)), `the kind menu offers ${kinds.slice(0, 6)}`);
  await page.keyboard.press('Control+a');
  await page.keyboard.type('plant');
  await page.keyboard.press('Enter');
  await waitFor(page, (f) => window.__annotator.events.some((e) => e.frame === f && e.kind === 'plant'), frame, 'the plant event');
  const ev = (await annotator(page)).events.find((e) => e.frame === frame && e.kind === 'plant');
  // The new tick shows above the playhead (its frame is the current one).
  // (the playhead is red #f44; the mark is yellow, white while selected)
  const tick = await pixel(page, frame, 75);
  check(tick[0] > 200 && tick[1] > 160, `the new event's mark at the playhead shows on the canvas: rgb(${tick})`);
  // Listed in the panel…
  const row = page.locator(`#events li[data-event="${ev.id}"]`);
  check(await row.count() === 1 && await row.locator('.event-kind').inputValue() === 'plant', `event:${ev.id} is listed in the Events panel`);
  await page.screenshot({ path: path.join(out, 'events.png') });
  // …edited there (kind)…
  await row.locator('.event-kind').fill('heel_strike');
  await row.locator('.event-kind').press('Enter');
  await waitFor(page, (id) => window.__annotator.events.some((e) => e.id === id && e.kind === 'heel_strike'), ev.id, 'the edited kind');
  const stored = (await apiGet(url, `/api/takes/1/events`)).find((e) => e.id === ev.id);
  check(stored && stored.kind === 'heel_strike', `the database has event:${ev.id} ${stored && stored.kind}`);
  // …and deleted there.
  await page.locator(`#events li[data-event="${ev.id}"] .remove`).click();
  await waitFor(page, (id) => !window.__annotator.events.some((e) => e.id === id), ev.id, 'the removed event');
  check(!(await apiGet(url, `/api/takes/1/events`)).some((e) => e.id === ev.id), `event:${ev.id} is gone from the database`);
  await page.keyboard.press('Control+z');
  await waitFor(page, (id) => window.__annotator.events.some((e) => e.id === id), ev.id, 'Ctrl+Z restores the event');

  // Item 17: --grammar "" is no grammar: no terminals, no verdict, the database's symbols offered.
  const bare = await startServer(env, ['--grammar', '']);
  check(/no grammar/.test(bare.server.startText()), `start-up line: ${bare.server.startText().trim()}`);
  const info = await apiGet(bare.url, '/api/info');
  check(info.grammar === null && info.terminals.length === 0, `--grammar "": grammar ${info.grammar}, ${info.terminals.length} terminals`);
  const page2 = await openPage(await browserContext(env), bare.url);
  const symbols = await page2.evaluate(() => window.__annotator.symbols.map((x) => `${x.name}:${x.inGrammar}`));
  check(symbols.length >= 3 && !(await page2.$('#legend .chip.outside')), `without a grammar the palette is the database's symbols, none marked: ${symbols}`);
  check(/no grammar/.test(await page2.textContent('#grammar-status')), `grammar panel: '${await page2.textContent('#grammar-status')}'`);
});
