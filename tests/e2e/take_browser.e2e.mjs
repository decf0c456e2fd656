// End-to-end: the take browser on a generated 10,000-take database (issue 15). The page asks for
// one page of takes at a time and draws only the rows on screen; status counts, sessions and
// performers, search, the status filter, scrolling to the end, U / ⇧U / J / K, and an edit that
// moves a take from unlabelled to proposed. Screenshots in E2E_OUT. Timings go to the bench
// (bench/take_browser.mjs), not here.
import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { setUpGenerated, startServer, browserContext, openPage, check, finish, out, waitFor, settled, seekTo } from './harness.mjs';

const TAKES = 10000;
const env = await setUpGenerated('takes.mogra');
const made = execFileSync(process.env.MOGRA_BENCH_TAKES, ['--make-db', env.db, '--takes', String(TAKES)], { encoding: 'utf8' });
console.log(made.trim());
const { url } = await startServer(env);

await finish(env, async () => {
  const context = await browserContext(env);
  const page = context.pages()[0] || await context.newPage();
  const listings = [];
  page.on('response', async (res) => {
    const u = new URL(res.url());
    if (u.pathname.startsWith('/api/takes') && !/\/api\/takes\/\d/.test(u.pathname)) {
      listings.push({ path: u.pathname + u.search, bytes: (await res.body().catch(() => Buffer.alloc(0))).length });
    }
  });
  await openPage(context, url);
  const B = () => page.evaluate(() => {
    const b = window.__browser;
    return { total: b.total, counts: b.counts, groups: b.groups.length, drawn: document.querySelectorAll('#take-list-rows .take-row').length,
      take: window.__annotator.take && window.__annotator.take.id };
  });
  let b = await B();
  check(b.total === TAKES, `the list holds ${b.total} takes`);
  check(b.counts.unlabelled === 2500 && b.counts.proposed === 2500 && b.counts.confirmed === 5000 && b.counts.invalid === 2500,
    `status counts ${JSON.stringify(b.counts)}`);
  check(b.groups === 100, `${b.groups} (session, performer) groups`);
  check(b.drawn > 5 && b.drawn < 80, `${b.drawn} rows drawn for ${TAKES} takes`);
  check(!listings.some((l) => l.path === '/api/takes'), 'the page never asks for every take');
  const biggest = Math.max(...listings.map((l) => l.bytes));
  check(biggest < 200 * 1024, `largest listing answer ${biggest} bytes (${listings.length} request(s))`);
  const groupLabels = await page.$$eval('#take-groups li', (lis) => lis.map((li) => li.textContent));
  check(groupLabels[0].startsWith('all sessions') && groupLabels[1].startsWith('session-01') && groupLabels[2].startsWith('performer-A'),
    `groups listed: ${groupLabels.slice(0, 3).join(' | ')}`);
  await page.screenshot({ path: path.join(out, 'take-browser.png') });

  // Scroll to the end: the last take of the last session is drawn.
  await page.evaluate(() => { const l = document.getElementById('take-list'); l.scrollTop = l.scrollHeight; });
  await waitFor(page, () => [...document.querySelectorAll('#take-list-rows .take-row .name')].some((n) => n.textContent === 'take_10000'), null, 'take_10000 at the end of the list', 30000);

  // A session, then a performer of it.
  await page.click('#take-groups li[data-session="session-07"][data-performer=""]');
  await waitFor(page, () => window.__browser.total === 400, null, 'session-07: 400 takes');
  await page.click('#take-groups li[data-session="session-07"][data-performer="performer-B"]');
  await waitFor(page, () => window.__browser.total === 100, null, 'session-07 / performer-B: 100 takes');
  b = await B();
  check(b.counts.unlabelled === 25 && b.counts.invalid === 25, `the group's counts ${JSON.stringify(b.counts)}`);
  await page.click('#take-groups li.level0');
  await waitFor(page, () => window.__browser.total === 10000, null, 'all sessions again');

  // The status filter.
  await page.click('#status-filter button[data-status="invalid"]');
  await waitFor(page, () => window.__browser.total === 2500, null, 'invalid: 2500 takes');
  const marks = await page.$$eval('#take-list-rows .take-row', (rows) => rows.filter((r) => r.dataset.take).every((r) => r.classList.contains('invalid')));
  check(marks, 'every drawn row of the invalid filter is marked invalid');
  await page.click('#status-filter button[data-status="invalid"]');  // off again
  await waitFor(page, () => window.__browser.total === 10000, null, 'the filter off');

  // Search (T), Enter opens the first match.
  await page.keyboard.press('t');
  await page.keyboard.type('take_09999');
  await page.keyboard.press('Enter');
  await waitFor(page, () => window.__annotator.take && window.__annotator.take.id === 9999 && document.body.dataset.ready === '1', null, 'take:9999 opened from the search', 30000);
  check((await B()).total === 1, 'the search leaves one take');
  await page.fill('#take-search', '');
  await page.keyboard.press('Enter');  // Enter in the empty search: every take, the first opened
  await waitFor(page, () => window.__browser.total === 10000 && window.__annotator.take.id === 1, null, 'the search cleared, take:1 open', 30000);

  // U: the next take still to label (take:1 unlabelled → take:2 proposed → take:5 unlabelled).
  const press = async (key, id, what) => {
    await page.keyboard.press(key);
    await waitFor(page, (t) => window.__annotator.take.id === t && document.body.dataset.ready === '1', id, what, 30000);
  };
  await press('u', 2, 'U: take:2 (proposed)');
  await press('u', 5, 'U: take:5, past the confirmed take:3 and take:4');
  await press('Shift+U', 2, '⇧U: back to take:2');
  await press('j', 3, 'J: take:3, the next of the list whatever its status');
  await press('k', 2, 'K: take:2');
  const current = await page.$eval('#take-list-rows .take-row.current', (r) => r.dataset.take).catch(() => null);
  check(current === '2', `the list marks the open take (${current})`);

  // An edit: a clip on the unlabelled take:5 makes it proposed, and the counts follow.
  await press('u', 5, 'U: take:5');
  await page.keyboard.press('[');
  await seekTo(page, 10);
  await page.keyboard.press(']');
  await page.keyboard.press('1');
  await settled(page);
  await waitFor(page, () => window.__browser.counts.unlabelled === 2499 && window.__browser.counts.proposed === 2501, null, 'counts after the new clip: 2499 unlabelled, 2501 proposed');
  const row = await page.$eval('#take-list-rows .take-row[data-take="5"]', (r) => r.className).catch(() => '');
  check(row.includes('proposed'), `take:5's row is proposed now (${row})`);
  await page.screenshot({ path: path.join(out, 'take-browser-edited.png') });
});
