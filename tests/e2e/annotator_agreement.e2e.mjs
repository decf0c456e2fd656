// End-to-end: two annotators on the same takes (issue 15 point 6). The default track's labels are
// made with the CLI; the page is opened as bob on his own track (?who=bob&track=bob) compared
// with the default track (?compare=default): the agreement panel shows the API's report, D steps
// through the disagreements (opening the other take; bob's clip there selected, or the frames he
// left unlabelled marked), his two fixes with palette keys empty the list, and the default
// track's clips never change. Screenshots in E2E_OUT.
import path from 'node:path';
import { setUp, startServer, browserContext, openPage, check, finish, out, annotator, waitFor, settled, apiGet } from './harness.mjs';

const env = await setUp(['dataset-1_bow_normal_001.bvh', 'dataset-1_bye_feminine_001.bvh']);
const add = (track, ...args) => env.run('--track', track, '--who', track === 'default' ? 'ana' : track, 'clip', 'add', ...args);
add('default', 'take:1', '10', '100', 'bow', '--confirm');
add('default', 'take:2', '20', '90', 'bye', '--confirm');
add('bob', 'take:1', '18', '100', 'bow', '--confirm');
add('bob', 'take:2', '20', '70', 'bye', '--confirm');
add('bob', 'take:2', '70', '90', 'wave', '--confirm');
const defaultBefore = env.run('query', '--json');
const { url } = await startServer(env, ['--grammar', '']);

await finish(env, async () => {
  const report = await apiGet(url, '/api/agreement?who=bob&who=default');
  check(report.disagreements.length === 2, `the API lists 2 disagreements: ${JSON.stringify(report.disagreements)}`);
  const page = await openPage(await browserContext(env), `${url}?who=bob&track=bob&compare=default`);
  await waitFor(page, () => document.body.dataset.disagreements === '2', null, 'the agreement panel');
  const summary = await page.textContent('#agreement-summary');
  check(summary.includes(`kappa ${report.overall.kappa.toFixed(3)}`), `the panel shows the API's kappa ${report.overall.kappa}: "${summary}"`);
  check((await page.textContent('#who')).includes('track bob'), 'the header names the track the page edits');
  const s0 = await annotator(page);
  check(s0.clips.length === 1 && s0.clips[0].first === 18, `the page shows bob's clips of take:1 only: ${JSON.stringify(s0.clips.map((c) => [c.first, c.end, c.symbol, c.track]))}`);

  // D: the first disagreement, take:1 [10, 18): bob left it unlabelled, the default track has bow.
  await page.keyboard.press('d');
  await settled(page);
  let marks = await page.evaluate(() => ({ take: window.__annotator.take.id, a: window.__annotator.markIn, b: window.__annotator.markOut }));
  check(marks.take === 1 && marks.a === 10 && marks.b === 18, `D marks take:1 [10, 18): ${JSON.stringify(marks)}`);
  check((await page.textContent('#agreement-current')).includes('1 / 2: take:1 [10, 18) · A (unlabelled) · B bow'), 'the panel names the first disagreement');
  await page.screenshot({ path: path.join(out, 'agreement-take1.png') });

  // D again: the second, in take:2, which opens; bob has a clip there (wave): it is selected.
  await page.keyboard.press('d');
  await waitFor(page, () => window.__annotator.take.id === 2 && document.body.dataset.ready === '1', null, 'take:2 to open');
  await settled(page);
  const second = await page.evaluate(() => {
    const S = window.__annotator;
    return { a: S.markIn, b: S.markOut, selected: S.clips.find((c) => c.id === S.selected)?.symbol, frame: Math.floor(S.frame) };
  });
  check(second.selected === 'wave' && second.a == null && second.frame === 70, `D on take:2 [70, 90) selects bob's wave clip: ${JSON.stringify(second)}`);
  await page.screenshot({ path: path.join(out, 'agreement-take2.png') });

  // Bob relabels it bye with its palette key: one disagreement is left.
  const keyOf = (name) => page.evaluate((n) => window.__annotator.symbols.findIndex((s) => s.name === n) + 1, name);
  const bye = await keyOf('bye');
  check(bye >= 1 && bye <= 9, `bye is palette key ${bye}`);
  await page.keyboard.press(String(bye));
  await waitFor(page, () => document.body.dataset.disagreements === '1', null, 'the report to drop to 1 disagreement after the relabel');
  await settled(page);
  // D: the one left, take:1 [10, 18), marked; bob's bow key creates the clip he had left out.
  await page.keyboard.press('d');
  await waitFor(page, () => window.__annotator.take.id === 1 && document.body.dataset.ready === '1', null, 'take:1 to open again');
  await settled(page);
  marks = await page.evaluate(() => ({ a: window.__annotator.markIn, b: window.__annotator.markOut }));
  check(marks.a === 10 && marks.b === 18, `D marks take:1 [10, 18) again: ${JSON.stringify(marks)}`);
  await page.keyboard.press(String(await keyOf('bow')));
  await waitFor(page, () => document.body.dataset.disagreements === '0', null, 'no disagreement left');
  await settled(page);
  check((await page.textContent('#agreement-current')) === 'no disagreements', 'the panel says no disagreements');
  const bob = JSON.parse(env.run('--track', 'bob', 'query', '--json')).map((c) => [c.take, c.first, c.end, c.symbol, c.track]);
  const want = [['take:1', 10, 18, 'bow', 'bob'], ['take:1', 18, 100, 'bow', 'bob'], ['take:2', 20, 70, 'bye', 'bob'], ['take:2', 70, 90, 'bye', 'bob']];
  check(JSON.stringify(bob) === JSON.stringify(want), `bob's track after his fixes: ${JSON.stringify(bob)}`);
  check(env.run('query', '--json') === defaultBefore, 'the default track is exactly as the CLI left it');
  check(env.run('check').includes('consistent'), '`mogra check` replays the log consistently');
  await page.screenshot({ path: path.join(out, 'agreement-fixed.png') });
});
