// End-to-end tests of the tactics board (issue 14) in real headless Chromium (Debian's
// /usr/bin/chromium, driven by playwright-core), on the curated basketball library
// (scripts/build-library.sh over $MOGRA_SAMPLES):
//   1. mouse: Pass and Shoot drawn from an empty board, synthesised until plausible; every
//      player's joints move from frame to frame to the end of the scene; no console error;
//      scene.glb downloaded and passed through the Khronos validator; a path end dragged, a new
//      scene arrives and the page records its edit → first frame latency; a screenshot;
//   2. keyboard only: two attackers placed, a pass drawn, undo/redo, a run drawn and its end
//      moved with G and the arrows, Tab in a drawing tool going to a player's path end;
//   3. players picked with the mouse where they will be (the end of their run or dribble) by
//      the pass and shoot tools, shown there as ghosts while drawing.
//   node board.e2e.mjs   env: MOGRA_BIN, MOGRA_SAMPLES, E2E_OUT (artefacts), NODE_TOOLS (harness.mjs)
// Exit 77 (CTest: skipped) when the corpus, Chromium or playwright-core is missing.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { browserContext, check, finish, openPage, out, setUpLibrary, sourceDir as source, startServer } from './harness.mjs';

const env = await setUpLibrary();
const { url: base } = await startServer(env);
const boardUrl = `${base}board.html`;

async function openBoard() {
  const context = await browserContext(env, { viewport: { width: 1500, height: 880 }, acceptDownloads: true });
  const errors = [];
  const page = await openPage(context, boardUrl, errors);
  await page.waitForSelector('body[data-library="ready"]', { timeout: 120000 });
  return { page, errors };
}
// A mouse click on the court at diagram point p (metres).
async function clickAt(page, p) {
  const s = await page.evaluate((q) => window.__board.editor.toScreen(q), p);
  await page.mouse.click(s.x, s.y);
}
const diagramOf = (page) => page.evaluate(() => JSON.parse(JSON.stringify(window.__board.editor.diagram)));
const near = (a, b, tolerance = 0.06) => Math.abs(a[0] - b[0]) <= tolerance && Math.abs(a[1] - b[1]) <= tolerance;
async function waitShownRun(page, after, timeout = 60000) {
  await page.waitForFunction((n) => Number(document.body.dataset.shownRun || 0) > n, after, { timeout, polling: 50 });
  return page.evaluate(() => Number(document.body.dataset.shownRun));
}

