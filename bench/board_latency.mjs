#!/usr/bin/env node
// The tactics board's edit → first frame latency as the page measures it (issue 14, point 6), in
// Debian's headless Chromium: for each of the seven shipped diagrams, the play is opened (a run
// from scratch), then --edits path ends are dragged with the mouse by a random distance of up to
// 1 m (seeded), each edit waiting for its scene; the page records, per run, the time from the
// edit (pointer up) to the first frame of the new scene drawn, and the server's and sampler's
// share. Prints medians and p90; the load average beside them (2 shared cores: noisy).
//
//   node bench/board_latency.mjs --db basketball.mogra [--mogra build/release/bin/mogra] [--edits 8]
//   node bench/board_latency.mjs --url http://127.0.0.1:18414/ [--edits 8]
import { spawn } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

const here = path.dirname(new URL(import.meta.url).pathname);
const source = path.resolve(here, '..');
const args = process.argv.slice(2);
const opt = (name, fallback) => { const i = args.indexOf(`--${name}`); return i >= 0 ? args[i + 1] : fallback; };
const edits = Number(opt('edits', '8'));
const mogra = opt('mogra', path.join(source, 'build/release/bin/mogra'));
const db = opt('db', '');
let url = opt('url', '');
const out = opt('json', '');
const { chromium } = await import(path.join(source, 'tools/node_modules/playwright-core/index.mjs'));
const loadavg = () => os.loadavg().map((v) => v.toFixed(2)).join(' ');

let server = null;
if (!url) {
  if (!db) { console.error('usage: board_latency.mjs --db DB | --url URL [--edits N]'); process.exit(2); }
  server = spawn(mogra, ['--db', db, 'annotate', '--port', '0'], { stdio: ['ignore', 'pipe', 'inherit'] });
  url = await new Promise((resolve, reject) => {
    let text = '';
    server.stdout.on('data', (d) => { text += d; const m = text.match(/on (http:\/\/\S+)/); if (m) resolve(m[1]); });
    server.on('exit', (code) => reject(new Error(`server exited ${code}: ${text}`)));
  });
}
let seed = 14;
const random = () => { seed = (seed * 1103515245 + 12345) % 2147483648; return seed / 2147483648; };

const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true,
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'] });
const page = await browser.newPage({ viewport: { width: 1500, height: 880 } });
await page.goto(`${url}board.html`);
await page.waitForSelector('body[data-ready="1"]');
await page.waitForSelector('body[data-library="ready"]', { timeout: 120000 });
console.log(`board_latency: ${edits} path-end drag(s) of up to 1 m per diagram, ${url}, load ${loadavg()}`);
const shown = () => page.evaluate(() => Number(document.body.dataset.shownRun || 0));
const waitRun = (after) => page.waitForFunction((n) => Number(document.body.dataset.shownRun || 0) > n, after, { timeout: 60000, polling: 20 });
const records = [];
for (const file of ['pass_and_shoot', 'screen', 'backdoor', 'give_and_go', 'double_team', 'passing_drills', 'weave_pass']) {
  const before = await shown();
  await page.selectOption('#load-menu', `example:${file}`);
  await waitRun(before);
  for (let e = 0; e < edits; ++e) {
    const diagram = await page.evaluate(() => window.__board.editor.diagram);
    const ends = [];
    diagram.elements.forEach((el, i) => { if (el.path && el.path.length) ends.push([i, el.path.length - 1, el.path[el.path.length - 1]]); });
    const [i, k, at] = ends[Math.floor(random() * ends.length)];
    const angle = random() * 2 * Math.PI, length = 0.1 + random() * 0.9;
    const to = [at[0] + length * Math.cos(angle), at[1] + length * Math.sin(angle)];
    const a = await page.evaluate((p) => window.__board.editor.toScreen(p), at);
    const b = await page.evaluate((p) => window.__board.editor.toScreen(p), to);
    const run = await shown();
    await page.mouse.move(a.x, a.y);
    await page.mouse.down();
    await page.mouse.move((a.x + b.x) / 2, (a.y + b.y) / 2);
    await page.mouse.move(b.x, b.y);
    await page.mouse.up();
    await waitRun(run);
    const shownNow = await shown();
    const record = await page.evaluate((n) => window.__board.latencies.find((l) => l.run === n), shownNow);
    if (record) records.push({ diagram: file, element: i + 1, point: k + 1, moved_m: length, ...record });
  }
}
await browser.close();
if (server) server.kill('SIGTERM');

const summary = (key) => {
  const v = records.map((r) => r[key]).sort((x, y) => x - y);
  const q = (p) => v[Math.min(v.length - 1, Math.ceil(p * v.length) - 1)];
  const median = v.length % 2 ? v[(v.length - 1) / 2] : (v[v.length / 2 - 1] + v[v.length / 2]) / 2;
  return { median, p90: q(0.9), max: v[v.length - 1] };
};
for (const [key, label] of [['edit_to_frame_ms', 'edit -> first frame'], ['server_ms', 'server (submit -> scene.glb)'],
  ['sampler_ms', 'sampler'], ['fetch_ms', 'scene.glb fetch'], ['load_ms', 'glTF parse + first frame']]) {
  const s = summary(key);
  console.log(`${label.padEnd(30)} median ${s.median.toFixed(1)} ms, p90 ${s.p90.toFixed(1)} ms, max ${s.max.toFixed(1)} ms`);
}
console.log(`${records.length} edits (${records.filter((r) => r.plausible).length} plausible), load after ${loadavg()}`);
if (out) fs.writeFileSync(out, JSON.stringify({ load_after: loadavg(), records }, null, 2));
