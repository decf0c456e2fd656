// Shared set-up of the annotator's end-to-end tests: a database of Bandai Namco takes from
// $MOGRA_SAMPLES, a `mogra annotate` server on a free port, headless Chromium contexts (Debian's
// /usr/bin/chromium through playwright-core), checks that are counted, and a clean stop.
//   env: MOGRA_BIN, MOGRA_SAMPLES, E2E_OUT (artefacts), NODE_TOOLS
// Exit 77 (CTest: skipped) when the corpus, Chromium or playwright-core is missing.
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const SKIP = 77;
export const sourceDir = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
export const grammarPath = (name) => path.join(sourceDir, 'grammars', name);
const samples = process.env.MOGRA_SAMPLES || '';
const mogra = process.env.MOGRA_BIN;
export const out = process.env.E2E_OUT || fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-e2e-out-'));
const chromiumPath = '/usr/bin/chromium';

function skip(why) { console.log(`SKIP: ${why}`); process.exit(SKIP); }

export const failures = [];
export function check(cond, what) {
  console.log(`${cond ? 'ok  ' : 'FAIL'} ${what}`);
  if (!cond) failures.push(what);
  return cond;
}

// Chromium and playwright-core, or exit 77.
async function loadChromium() {
  if (!fs.existsSync(chromiumPath)) skip(`${chromiumPath} missing (scripts/install-deps.sh --test installs it)`);
  try {
    return (await import(path.join(process.env.NODE_TOOLS, 'node_modules/playwright-core/index.mjs'))).chromium;
  } catch (err) {
    return skip(`playwright-core missing in ${process.env.NODE_TOOLS}/node_modules (scripts/install-node-tools.sh): ${err.message}`);
  }
}

// A database of the named Bandai Namco files (one session), with `mogra` bound to it.
export async function setUp(files) {
  const takes = files.map((f) => path.join(samples, 'bandai1', f));
  if (!samples || !takes.every((f) => fs.existsSync(f))) skip(`corpus takes missing under MOGRA_SAMPLES='${samples}'`);
  const chromium = await loadChromium();
  fs.mkdirSync(out, { recursive: true });
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-e2e-'));
  const db = path.join(work, 'e2e.mogra');
  // `mogra` as another person (e2e) than the page's author (browser).
  const run = (...args) => execFileSync(mogra, ['--db', db, ...args], { encoding: 'utf8', env: { ...process.env, MOGRA_USER: 'e2e' } });
  execFileSync(mogra, ['init', db]);
  run('import', ...takes, '--session', 'e2e-session', '--performer', 'bandai');
  return { chromium, work, db, run, servers: [], contexts: [] };
}

// The curated basketball library (scripts/build-library.sh over $MOGRA_SAMPLES): the tactics
// board's tests synthesise from it.
export async function setUpLibrary() {
  if (!samples || !fs.existsSync(path.join(samples, 'README.md'))) skip(`no corpus under MOGRA_SAMPLES='${samples}'`);
  const chromium = await loadChromium();
  fs.mkdirSync(out, { recursive: true });
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-e2e-'));
  const db = path.join(work, 'basketball.mogra');
  execFileSync('bash', [path.join(sourceDir, 'scripts/build-library.sh'), db], {
    env: { ...process.env, MOGRA: mogra, MOGRA_SAMPLES: samples }, stdio: ['ignore', 'ignore', 'inherit'],
  });
  return { chromium, work, db, servers: [], contexts: [] };
}

// `mogra annotate` on the database; resolves with its URL once it listens.
export async function startServer(env, args = []) {
  const server = spawn(mogra, ['--db', env.db, '--who', 'browser', 'annotate', '--port', '0', ...args], { stdio: ['ignore', 'pipe', 'inherit'] });
  env.servers.push(server);
  let text = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`server did not start: ${text}`)), 30000);
    server.stdout.on('data', (d) => {
      text += d;
      const m = text.match(/on (http:\/\/\S+)/);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    });
    server.on('exit', (code) => reject(new Error(`server exited ${code}: ${text}`)));
  });
  server.startText = () => text;
  console.log(`server at ${url}`);
  return { server, url };
}

