// End-to-end tests of `mogra annotate` in real headless Chromium (Debian's /usr/bin/chromium,
// driven by playwright-core), on a database built from two Bandai Namco takes of the corpus.
//   node annotator.e2e.mjs   env: MOGRA_BIN, MOGRA_SAMPLES, E2E_OUT (artefacts), NODE_TOOLS
// Exit 77 (CTest: skipped) when the corpus, Chromium or playwright-core is missing.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const SKIP = 77;
const samples = process.env.MOGRA_SAMPLES || '';
const mogra = process.env.MOGRA_BIN;
const out = process.env.E2E_OUT || fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-e2e-out-'));
const tools = process.env.NODE_TOOLS;
const chromiumPath = '/usr/bin/chromium';
const takes = ['dataset-1_walk_normal_001.bvh', 'dataset-1_walk-left_tired_001.bvh'].map((f) => path.join(samples, 'bandai1', f));

function skip(why) { console.log(`SKIP: ${why}`); process.exit(SKIP); }
if (!samples || !takes.every((f) => fs.existsSync(f))) skip(`corpus takes missing under MOGRA_SAMPLES='${samples}'`);
if (!fs.existsSync(chromiumPath)) skip(`${chromiumPath} missing (scripts/install-deps.sh --test installs it)`);
let chromium;
try {
  ({ chromium } = await import(path.join(tools, 'node_modules/playwright-core/index.mjs')));
} catch (err) {
  skip(`playwright-core missing in ${tools}/node_modules (scripts/install-node-tools.sh): ${err.message}`);
}

const failures = [];
function check(cond, what) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures.push(what);
}

// ---------- database and server ----------
fs.mkdirSync(out, { recursive: true });
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-e2e-'));
const db = path.join(work, 'e2e.mogra');
const run = (...args) => execFileSync(mogra, ['--db', db, ...args], { encoding: 'utf8', env: { ...process.env, MOGRA_USER: 'e2e' } });
execFileSync(mogra, ['init', db]);
run('import', ...takes, '--session', 'e2e-session', '--performer', 'bandai');

const server = spawn(mogra, ['--db', db, '--who', 'browser', 'annotate', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  let text = '';
  const timer = setTimeout(() => reject(new Error(`server did not start: ${text}`)), 30000);
  server.stdout.on('data', (d) => {
    text += d;
    const m = text.match(/on (http:\/\/\S+)/);
    if (m) { clearTimeout(timer); resolve(m[1]); }
  });
  server.on('exit', (code) => reject(new Error(`server exited ${code}: ${text}`)));
});
console.log(`server at ${url}`);

const flags = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--no-first-run'];
async function browserContext() {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-chromium-'));  // a fresh user-data dir
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: chromiumPath, headless: true, args: flags, viewport: { width: 1400, height: 850 },
  });
  return { context, dir };
}
async function openPage(context) {
  const page = context.pages()[0] || await context.newPage();
  page.on('pageerror', (err) => failures.push(`page error: ${err.message}`));
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  return page;
}
const frameNow = (page) => page.evaluate(() => ({ frame: Number(document.getElementById('frame').textContent), t: performance.now() }));
const clipsOf = () => JSON.parse(run('query', '--take', 'take:1', '--json'));