await finish(env, async () => {
  // ======== 1. the mouse ========
  const { page, errors } = await openBoard();
  const example = JSON.parse(fs.readFileSync(path.join(source, 'examples/diagrams/pass_and_shoot.json'), 'utf8'));
  const tool = (name) => page.click(`#tools button[data-tool="${name}"]`);
  await tool('offense');
  await clickAt(page, [0, 7.5]);
  await clickAt(page, [4.5, 4.0]);
  await tool('defense');
  await clickAt(page, [0, 6.6]);   // marks the nearest free attacker: A1
  await clickAt(page, [3.9, 3.3]); // A2
  await tool('run');
  for (const p of [[4.5, 4.0], [3.6, 4.6], [2.6, 5.0], [2.6, 5.0]]) await clickAt(page, p);
  await tool('move');
  for (const p of [[3.9, 3.3], [2.2, 4.2], [2.2, 4.2]]) await clickAt(page, p);
  await page.click('#ins-step-down');  // D2 moves in step 1 too, with A2
  await tool('pass');
  await clickAt(page, [0, 7.5]);
  await clickAt(page, [4.5, 4.0]);
  await tool('shoot');
  await clickAt(page, [4.5, 4.0]);
  await page.selectOption('#ins-block', 'D2');
  const drawn = await diagramOf(page);
  check(drawn.players.length === 4 && example.players.every((p, i) => drawn.players[i] && drawn.players[i].id === p.id
    && drawn.players[i].team === p.team && near(drawn.players[i].start, p.start) && (drawn.players[i].marks || null) === (p.marks || null)),
  `players drawn: ${drawn.players.map((p) => `${p.id} ${p.start} ${p.marks || ''}`).join('; ')}`);
  const sameElement = (a, b) => a && a.type === b.type && a.step === b.step && (a.player || a.from) === (b.player || b.from)
    && (a.to || null) === (b.to || null) && (a.style || null) === (b.style || null) && (a.blocked_by || null) === (b.blocked_by || null)
    && (a.path || []).length === (b.path || []).length && (b.path || []).every((q, k) => near(a.path[k], q));
  check(drawn.elements.length === 4 && example.elements.every((e, i) => sameElement(drawn.elements[i], e)),
    `elements drawn as the shipped Pass and Shoot: ${JSON.stringify(drawn.elements)}`);
  await page.waitForFunction(() => document.body.dataset.feasible === '1');
  check((await page.textContent('#check')).trim() === 'feasible', 'the live check says feasible');

  await page.click('#synth-button');
  const first = await waitShownRun(page, 0, 90000);
  const result = await page.evaluate(() => window.__board.result);
  check(result.plausible === true, `run ${first} is plausible (−log P ${result.neg_log_p.toFixed(1)}, ${result.iterations} iterations)`);
  const progress = await page.textContent('#progress');
  check(/iteration \d+/.test(progress) && /−log P/.test(progress) && /plausible/.test(progress), `progress shown: ${progress}`);
  const actionLinks = await page.$$eval('#actions a.act', (as) => as.map((a) => a.getAttribute('href')));
  check(actionLinks.length >= 8 && actionLinks.every((h) => /^\/\?take=\d+&frame=\d+&clip=\d+/.test(h)),
    `${actionLinks.length} actions linked to their takes in the annotator (${actionLinks[0]})`);

  // Every player's joints move from each frame to the next, to the end of its action string (the
  // scene lasts as long as the longest; a player whose string ends earlier holds its last pose,
  // as in `mogra synth`'s scene.glb), and never jump (the end once wrapped round to frame 0).
  const motion = await page.evaluate(() => {
    const v = window.__board.view;
    const dt = window.__board.result.frame_time;
    const times = [];
    for (let f = 0; f * dt < v.duration - 1e-6; ++f) times.push(f * dt);
    times.push(v.duration);
    const samples = v.samplePlayers(times);
    const ids = v.players.map((p) => p.id);
    const ends = ids.map((id) => window.__board.result.players.find((q) => q.id === id).actions.reduce((n, a) => n + a.frames, 0));
    const still = ids.map(() => []);
    const jumps = ids.map(() => []);
    for (let f = 1; f < samples.length; ++f) {
      samples[f].forEach((joints, p) => {
        let moved = 0;
        for (let k = 0; k < joints.length; ++k) moved = Math.max(moved, Math.abs(joints[k] - samples[f - 1][p][k]));
        if (moved < 1e-4 && f < ends[p]) still[p].push(f);
        if (moved > 1.0) jumps[p].push(f);
      });
    }
    return { ids, ends, frames: samples.length, joints: samples[0].map((j) => j.length / 3), still, jumps };
  });
  check(motion.ids.length === 4 && motion.joints.every((n) => n > 20), `4 skinned players (${motion.ids.join(', ')}) of ${motion.joints.join('/')} joints over ${motion.frames} frames`);
  motion.ids.forEach((id, p) => check(motion.still[p].length === 0,
    `${id}'s joints change from every frame to the next to the end of its ${motion.ends[p]} frames (still at ${motion.still[p].length}${motion.still[p].length ? `, first ${motion.still[p][0]}` : ''})`));
  check(Math.max(...motion.ends) === motion.frames, `the scene's ${motion.frames} frames are its longest action string's (${motion.ends.join('/')})`);
  motion.ids.forEach((id, p) => check(motion.jumps[p].length === 0,
    `${id}'s joints never jump 1 m between frames${motion.jumps[p].length ? ` (at frames ${motion.jumps[p].join(', ')} of ${motion.frames - 1})` : ''}`));

  // scene.glb as downloaded, through the Khronos validator.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#downloads a[data-file="scene.glb"]')]);
  const glb = path.join(out, 'board-scene.glb');
  await download.saveAs(glb);
  let validator = '';
  let valid = false;
  try { validator = execFileSync('node', [path.join(source, 'tools/validate_gltf.mjs'), glb], { encoding: 'utf8' }); valid = true; }
  catch (err) { validator = `${err.stdout || ''}${err.stderr || ''}`; }
  check(valid, `the downloaded scene.glb passes the Khronos validator: ${validator.split('\n')[0]}`);

  // Drag A2's path end by 0.5 m: a new scene, restarted from the previous one, and its latency.
  const from = await page.evaluate(() => window.__board.editor.toScreen([2.6, 5.0]));
  const to = await page.evaluate(() => window.__board.editor.toScreen([2.9, 5.4]));
  await tool('select');
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  await page.mouse.move((from.x + to.x) / 2, (from.y + to.y) / 2, { steps: 3 });
  await page.mouse.move(to.x, to.y, { steps: 3 });
  await page.mouse.up();
  const moved = (await diagramOf(page)).elements[0].path[1];
  check(near(moved, [2.9, 5.4]), `path end dragged to ${moved}`);
  const second = await waitShownRun(page, first, 60000);
  const latency = await page.evaluate((run) => window.__board.latencies.find((l) => l.run === run), second);
  check(latency && latency.from_previous && latency.edit_to_frame_ms > 0,
    `run ${second} arrived from the previous scene: edit → first frame ${latency && latency.edit_to_frame_ms.toFixed(0)} ms (server ${latency && latency.server_ms.toFixed(0)} ms, sampler ${latency && latency.sampler_ms.toFixed(0)} ms, fetch ${latency && latency.fetch_ms.toFixed(0)} ms, load ${latency && latency.load_ms.toFixed(0)} ms)`);
  check(/edit → first frame \d+ ms/.test(await page.textContent('#latency')), 'the page shows the latency');
  await page.waitForTimeout(600);
  const shot = path.join(out, 'board.png');
  await page.screenshot({ path: shot });
  check(fs.statSync(shot).size > 20000, `screenshot saved: ${shot}`);
  // Top-down: every player's label inside the view, at the start, the middle and the end.
  await page.click('button[data-camera="top"]');
  for (const at of [0, 0.5, 1]) {
    const boxes = await page.evaluate((f) => { const v = window.__board.view; v.seek(f * v.duration); return v.labelBoxes(); }, at);
    const cut = boxes.filter((b) => !(b.x0 >= -1 && b.x1 <= 1 && b.y0 >= -1 && b.y1 <= 1));
    check(boxes.length === 4 && cut.length === 0,
      `top-down at ${at * 100}% of the scene: ${boxes.length} labels inside the view${cut.length ? `, cut: ${JSON.stringify(cut)}` : ''}`);
  }
  // The top-down view panned until A1's head is at the top edge: its label, which a view from
  // above shows further out than the head, is pulled back inside.
  const edge = await page.evaluate(() => {
    const v = window.__board.view;
    v.seek(0);
    const a1 = () => v.labelBoxes().find((b) => b.id === 'A1');
    for (let k = 0; k < 400 && a1().head[1] < 0.96; ++k) {
      v.camera.position.z += 0.05; v.controls.target.z += 0.05;
      v.camera.updateMatrixWorld();
    }
    return v.labelBoxes();
  });
  const edgeA1 = edge.find((b) => b.id === 'A1');
  const edgeCut = edge.filter((b) => Math.abs(b.head[0]) <= 1 && Math.abs(b.head[1]) <= 1
    && !(b.x0 >= -1 && b.x1 <= 1 && b.y0 >= -1 && b.y1 <= 1));
  check(edgeA1.head[1] >= 0.96 && edgeCut.length === 0,
    `top-down, A1's head at the top edge (y ${edgeA1.head[1].toFixed(2)}): every label of a player in view inside it (A1's top ${edgeA1.y1.toFixed(2)})${edgeCut.length ? `, cut: ${JSON.stringify(edgeCut)}` : ''}`);
  await page.waitForTimeout(300);
  await page.screenshot({ path: path.join(out, 'board-top.png') });
  await page.click('button[data-camera="broadcast"]');
  check(errors.length === 0, `no console errors${errors.length ? `: ${errors.join(' | ')}` : ''}`);

  // ======== 2. the keyboard only ========
  const kb = await openBoard();
  const keys = async (...list) => { for (const k of list) await kb.page.keyboard.press(k); };
  await keys('a', 'Shift+ArrowDown', 'Shift+ArrowDown', 'ArrowDown', 'ArrowDown', 'Enter');  // A1 at (0, 6.5)
  await keys('Shift+ArrowRight', 'Shift+ArrowRight', 'Shift+ArrowRight', 'Shift+ArrowRight', 'Shift+ArrowUp', 'Shift+ArrowUp', 'Enter');  // A2 at (4, 4.5)
  await keys('p', 'Tab', 'Enter', 'Tab', 'Enter');  // pass: A1, then A2
  let d = await diagramOf(kb.page);
  check(d.players.length === 2 && near(d.players[0].start, [0, 6.5], 0.001) && near(d.players[1].start, [4, 4.5], 0.001),
    `keyboard: players at ${d.players.map((p) => `${p.id} (${p.start})`).join(', ')}`);
  check(d.elements.length === 1 && d.elements[0].type === 'pass' && d.elements[0].from === 'A1' && d.elements[0].to === 'A2',
    `keyboard: a pass drawn: ${JSON.stringify(d.elements)}`);
  await kb.page.waitForFunction(() => document.body.dataset.feasible === '1');
  const roles = await kb.page.textContent('#roles');
  check(/A1\s*hold pass/.test(roles) && /A2\s*catch/.test(roles), `keyboard: the check derives the roles: ${roles}`);
  await keys('Control+z');
  check((await diagramOf(kb.page)).elements.length === 0, 'keyboard: Ctrl+Z undoes the pass');
  await keys('Control+y');
  check((await diagramOf(kb.page)).elements.length === 1, 'keyboard: Ctrl+Y redoes it');
  // A2 runs after the catch, then its path end moves with G and the arrows.
  await keys('r', 'Tab', 'Tab', 'Enter', 'Shift+ArrowLeft', 'Shift+ArrowLeft', 'Enter', 'Enter');
  d = await diagramOf(kb.page);
  const run = d.elements[1];
  check(run && run.type === 'move' && run.style === 'run' && run.player === 'A2' && run.step === 2 && near(run.path[0], [2, 4.5], 0.001),
    `keyboard: a run drawn: ${JSON.stringify(run)}`);
  await keys('v', 'e', 'e', 'g', 'ArrowUp', 'ArrowUp', 'Enter');
  d = await diagramOf(kb.page);
  check(near(d.elements[1].path[0], [2, 4.0], 0.001), `keyboard: G moved the path end to ${d.elements[1].path[0]}`);
  // Drawing, Tab puts the cursor where the player will be: A2 at the end of its run.
  await keys('p', 'Tab', 'Tab');
  const cursor = await kb.page.evaluate(() => window.__board.editor.cursor);
  check(near(cursor, [2, 4.0], 0.001), `keyboard: Tab in the pass tool goes to A2's run end ${cursor}`);
  await keys('Escape', 'Escape');
  check(kb.errors.length === 0, `keyboard: no console errors${kb.errors.length ? `: ${kb.errors.join(' | ')}` : ''}`);
  await kb.page.screenshot({ path: path.join(out, 'board-keyboard.png') });

  // ======== 3. players picked where they will be: at the end of their move or dribble ========
  const kbTool = (name) => kb.page.click(`#tools button[data-tool="${name}"]`);
  await kbTool('pass');
  await clickAt(kb.page, [2, 4.0]);    // A2, at the end of its run (its circle is at (4, 4.5))
  await clickAt(kb.page, [0, 6.5]);    // back to A1
  await kbTool('dribble');
  for (const p of [[0, 6.5], [-2, 6], [-2, 6]]) await clickAt(kb.page, p);  // A1 dribbles away
  await kbTool('pass');
  await clickAt(kb.page, [-2, 6]);     // A1 at its dribble's end passes…
  await clickAt(kb.page, [2.1, 4.1]);  // …to A2 near its run's end
  await kbTool('shoot');
  await clickAt(kb.page, [2, 4.0]);    // A2 shoots from there
  d = await diagramOf(kb.page);
  const picked = d.elements.slice(2).map((e) => `${e.type} ${e.from || e.player}${e.to ? `→${e.to}` : ''}`).join(', ');
  check(picked === 'pass A2→A1, move A1, pass A1→A2, shoot A2', `path ends pick their players: ${picked}`);
  const ghosts = await kb.page.$$eval('#court .player.ghost', (gs) => gs.map((g) => g.dataset.id).sort().join(','));
  check(ghosts === 'A1,A2', `drawing shows where the moved players will be (${ghosts})`);
  await kbTool('select');
  check(await kb.page.$$eval('#court .player.ghost', (gs) => gs.length) === 0, 'Select shows no ghosts (the path ends are handles)');
  check(kb.errors.length === 0, `picking: no console errors${kb.errors.length ? `: ${kb.errors.join(' | ')}` : ''}`);
});