const flags = ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--no-first-run'];
export async function browserContext(env, options = {}) {
  const dir = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-chromium-'));  // a fresh user-data dir
  const context = await env.chromium.launchPersistentContext(dir, {
    executablePath: chromiumPath, headless: true, args: flags, viewport: { width: 1400, height: 850 }, ...options,
  });
  env.contexts.push({ context, dir });
  return context;
}

// Opens the page and waits until its take is loaded. `problems` collects page errors, failed
// requests (HTTP ≥ 400) and console errors.
export async function openPage(context, url, problems = []) {
  const page = context.pages()[0] || await context.newPage();
  page.on('pageerror', (err) => { problems.push(`page error: ${err.message}`); failures.push(`page error: ${err.message}`); });
  page.on('response', (res) => { if (res.status() >= 400 && !res.url().includes('/api/')) problems.push(`HTTP ${res.status()} ${res.url()}`); });
  page.on('console', (m) => { if (m.type() === 'error' && !/status of 4\d\d/.test(m.text())) problems.push(`console: ${m.text()}`); });
  await page.goto(url);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  return page;
}

// The server's JSON, read from node (not through the page).
export async function apiGet(url, p) {
  const res = await fetch(new URL(p, url));
  return res.json();
}

// The page's state, read in the browser.
export const state = (page, fn, arg) => page.evaluate(fn, arg);
export const annotator = (page) => page.evaluate(() => {
  const S = window.__annotator;
  return { selected: S.selected, view0: S.view0, view1: S.view1, frame: Math.floor(S.frame), clips: S.clips, events: S.events, proposals: S.proposals };
});
export async function waitFor(page, fn, arg, what, timeout = 10000) {
  try {
    await page.waitForFunction(fn, arg, { timeout, polling: 50 });
    return true;
  } catch {
    check(false, `timed out waiting for ${what}`);
    return false;
  }
}
// Until the page's edits in flight have answered and it has reloaded the take's annotations.
export const settled = (page) => page.waitForSelector('body:not([data-busy]), body[data-busy="0"]', { state: 'attached' });

// Seeks as the scrub bar does (its input event), then gives the keyboard back to the page.
export async function seekTo(page, frame) {
  await page.evaluate((f) => {
    const scrub = document.getElementById('scrub');
    scrub.value = String(f);
    scrub.dispatchEvent(new Event('input'));
    scrub.blur();
  }, frame);
  await page.waitForFunction((f) => Number(document.getElementById('frame').textContent) === f, frame);
}

export async function finish(env, body) {
  try {
    await body();
  } catch (err) {
    console.log(`FAIL ${err.stack || err}`);
    failures.push(String(err));
  } finally {
    for (const c of env.contexts) {
      await c.context.close().catch(() => {});
      fs.rmSync(c.dir, { recursive: true, force: true });
    }
    for (const server of env.servers) {
      if (server.exitCode !== null) continue;
      server.kill('SIGTERM');
      const code = await new Promise((resolve) => server.on('exit', (c) => resolve(c)));
      check(code === 0, `server stopped on SIGTERM with exit ${code}`);
    }
    fs.rmSync(env.work, { recursive: true, force: true });
  }
  console.log(failures.length ? `${failures.length} failure(s)` : 'all end-to-end checks passed');
  process.exit(failures.length ? 1 : 0);
}

// A database made by a command of the test's (no corpus): Chromium and playwright-core, or exit 77.
export async function setUpGenerated(name) {
  const chromium = await loadChromium();
  fs.mkdirSync(out, { recursive: true });
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-e2e-'));
  return { chromium, work, db: path.join(work, name), servers: [], contexts: [] };
}
