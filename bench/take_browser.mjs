#!/usr/bin/env node
// Takes at scale through the annotator (issue 15, point 5): on a database of --takes synthetic
// takes (made by mogra_bench_takes --make-db unless --db names one), the size and time of
// GET /api/takes (every take, the old listing), of /api/takes/browse (one page with the counts and
// groups) and its variants, of /api/takes/next; then the page in Debian's headless Chromium: load
// to the first take drawn, and a jump to the middle of the list until its rows are drawn.
// Medians of --reps; the load average beside them (2 shared cores: noisy).
//
//   node bench/take_browser.mjs [--takes 10000] [--reps 7] [--db DB] [--bin build/release/bin]
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const here = path.dirname(new URL(import.meta.url).pathname);
const source = path.resolve(here, '..');
const args = process.argv.slice(2);
const opt = (name, fallback) => { const i = args.indexOf(`--${name}`); return i >= 0 ? args[i + 1] : fallback; };
const takes = Number(opt('takes', '10000'));
const reps = Number(opt('reps', '7'));
const bin = opt('bin', path.join(source, 'build/release/bin'));
const loadavg = () => os.loadavg().map((v) => v.toFixed(2)).join(' ');
const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
const { chromium } = await import(path.join(source, 'tools/node_modules/playwright-core/index.mjs'));

let db = opt('db', '');
let work = null;
if (!db) {
  work = fs.mkdtempSync(path.join(os.tmpdir(), 'mogra-bench-browser-'));
  db = path.join(work, 'takes.mogra');
  console.log(execFileSync(path.join(bin, 'mogra_bench_takes'), ['--make-db', db, '--takes', String(takes)], { encoding: 'utf8' }).trim());
}
const server = spawn(path.join(bin, 'mogra'), ['--db', db, 'annotate', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
const url = await new Promise((resolve, reject) => {
  let text = '';
  server.stdout.on('data', (d) => { text += d; const m = text.match(/on (http:\/\/\S+)/); if (m) resolve(m[1]); });
  server.on('exit', (code) => reject(new Error(`server exited ${code}: ${text}`)));
});

try {
  console.log(`\nHTTP on ${db} (${reps} reps, median; load ${loadavg()})`);
  console.log(`  ${'request'.padEnd(58)} ${'bytes'.padStart(9)} ${'gzip'.padStart(8)} ${'ms'.padStart(7)}`);
  const requests = [
    ['/api/takes', 'every take (the old listing)'],
    ['/api/takes/browse?sort=session&limit=100', 'first page + counts + groups'],
    ['/api/takes/browse?sort=session&limit=100&offset=5000', 'page at 5,000'],
    ['/api/takes/browse?sort=session&limit=100&q=take_0123', 'search'],
    ['/api/takes/browse?sort=session&limit=100&status=invalid', 'status invalid'],
    ['/api/takes/browse?sort=session&limit=100&session=session-07&performer=performer-B', 'one group'],
    ['/api/takes/browse?sort=session&limit=100&around=take:7777', 'the page around take:7777'],
    ['/api/takes/next?sort=session&from=take:5000&direction=1', 'next take to label (U)'],
  ];
  for (const [p, what] of requests) {
    const ms = [];
    let bytes = 0, gzip = 0;
    for (let r = 0; r < (p === '/api/takes' ? Math.min(reps, 3) : reps); ++r) {
      const t0 = performance.now();
      const res = await fetch(new URL(p, url));
      bytes = (await res.arrayBuffer()).byteLength;
      ms.push(performance.now() - t0);
    }
    const zipped = await fetch(new URL(p, url), { headers: { 'Accept-Encoding': 'gzip' } });
    gzip = Number(zipped.headers.get('content-length') || 0);
    await zipped.arrayBuffer();
    console.log(`  ${`${what}: ${p.replace(/\?.*/, '')}`.padEnd(58)} ${String(bytes).padStart(9)} ${String(gzip || '-').padStart(8)} ${median(ms).toFixed(1).padStart(7)}`);
  }

  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'] });
  const loads = [], jumps = [], listing = [];
  for (let r = 0; r < Math.min(reps, 5); ++r) {
    const page = await browser.newPage({ viewport: { width: 1400, height: 850 } });
    const t0 = performance.now();
    await page.goto(url);
    await page.waitForSelector('body[data-ready="1"]', { timeout: 120000 });
    loads.push(performance.now() - t0);
    listing.push(await page.evaluate(() => performance.getEntriesByType('resource').filter((e) => e.name.includes('/api/takes/browse')).map((e) => e.duration)[0]));
    const t1 = performance.now();
    await page.evaluate(() => { const l = document.getElementById('take-list'); l.scrollTop = l.scrollHeight / 2; });
    await page.waitForFunction(() => [...document.querySelectorAll('#take-list-rows .take-row')].filter((e) => e.dataset.take).length > 10 &&
      !document.querySelector('#take-list-rows .take-row.loading'), null, { polling: 'raf', timeout: 60000 });
    jumps.push(performance.now() - t1);
    await page.close();
  }
  await browser.close();
  console.log(`\npage in headless Chromium (${loads.length} loads, median; load ${loadavg()})`);
  console.log(`  load to the first take drawn (body[data-ready])  ${median(loads).toFixed(0)} ms`);
  console.log(`  its /api/takes/browse request                     ${median(listing).toFixed(0)} ms`);
  console.log(`  jump to the middle of the list, rows drawn         ${median(jumps).toFixed(0)} ms`);
} finally {
  server.kill('SIGTERM');
  await new Promise((resolve) => server.on('exit', resolve));
  if (work) fs.rmSync(work, { recursive: true, force: true });
}
