// End-to-end: the annotator's keyboard on segmented Bandai Namco takes (issue 22): Enter in the
// type-ahead (item 1), empty and ambiguous prefixes (2), the database's own symbols (17), E twice
// (9), Delete with an undo hint and per-author Ctrl+Z (21), loop, Shift+Tab, palette keys past 9,
// bulk accept and the favicon (22).
import { setUp, startServer, browserContext, openPage, check, finish, grammarPath, annotator, waitFor, seekTo, apiGet, settled } from './harness.mjs';

const env = await setUp(['dataset-1_walk_normal_001.bvh', 'dataset-1_dash_normal_001.bvh']);
env.run('segment', '--all', '--method', 'contacts');
const { url } = await startServer(env, ['--grammar', grammarPath('locomotion.mg')]);
const clipOf = (id) => apiGet(url, `/api/clips/${id}`);
const batches = () => JSON.parse(env.run('log', '--json', '--limit', '1000'));
const status = (page) => page.textContent('#status');

await finish(env, async () => {
  const problems = [];
  const page = await openPage(await browserContext(env), url, problems);

  // Item 22: the page loads without a failed request (the favicon was the console's only 404).
  check(problems.length === 0, `page load without failed requests or console errors: ${JSON.stringify(problems)}`);
  check(await page.evaluate(() => Boolean(document.querySelector('link[rel="icon"]'))), 'the page has an icon');

  // Item 1: select a proposed clip, `/`, type a unique prefix, Enter: labelled once, no conflict.
  await page.keyboard.press('Tab');
  const s0 = await annotator(page);
  const target = s0.clips.find((c) => c.id === s0.selected);
  check(target && target.status === 'proposed', `Tab selected proposed clip:${target && target.id} ${target && target.symbol}`);
  const newSymbol = target.symbol === 'run' ? 'idle' : 'run';
  const logBefore = batches().length;
  await page.keyboard.press('Slash');
  await page.keyboard.type(newSymbol.slice(0, 2));
  await page.keyboard.press('Enter');
  await waitFor(page, ([id, s]) => window.__annotator.clips.some((c) => c.id === id && c.symbol === s), [target.id, newSymbol], 'the label');
  await page.waitForTimeout(500);  // a stray confirm would have answered by now
  const banner = await page.evaluate(() => !document.getElementById('conflict').classList.contains('hidden'));
  check(!banner, `no conflict banner after '/${newSymbol.slice(0, 2)}' Enter (${await page.textContent('#conflict')})`);
  const labelled = await clipOf(target.id);
  check(labelled.symbol === newSymbol && labelled.status === 'proposed' && labelled.row_version === target.row_version + 1,
    `clip:${target.id} is ${labelled.symbol} ${labelled.status} v${labelled.row_version} (one edit, not confirmed by the same Enter)`);
  check(batches().length === logBefore + 1, `one log entry for one Enter (${batches().length - logBefore})`);

  // Item 2: an empty prefix and an ambiguous one commit nothing and say why; ↓ picks.
  await page.keyboard.press('Slash');
  await page.keyboard.press('Enter');
  check(/type a symbol/.test(await status(page)), `empty type-ahead: '${await status(page)}'`);
  await page.keyboard.type('wa');
  await page.keyboard.press('Enter');
  check(/'wa' matches 4 symbols/.test(await status(page)), `ambiguous 'wa': '${await status(page)}'`);
  const menu = await page.$$eval('#symbol-menu li:not(.new)', (lis) => lis.map((li) => li.dataset.value));
  check(JSON.stringify(menu) === JSON.stringify(['walk', 'walk-back', 'walk-left', 'walk-right']), `the menu offers ${menu}`);
  const unchanged = await clipOf(target.id);
  check(unchanged.row_version === labelled.row_version && unchanged.symbol === newSymbol, `nothing committed: ${unchanged.symbol} v${unchanged.row_version}`);
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Enter');
  await waitFor(page, (id) => window.__annotator.clips.some((c) => c.id === id && c.symbol === 'walk-back'), target.id, '↓↓ Enter: walk-back');
  check(await page.inputValue('#symbol-input') === '', 'the symbol field is empty after the edit (item 19)');

  // Item 17: the segmenter's labels are terminals of the locomotion grammar: /dash assigns dash;
  // the database's other symbols are offered, marked.
  await page.keyboard.press('Slash');
  await page.keyboard.type('dash');
  await page.keyboard.press('Enter');
  await waitFor(page, (id) => window.__annotator.clips.some((c) => c.id === id && c.symbol === 'dash'), target.id, '/dash');
  env.run('clip', 'add', 'take:2', '0', '5', 'stumble');
  env.run('clip', 'add', 'take:2', '5', '9', 'shuffle-step');
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]');
  await page.keyboard.press('Slash');
  await page.keyboard.type('st');
  const offered = await page.$$eval('#symbol-menu li:not(.new)', (lis) => lis.map((li) => `${li.dataset.value}:${li.classList.contains('warn')}:${li.textContent}`));
  check(offered.length === 1 && /^stumble:true:.*not in the grammar/.test(offered[0]), `'st' offers the database's stumble, marked: ${offered}`);
  await page.keyboard.press('Escape');

  // Item 22: palette keys past 9: 0 is the 10th symbol, Shift+1 the 11th.
  const symbols = await page.evaluate(() => (window.__annotator.symbols || []).map((s) => s.name));
  check(symbols.length >= 11, `${symbols.length} symbols on the palette: ${symbols}`);
  const keys = await page.$$eval('#legend .chip', (chips) => chips.map((c) => `${c.querySelector('kbd').textContent}=${c.dataset.symbol}`));
  check(keys[9] === `0=${symbols[9]}` && keys[10] === `⇧1=${symbols[10]}`, `palette keys: ${keys.slice(8, 11)}`);
  await page.keyboard.press('Tab');
  let sel = (await annotator(page)).selected;
  await page.keyboard.press('Shift+Digit1');
  await waitFor(page, ([id, s]) => window.__annotator.clips.some((c) => c.id === id && c.symbol === s), [sel, symbols[10]], `Shift+1 assigns ${symbols[10]}`);
  await page.keyboard.press('Digit0');
  await waitFor(page, ([id, s]) => window.__annotator.clips.some((c) => c.id === id && c.symbol === s), [sel, symbols[9]], `0 assigns ${symbols[9]}`);

  // Item 22: Shift+Tab goes back; Shift+N steps back through the proposals.
  const order = (await annotator(page)).clips.map((c) => c.id);
  const at = order.indexOf(sel);
  await page.keyboard.press('Tab');
  await page.keyboard.press('Tab');
  await page.keyboard.press('Shift+Tab');
  check((await annotator(page)).selected === order[at + 1], `Tab Tab Shift+Tab selects the next clip (clip:${order[at + 1]})`);
  await page.keyboard.press('n');
  await page.keyboard.press('n');
  await page.keyboard.press('Shift+N');
  const q = await page.evaluate(() => ({ index: window.__annotator.proposalIndex, selected: window.__annotator.selected, ids: window.__annotator.proposals.map((p) => p.id) }));
  check(q.index === 1 && q.selected === q.ids[1], `N N Shift+N: proposal 2 of the queue (${q.index + 1})`);

  // Item 9 (page side): E twice at one frame makes one event and says so. The second E proposes
  // the kind added last.
  await seekTo(page, 40);
  await page.keyboard.press('e');
  await page.keyboard.press('Control+a');
  await page.keyboard.type('mark');
  await page.keyboard.press('Enter');
  await waitFor(page, () => window.__annotator.events.some((e) => e.frame === 40 && e.kind === 'mark'), null, 'the first E');
  await page.keyboard.press('e');
  check(await page.inputValue('#event-kind') === 'mark', `the second E proposes the last kind: '${await page.inputValue('#event-kind')}'`);
  await page.keyboard.press('Enter');
  await settled(page);
  const at40 = (await annotator(page)).events.filter((e) => e.frame === 40 && e.kind === 'mark');
  check(at40.length === 1, `E, E at frame 40: ${at40.length} mark event(s)`);
  check(/already at frame 40/.test(await status(page)), `the second E says: '${await status(page)}'`);

  // Item 21: Delete removes with an undo hint; Ctrl+Z undoes this page's author only.
  await page.keyboard.press('Tab');
  sel = (await annotator(page)).selected;
  await page.keyboard.press('Backspace');
  await settled(page);
  await waitFor(page, (id) => !window.__annotator.clips.some((c) => c.id === id), sel, 'the removal');
  const toast = await page.evaluate(() => !document.getElementById('toast').classList.contains('hidden') && document.getElementById('toast').textContent);
  check(toast && /Removed clip:/.test(toast) && /Undo/.test(toast), `Backspace shows an undo hint: '${toast}'`);
  // Someone else (the CLI, as e2e) edits meanwhile; the page's Ctrl+Z must not take that back.
  const other = (await annotator(page)).clips.find((c) => c.id !== sel);
  env.run('label', `clip:${other.id}`, 'idle');
  await page.keyboard.press('Control+z');
  await settled(page);
  await waitFor(page, (id) => window.__annotator.clips.some((c) => c.id === id), sel, 'Ctrl+Z brings the clip back');
  const otherNow = await clipOf(other.id);
  check(otherNow.symbol === 'idle', `the CLI's edit by another author stays: clip:${other.id} ${otherNow.symbol}`);
  check(/browser/.test(await status(page)), `the page says whose edit it undid: '${await status(page)}'`);

  // Item 22: bulk accept of the proposals on screen at or above a confidence (one undo).
  await page.keyboard.press('Backslash');
  await page.evaluate(() => { const S = window.__annotator; S.view0 = 0; S.view1 = Math.min(S.take.frames, 120); });
  await page.fill('#bulk-threshold', '0.5');
  await page.evaluate(() => document.activeElement.blur());
  const before = await annotator(page);
  const onScreen = before.proposals.filter((p) => p.confidence >= 0.5 && p.end > before.view0 && p.first < before.view1).map((p) => p.id);
  const offScreen = before.proposals.filter((p) => !onScreen.includes(p.id)).map((p) => p.id);
  check(onScreen.length >= 2 && offScreen.length >= 1, `${onScreen.length} proposals on screen ≥ 0.5, ${offScreen.length} others`);
  await page.keyboard.press('Shift+A');
  await waitFor(page, (ids) => ids.every((id) => window.__annotator.clips.find((c) => c.id === id)?.status === 'confirmed'), onScreen, 'Shift+A');
  const after = await annotator(page);
  check(offScreen.every((id) => after.clips.find((c) => c.id === id)?.status === 'proposed'), 'the proposals off screen are still proposed');
  await page.keyboard.press('Control+z');
  await waitFor(page, (ids) => ids.every((id) => window.__annotator.clips.find((c) => c.id === id)?.status === 'proposed'), onScreen, 'one Ctrl+Z takes the bulk accept back');

  // Item 22: loop playback of the selected clip.
  await page.keyboard.press('Tab');
  const looping = await annotator(page);
  const looped = looping.clips.find((c) => c.id === looping.selected);
  await page.keyboard.press('l');
  await page.keyboard.press('Space');
  const frames = [];
  for (let i = 0; i < 30; ++i) { frames.push((await annotator(page)).frame); await page.waitForTimeout(60); }
  await page.keyboard.press('Space');
  await page.keyboard.press('l');
  const inside = frames.every((f) => f >= looped.first && f < looped.end);
  const wrapped = frames.some((f, i) => i > 0 && f < frames[i - 1]);
  check(inside && wrapped, `loop over clip:${looped.id} [${looped.first}, ${looped.end}): frames ${frames.join(' ')}`);
});
