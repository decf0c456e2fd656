// End-to-end: label by example (issue 15). A person marks one bow in one take, presses G, and
// proposals appear in the other takes: the page's proposal queue of another take holds them, and
// one Ctrl+Z takes them back. Screenshot in E2E_OUT.
import path from 'node:path';
import { setUp, startServer, browserContext, openPage, check, finish, out, annotator, waitFor, settled } from './harness.mjs';

const env = await setUp(['dataset-1_bow_normal_001.bvh', 'dataset-1_bow_happy_001.bvh', 'dataset-1_bow_old_001.bvh']);
// The mark: the bow of take:1 (Bandai's normal style), as a person would draw it.
env.run('clip', 'add', 'take:1', '0', '130', 'bow');
const { url } = await startServer(env, ['--grammar', '']);

await finish(env, async () => {
  const page = await openPage(await browserContext(env), url);
  await page.keyboard.press('Tab');
  await waitFor(page, () => window.__annotator.selected != null, null, 'the marked clip to be selected');
  await page.keyboard.press('g');
  await waitFor(page, () => document.body.dataset.similar !== undefined, null, 'the search by example to answer', 60000);
  await settled(page);
  const found = Number(await page.evaluate(() => document.body.dataset.similar));
  const status = await page.textContent('#status');
  check(found >= 2, `G proposed ${found} segment(s) like the marked bow: ${status}`);

  // The other takes now have proposals of the same symbol, in the page's queue.
  for (const take of [2, 3]) {
    await page.click(`#take-list-rows .take-row[data-take="${take}"]`);  // the take browser
    await waitFor(page, (t) => window.__annotator.take && window.__annotator.take.id === t && document.body.dataset.ready === '1', take, `take:${take} to open`, 30000);
    await settled(page);
    const s = await annotator(page);
    const bows = s.proposals.filter((p) => p.symbol === 'bow' && p.origin === 'segment:examples');
    check(bows.length >= 1, `take:${take} has ${bows.length} bow proposal(s) from the example: ${JSON.stringify(bows.map((p) => [p.first, p.end, p.confidence]))}`);
    if (take === 2) await page.screenshot({ path: path.join(out, 'label-by-example.png') });
  }

  // One undo takes every proposal of the search back.
  await page.keyboard.press('Control+z');
  await settled(page);
  const left = JSON.parse(env.run('query', '--status', 'proposed', '--json')).filter((c) => c.origin === 'segment:examples');
  check(left.length === 0, `after Ctrl+Z, ${left.length} proposal(s) by example are left`);
});
