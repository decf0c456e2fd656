// End-to-end: the learning loop (issue 15, point 3). Four Bandai takes (walk and run, two
// styles) segmented into half cycles; one run confirmed and propagated. In the page, a
// person corrects the clip under review in take:1 to walk (C, type, ↓ Enter: a new symbol): the confirm
// re-proposes clips in every take, the page says how many, and the walk take of the other style
// now proposes walk. Then A accepts the next proposal and the page says again what changed.
// Screenshot in E2E_OUT.
import path from 'node:path';
import { setUp, startServer, browserContext, openPage, check, finish, out, waitFor, settled } from './harness.mjs';

const env = await setUp(['dataset-1_walk_normal_001.bvh', 'dataset-1_run_normal_001.bvh',
  'dataset-1_walk_happy_001.bvh', 'dataset-1_run_happy_001.bvh']);
env.run('segment', '--all', '--method', 'contacts');
const clipsOf = (take) => JSON.parse(env.run('query', '--take', `take:${take}`, '--json'));
// A run confirmed before the session (by another person), and propagated: proposals near it say
// run, with the kNN's confidence (walks too, where a walk is that close: stale proposals).
env.run('label', `clip:${clipsOf(2)[0].id}`, 'run', '--confirm');
env.run('label', '--propagate');
// Every proposal's symbol and confidence, to see which changed.
const snapshot = () => new Map(JSON.parse(env.run('query', '--status', 'proposed', '--json')).map((c) => [c.id, `${c.symbol} ${c.confidence}`]));
const { url } = await startServer(env, ['--grammar', '']);

await finish(env, async () => {
  const page = await openPage(await browserContext(env), url);
  await settled(page);
  const before = snapshot();
  // The clip under review in take:1, corrected to walk (C opens the symbol picker).
  await page.keyboard.press('c');
  await page.keyboard.type('walk');
  // (walk may be a new symbol by now: ↓ picks the typed text, or the one symbol it starts)
  await page.keyboard.press('ArrowDown');
  await page.keyboard.press('Enter');
  await waitFor(page, () => document.body.dataset.propagated !== undefined, null, 'the correction to propagate', 60000);
  await settled(page);
  const shown = Number(await page.evaluate(() => document.body.dataset.propagated));
  const learned = await page.textContent('#learned');
  const after = snapshot();
  const changed = [...after].filter(([id, v]) => before.get(id) !== v).length;
  check(shown > 0, `the correction changed ${shown} proposal(s): "${learned}"`);
  check(shown === changed, `the page says ${shown} proposal(s) changed, the database has ${changed} changed`);
  check(/proposal\(s\) changed in all takes/.test(learned), `the page shows the count: "${learned}"`);

  // take:3, the other style's walk: its proposals say walk (from the corrected clip); take:4's
  // run.
  const walks = clipsOf(3).filter((c) => c.status === 'proposed');
  const runs = clipsOf(4).filter((c) => c.status === 'proposed');
  const share = (list, symbol) => list.filter((c) => c.symbol === symbol).length / Math.max(list.length, 1);
  check(share(walks, 'walk') >= 0.8, `take:3 (walk, happy) proposes walk for ${(100 * share(walks, 'walk')).toFixed(0)}% of ${walks.length} clips`);
  check(share(runs, 'run') >= 0.8, `take:4 (run, happy) proposes run for ${(100 * share(runs, 'run')).toFixed(0)}% of ${runs.length} clips`);

  // The queue comes ordered by expected gain.
  const queue = await page.evaluate(() => window.__annotator.proposals.map((p) => p.gain));
  check(queue.length > 0 && queue.every((g, i) => g != null && (i === 0 || queue[i - 1] >= g)), `the queue is ordered by gain: ${JSON.stringify(queue.slice(0, 5))}`);

  // Accepting the next proposal reports again (possibly 0 changes: it agreed with its neighbours).
  await page.evaluate(() => { delete document.body.dataset.propagated; });
  await page.keyboard.press('a');
  await waitFor(page, () => document.body.dataset.propagated !== undefined, null, 'the accept to propagate', 60000);
  await settled(page);
  const second = await page.textContent('#learned');
  check(/of \d+ clips confirmed/.test(second), `after A the page shows: "${second}"`);
  await page.screenshot({ path: path.join(out, 'learning-loop.png') });

  // The annotation log replays to the catalog (mogra check exits non-zero otherwise).
  let consistent = true;
  try { env.run('check'); } catch (err) { consistent = false; console.log(String(err.stdout || err)); }
  check(consistent, 'mogra check passes after the edits and their propagation');
});