const contexts = [];
let exitCode = 0;
try {
  const a = await browserContext();
  contexts.push(a);
  const page = await openPage(a.context);
  const info = await page.evaluate(() => ({ fps: window.__annotator.take.fps, frames: window.__annotator.take.frames,
    terminals: window.__annotator.info.terminals }));

  // 1. Play: the frame counter advances at the take's frame rate.
  await page.keyboard.press('Space');
  await page.waitForSelector('body[data-playing="1"]');
  const p0 = await frameNow(page);
  await page.waitForFunction((t0) => performance.now() - t0 > 2000, p0.t, { polling: 50 });
  const p1 = await frameNow(page);
  await page.keyboard.press('Space');
  await page.waitForSelector('body[data-playing="0"]');
  const rate = (p1.frame - p0.frame) / ((p1.t - p0.t) / 1000);
  check(Math.abs(rate - info.fps) / info.fps < 0.1, `playback at ${rate.toFixed(1)} frames/s, take at ${info.fps.toFixed(1)} fps`);

  // 2. Create a clip with the keyboard, label it, add an event, confirm it.
  const start = Number(await page.textContent('#frame'));
  await page.keyboard.press('BracketLeft');
  for (let i = 0; i < 3; ++i) await page.keyboard.press('Shift+ArrowRight');
  await page.waitForFunction((f) => Number(document.getElementById('frame').textContent) === f, start + 30);
  await page.keyboard.press('BracketRight');
  const symbol = 'walk';
  const index = info.terminals.indexOf(symbol);
  check(index >= 0, `'${symbol}' is a terminal of the grammar`);
  if (index < 9) {
    await page.keyboard.press(String(index + 1));
  } else {
    await page.keyboard.press('Slash');
    await page.keyboard.type(symbol);
    await page.keyboard.press('Enter');
  }
  await page.waitForSelector('body[data-clips="1"]');
  await page.fill('#event-kind', 'plant');
  await page.keyboard.press('Escape');
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press('e');
  await page.waitForSelector('body[data-events="1"]');
  await page.keyboard.press('Enter');
  await page.waitForFunction(() => window.__annotator.clips[0] && window.__annotator.clips[0].status === 'confirmed');
  const clips = clipsOf();
  check(clips.length === 1, `mogra query sees ${clips.length} clip(s) in take:1`);
  const clip = clips[0] || {};
  check(clip.first === start && clip.end === start + 31 && clip.symbol === symbol && clip.status === 'confirmed',
    `the clip is [${clip.first}, ${clip.end}) ${clip.symbol} ${clip.status}; expected [${start}, ${start + 31}) ${symbol} confirmed`);
  const shown = JSON.parse(run('clip', 'show', `clip:${clip.id}`, '--json'));
  check(shown.events.length === 1 && shown.events[0].frame === start + 30 && shown.events[0].kind === 'plant',
    `its event: ${JSON.stringify(shown.events)}`);

  // 3. Two browser contexts edit the same clip: the second gets the conflict, nothing is lost.
  const b = await browserContext();
  contexts.push(b);
  const page2 = await openPage(b.context);
  for (const p of [page, page2]) {
    await p.keyboard.press('Tab');
    await p.waitForFunction((id) => window.__annotator.selected === id, clip.id);
  }
  const other = info.terminals.find((t) => t !== symbol && t !== 'run') || 'run';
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
  run('clip', 'add', 'take:2', '10', '40', 'catch');
  const b2 = JSON.parse(run('query', '--take', 'take:2', '--json'))[0];
  await page.keyboard.press('Tab');
  await page.waitForFunction((id) => [...document.querySelectorAll('#rel-b option')].some((o) => Number(o.value) === id), b2.id);
  await page.selectOption('#rel-b', String(b2.id));
  await page.evaluate(() => document.activeElement.blur());
  await page.keyboard.press('r');
  await page.waitForFunction(() => /relation:\d+/.test(document.getElementById('rel-result').textContent));
  const relation = JSON.parse(run('clip', 'show', `clip:${clip.id}`, '--json')).relations;
  check(relation.length === 1 && relation[0].clip_b === b2.id && relation[0].kind === 'pass->catch',
    `relation across takes: ${await page.textContent('#rel-result')}`);

  // Proposals: segment the take from the CLI, accept the most confident proposal with A.
  run('segment', 'take:1', '--method', 'contacts');
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  await page.waitForFunction(() => window.__annotator.proposals.length > 0);
  const proposal = await page.evaluate(() => window.__annotator.proposals[0]);
  await page.keyboard.press('a');
  await page.waitForFunction((id) => window.__annotator.clips.some((c) => c.id === id && c.status === 'confirmed'), proposal.id);
  const accepted = JSON.parse(run('clip', 'show', `clip:${proposal.id}`, '--json'));
  check(accepted.status === 'confirmed' && accepted.symbol === proposal.symbol,
    `proposal clip:${proposal.id} ${proposal.symbol} accepted: ${accepted.status}`);

  // 4. A screenshot of the main view.
  await page.keyboard.press('Space');
  await page.waitForFunction(() => Number(document.getElementById('frame').textContent) > 0);
  await page.keyboard.press('Space');
  const shot = path.join(out, 'annotator.png');
  await page.screenshot({ path: shot });
  check(fs.statSync(shot).size > 10000, `screenshot saved: ${shot}`);
} catch (err) {
  console.log(`FAIL ${err.stack || err}`);
  failures.push(String(err));
} finally {
  for (const c of contexts) {
    await c.context.close().catch(() => {});
    fs.rmSync(c.dir, { recursive: true, force: true });
  }
  server.kill('SIGTERM');
  const code = await new Promise((resolve) => server.on('exit', (c) => resolve(c)));
  check(code === 0, `server stopped on SIGTERM with exit ${code}`);
  fs.rmSync(work, { recursive: true, force: true });
}
exitCode = failures.length ? 1 : 0;
console.log(failures.length ? `${failures.length} failure(s)` : 'all end-to-end checks passed');
process.exit(exitCode);
