// End-to-end: the annotator's main flow in real headless Chromium on two Bandai Namco walks, with
// the locomotion grammar (as `make annotate`): playback rate, a clip made with the keyboard, two
// browsers editing one clip, a relation across takes, accepting a proposal, a screenshot.
import fs from 'node:fs';
import path from 'node:path';
import { setUp, startServer, browserContext, openPage, check, finish, out, grammarPath, apiGet } from './harness.mjs';

const env = await setUp(['dataset-1_walk_normal_001.bvh', 'dataset-1_walk-left_tired_001.bvh']);
const { url } = await startServer(env, ['--grammar', grammarPath('locomotion.mg')]);
const frameNow = (page) => page.evaluate(() => ({ frame: Number(document.getElementById('frame').textContent), t: performance.now() }));
const clipsOf = () => JSON.parse(env.run('query', '--take', 'take:1', '--json'));

await finish(env, async () => {
  const page = await openPage(await browserContext(env), url);
  const info = await page.evaluate(() => ({ fps: window.__annotator.take.fps, frames: window.__annotator.take.frames,
    terminals: window.__annotator.info.terminals, grammar: window.__annotator.info.grammar_name }));
  check(info.grammar === 'locomotion', `the page validates with the ${info.grammar} grammar`);

  // Play: the frame counter advances at the take's frame rate.
  await page.keyboard.press('Space');
  await page.waitForSelector('body[data-playing="1"]');
  const p0 = await frameNow(page);
  await page.waitForFunction((t0) => performance.now() - t0 > 2000, p0.t, { polling: 50 });
  const p1 = await frameNow(page);
  await page.keyboard.press('Space');
  await page.waitForSelector('body[data-playing="0"]');
  const rate = (p1.frame - p0.frame) / ((p1.t - p0.t) / 1000);
  check(Math.abs(rate - info.fps) / info.fps < 0.1, `playback at ${rate.toFixed(1)} frames/s, take at ${info.fps.toFixed(1)} fps`);

  // A clip made with the keyboard: in, out, a palette key; an event (E, type the kind, Enter); confirm.
  const start = Number(await page.textContent('#frame'));
  await page.keyboard.press('BracketLeft');
  for (let i = 0; i < 3; ++i) await page.keyboard.press('Shift+ArrowRight');
  await page.waitForFunction((f) => Number(document.getElementById('frame').textContent) === f, start + 30);
  await page.keyboard.press('BracketRight');
  const symbol = 'walk';
  const index = info.terminals.indexOf(symbol);
  check(index >= 0 && index < 9, `'${symbol}' is palette key ${index + 1}`);
  await page.keyboard.press(String(index + 1));
  await page.waitForSelector('body[data-clips="1"]');
  await page.keyboard.press('e');
  await page.waitForFunction(() => document.activeElement === document.getElementById('event-kind'));
  await page.keyboard.type('plant');
  await page.keyboard.press('Enter');
  await page.waitForSelector('body[data-events="1"]');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.__annotator.clips[0] && window.__annotator.clips[0].status === 'confirmed');
  const clips = clipsOf();
  check(clips.length === 1, `mogra query sees ${clips.length} clip(s) in take:1`);
  const clip = clips[0] || {};
  check(clip.first === start && clip.end === start + 31 && clip.symbol === symbol && clip.status === 'confirmed',
    `the clip is [${clip.first}, ${clip.end}) ${clip.symbol} ${clip.status}; expected [${start}, ${start + 31}) ${symbol} confirmed`);
  const shown = await apiGet(url, `/api/clips/${clip.id}`);
  check(shown.events.length === 1 && shown.events[0].frame === start + 30 && shown.events[0].kind === 'plant',
    `its event: ${JSON.stringify(shown.events)}`);

  // Two browser contexts edit the same clip: the second gets the conflict, nothing is lost.
  const page2 = await openPage(await browserContext(env), url);
  for (const p of [page, page2]) {
    await p.keyboard.press('Tab');
    await p.waitForFunction((id) => window.__annotator.selected === id, clip.id);
  }
  const other = info.terminals.find((t) => t !== symbol && t !== 'run');
  for (const [p, s] of [[page, 'run'], [page2, other]]) {
    await p.keyboard.press('Slash');
    await p.keyboard.type(s);
    await p.keyboard.press('Enter');
    if (p === page) await p.waitForFunction(() => window.__annotator.clips[0].symbol === 'run');
  }
  await page2.waitForSelector('#conflict:not(.hidden)');
  const banner = await page2.textContent('#conflict');
  check(/Conflict/.test(banner) && /run/.test(banner), `second context shows: ${banner}`);
  await page2.waitForFunction(() => window.__annotator.clips[0].symbol === 'run');
  const after = clipsOf();
  check(after.length === 1 && after[0].symbol === 'run' && after[0].row_version === clip.row_version + 1,
    `after the conflict the database holds ${after.map((c) => `${c.symbol} v${c.row_version}`).join(', ')}`);

  // Relations across takes of one session: A in take 1 (the page), B in take 2 (added by the CLI).
  env.run('clip', 'add', 'take:2', '10', '40', 'walk-left');
  const b2 = JSON.parse(env.run('query', '--take', 'take:2', '--json'))[0];
  await page.keyboard.press('Tab');
  await page.waitForFunction((id) => [...document.querySelectorAll('#rel-b option')].some((o) => Number(o.value) === id), b2.id);
  await page.selectOption('#rel-b', String(b2.id));
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press('r');
  await page.waitForFunction(() => /relation:\d+/.test(document.getElementById('rel-result').textContent));
  const relation = (await apiGet(url, `/api/clips/${clip.id}`)).relations;
  check(relation.length === 1 && relation[0].clip_b === b2.ref && relation[0].kind === 'pass->catch',
    `relation across takes: ${await page.textContent('#rel-result')}`);

  // Proposals: segment the take from the CLI, accept the most confident proposal with A.
  env.run('segment', 'take:1', '--method', 'contacts');
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  await page.waitForFunction(() => window.__annotator.proposals.length > 0);
  const proposal = await page.evaluate(() => window.__annotator.proposals[0]);
  await page.keyboard.press('a');
  await page.waitForFunction((id) => window.__annotator.clips.some((c) => c.id === id && c.status === 'confirmed'), proposal.id);
  const accepted = await apiGet(url, `/api/clips/${proposal.id}`);
  check(accepted.status === 'confirmed' && accepted.symbol === proposal.symbol,
    `proposal clip:${proposal.id} ${proposal.symbol} accepted: ${accepted.status}`);
  const violations = await page.evaluate(() => window.__annotator.validation);
  check(violations.valid === true, `the take's locomotion string is valid: ${violations.message}`);

  // A screenshot of the main view.
  await page.keyboard.press('Space');
  await page.waitForFunction(() => Number(document.getElementById('frame').textContent) > 0);
  await page.keyboard.press('Space');
  const shot = path.join(out, 'annotator.png');
  await page.screenshot({ path: shot });
  check(fs.statSync(shot).size > 10000, `screenshot saved: ${shot}`);
});
