// Browser tests of `wheelrail explore`: the built binary serves the page, Debian's chromium
// (driven by playwright-core, no browser download) loads it, and every test fails on a
// page error or a console error. Tests wait on window.__explorer, never on sleeps.
//
// Run: node --test tests/explorer/ (scripts/explorer_tests.sh installs what it needs).
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir, cpus } from 'node:os';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '../..');
const BIN = process.env.WHEELRAIL_BIN ?? path.join(ROOT, 'target/release/wheelrail');
const SHOTS = path.join(ROOT, 'target/explorer-shots');
const TIMEOUT = Number(process.env.EXPLORER_TIMEOUT_MS ?? 120_000);

let server, origin, tokenUrl, browser;

before(async () => {
  mkdirSync(SHOTS, { recursive: true });
  server = spawn(BIN, ['explore', '--port', '0', '--no-open'], { stdio: ['ignore', 'ignore', 'pipe'] });
  tokenUrl = await new Promise((resolve, reject) => {
    let err = '';
    server.stderr.on('data', (d) => {
      err += d;
      const m = err.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{64}/);
      if (m) resolve(m[0]);
    });
    server.on('exit', (code) => reject(new Error(`wheelrail explore exited (${code}): ${err}`)));
  });
  origin = new URL(tokenUrl).origin;
  browser = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    args: ['--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
      '--disable-component-update', '--disable-sync'],
  });
});

after(async () => {
  if (browser) await browser.close();
  if (server) server.kill('SIGTERM');
});

// A fresh page with the token exchanged; `allowed` lists console messages a test expects
// (the browser logs every 4xx answer as an error, and a test of a bad value causes one).
async function open(t, { hash = '', allowed = [] } = {}) {
  const context = await browser.newContext({ viewport: { width: 1500, height: 1050 } });
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('console', (m) => {
    if (m.type() !== 'error') return;
    if (allowed.some((a) => m.text().includes(a))) return;
    problems.push(`console error: ${m.text()}`);
  });
  t.after(async () => { await context.close(); });
  await page.goto(tokenUrl);
  assert.equal(new URL(page.url()).search, '', 'the token left the address bar');
  if (hash) {
    // A shared link opens in a fresh page: load it whole. (A goto that changes only the
    // fragment is a same-document navigation: the default view's first frame could satisfy
    // the wait below before the hash's frame arrives.)
    await page.goto(`${origin}/#${hash}`);
    await page.reload();
  }
  await page.waitForFunction(() => window.__explorer.ready && window.__explorer.shown >= 1, null, { timeout: TIMEOUT });
  page.problems = problems;
  return page;
}

const state = (page) => page.evaluate(() => JSON.parse(JSON.stringify(window.__explorer)));
const shot = (page, name) => page.screenshot({ path: path.join(SHOTS, `${name}.png`), fullPage: true });
const noProblems = (page) => assert.deepEqual(page.problems, []);

// Types a value into a parameter's numeric box, as a user does.
async function setBox(page, name, value) {
  await page.fill(`#box-${name}`, String(value));
  await page.dispatchEvent(`#box-${name}`, 'change');
}

// Waits until the view shows the latest request's frame: a state read before an edit must not
// have a frame of an earlier edit still in flight, or `nextFrame` would return that frame.
async function settled(page) {
  await page.waitForFunction(() => !window.__explorer.busy && window.__explorer.shown === window.__explorer.gen, null, { timeout: TIMEOUT });
  return state(page);
}

async function nextFrame(page, after) {
  await page.waitForFunction((g) => window.__explorer.shown > g && !window.__explorer.busy, after, { timeout: TIMEOUT });
  return state(page);
}

function csv(file) {
  const [head, ...rows] = readFileSync(file, 'utf8').trim().split('\n');
  return { cols: head.split(','), rows: rows.map((r) => r.split(',').map(Number)) };
}

// Splits a command line printed by the page into words (it quotes only with '…').
function words(command) {
  return [...command.matchAll(/'((?:[^']|'\\'')*)'|(\S+)/g)].map((m) => (m[1] !== undefined ? m[1].replace(/'\\''/g, "'") : m[2]));
}

test('the four panels draw, and change when ω changes', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  const s0 = await state(page);
  for (const v of ['poincare', 'phase', 'time', 'spectrum']) assert.ok(s0.views[v].points > 0, `${v} has points`);
  assert.ok(s0.views.poincare.ink > 0 && s0.views.phase.ink > 0, 'the clouds put ink on the canvas');
  assert.ok(s0.views.spectrum.peaks.length > 0, 'the spectrum has labelled peaks');
  await page.waitForFunction(() => window.__explorer.orbit !== null, null, { timeout: TIMEOUT });
  await shot(page, '1-default');
  await setBox(page, 'omega', 1.1);
  const s1 = await nextFrame(page, s0.shown);
  assert.equal(s1.frame.params.omega, 1.1);
  for (const v of ['poincare', 'phase', 'time', 'spectrum']) assert.notEqual(s1.views[v].hash, s0.views[v].hash, `${v} changed`);
  await page.waitForFunction(() => window.__explorer.orbit !== null, null, { timeout: TIMEOUT });
  await shot(page, '2-omega-1.1');
  noProblems(page);
});

test('fast successive edits end with the last value, and the server stops the stale work', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t, { allowed: ['status of 409'] });
  // A record long enough that each run outlasts the 120 ms between edits.
  await page.fill('#record', '20000');
  await page.dispatchEvent('#record', 'change');
  const before = await state(page);
  const cfg0 = await page.evaluate(() => fetch('/api/config').then((r) => r.json()));
  const values = [1.101, 1.102, 1.103, 1.104, 1.105];
  await page.evaluate((vs) => new Promise((done) => {
    vs.forEach((v, i) => setTimeout(() => {
      const box = document.getElementById('box-omega');
      box.value = String(v);
      box.dispatchEvent(new Event('change'));
      if (i === vs.length - 1) done();
    }, 120 * i));
  }), values);
  await page.waitForFunction((v) => window.__explorer.frame.params.omega === v && !window.__explorer.busy
    && window.__explorer.shown === window.__explorer.gen, values.at(-1), { timeout: TIMEOUT });
  const s = await state(page);
  assert.equal(s.frame.params.omega, values.at(-1));
  assert.ok(s.requests - before.requests >= 2, 'several requests went out');
  const cfg1 = await page.evaluate(() => fetch('/api/config').then((r) => r.json()));
  assert.ok(cfg1.superseded > cfg0.superseded, `the server cancelled stale runs (${cfg0.superseded} → ${cfg1.superseded})`);
  noProblems(page);
});

test('a bad value shows the library\'s error beside its control, and the page stays usable', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t, { allowed: ['status of 422'] });
  const s0 = await state(page);
  await setBox(page, 'omega', '1e300');
  await page.waitForFunction(() => window.__explorer.lastError && window.__explorer.lastError.field === 'omega', null, { timeout: TIMEOUT });
  const text = await page.textContent('[data-error-for="omega"]');
  assert.match(text, /omega/);
  assert.match(text, /forcing period/);
  await shot(page, '3-error');
  await setBox(page, 'omega', 1.12);
  const s1 = await nextFrame(page, s0.shown);
  assert.equal(s1.frame.params.omega, 1.12);
  assert.equal(await page.textContent('[data-error-for="omega"]'), '');
  noProblems(page);
});

test('the Poincaré points equal the CLI\'s bit for bit, and the copied command reproduces the view', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  const s0 = await state(page);
  await setBox(page, 'omega', 1.13);
  await page.fill('#record', '40');
  await page.dispatchEvent('#record', 'change');
  await page.waitForFunction(() => window.__explorer.frame.record === 40 && window.__explorer.frame.params.omega === 1.13 && !window.__explorer.busy, null, { timeout: TIMEOUT });
  const s = await state(page);
  assert.ok(s.shown > s0.shown);
  const data = await page.evaluate((settings) => fetch('/api/run', { method: 'POST', headers: { 'Content-Type': 'application/json' },
    body: JSON.stringify({ gen: window.__explorer.gen, settings, format: 'json' }) }).then((r) => r.json()), s.settings);
  const out = mkdtempSync(path.join(tmpdir(), 'explorer-cli-'));
  t.after(() => rmSync(out, { recursive: true, force: true }));
  const argv = words(s.command);
  assert.equal(argv[0], 'wheelrail');
  assert.equal(s.command, 'wheelrail simulate --set omega=1.13 --record 40');
  execFileSync(BIN, [...argv.slice(1), '--out', out], { stdio: 'ignore' });
  const { cols, rows } = csv(path.join(out, 'section.csv'));
  const [ip, iv] = [cols.indexOf('phase'), cols.indexOf('v1')];
  assert.equal(data.data['poincare.x'].length, rows.length);
  assert.ok(rows.length > 10);
  rows.forEach((r, k) => {
    assert.ok(Object.is(r[ip], data.data['poincare.x'][k]), `phase ${k}`);
    assert.ok(Object.is(r[iv], data.data['poincare.y'][k]), `v1 ${k}`);
  });
  noProblems(page);
});

test('the URL hash restores a view', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  const s0 = await state(page);
  await setBox(page, 'zeta', 0.02);
  await setBox(page, 'omega', 1.08);
  await page.waitForFunction(() => window.__explorer.frame.params.omega === 1.08 && window.__explorer.frame.params.zeta === 0.02 && !window.__explorer.busy, null, { timeout: TIMEOUT });
  const s1 = await state(page);
  assert.ok(s1.shown > s0.shown);
  const hash = new URL(page.url()).hash.slice(1);
  assert.match(hash, /omega=1\.08/);
  const copy = await open(t, { hash });
  const s2 = await state(copy);
  assert.deepEqual(s2.frame.params, s1.frame.params);
  for (const v of ['poincare', 'phase', 'time', 'spectrum']) assert.equal(s2.views[v].hash, s1.views[v].hash, v);
  // Back goes to the view before.
  await page.goBack();
  await page.waitForFunction(() => window.__explorer.frame.params.omega !== 1.08 && !window.__explorer.busy, null, { timeout: TIMEOUT });
  noProblems(page);
  noProblems(copy);
});

async function runSweep(page, { from, to, points, dir = 'up', blocks = 8 }) {
  await page.fill('#transient', '200');
  await page.dispatchEvent('#transient', 'change');
  await page.fill('#record', '20');
  await page.dispatchEvent('#record', 'change');
  await page.fill('#sw-from', String(from));
  await page.fill('#sw-to', String(to));
  await page.fill('#sw-points', String(points));
  await page.fill('#sw-blocks', String(blocks));
  await page.selectOption('#sw-dir', dir);
  await page.click('#sw-start');
  await page.waitForFunction(() => window.__explorer.sweep.running, null, { timeout: TIMEOUT });
}

test('a sweep streams its progress to the total, and its points equal `wheelrail sweep`', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  // The event stream's request is held back 1.5 s: a page that posts its sweep before the
  // stream is open loses the first points and progress every time, not only under load.
  await page.route('**/api/events', async (route) => {
    await new Promise((r) => setTimeout(r, 1500));
    await route.continue();
  });
  await runSweep(page, { from: 1.0, to: 1.2, points: 21 });
  await page.waitForFunction(() => !window.__explorer.sweep.running && window.__explorer.sweep.finished !== null, null, { timeout: TIMEOUT });
  const s = await state(page);
  assert.equal(s.sweep.finished, 21);
  assert.equal(s.sweep.stopped, false);
  assert.deepEqual(s.sweep.progress, Array.from({ length: 21 }, (_, i) => i + 1), 'progress rises by one to the total');
  await shot(page, '4-sweep');
  const out = mkdtempSync(path.join(tmpdir(), 'explorer-sweep-'));
  t.after(() => rmSync(out, { recursive: true, force: true }));
  execFileSync(BIN, ['sweep', '--param', 'omega', '--from', '1.0', '--to', '1.2', '--points', '21', '--follow', 'up',
    '--blocks', '8', '--transient', '200', '--record', '20', '--out', out], { stdio: 'ignore' });
  const { cols, rows } = csv(path.join(out, 'sweep.csv'));
  const iv = cols.indexOf('v1');
  const byValue = new Map();
  for (const r of rows) { if (!byValue.has(r[0])) byValue.set(r[0], []); byValue.get(r[0]).push(r[iv]); }
  assert.equal(byValue.size, 21);
  for (const p of s.sweep.points) {
    const cli = byValue.get(p.value);
    assert.ok(cli, `the CLI has the value ${p.value}`);
    assert.equal(p.ys.length, cli.length, `point ${p.value}`);
    p.ys.forEach((y, k) => assert.ok(Object.is(y, cli[k]), `v1 ${k} at ${p.value}`));
  }
  noProblems(page);
});

test('Stop ends a sweep within one point per worker', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  await runSweep(page, { from: 1.0, to: 1.2, points: 400, blocks: 1 });
  await page.waitForFunction(() => window.__explorer.sweep.done >= 2, null, { timeout: TIMEOUT });
  await page.click('#sw-stop');
  const atStop = (await state(page)).sweep.done;
  await page.waitForFunction(() => !window.__explorer.sweep.running && window.__explorer.sweep.finished !== null, null, { timeout: TIMEOUT });
  const s = await state(page);
  assert.equal(s.sweep.stopped, true);
  assert.ok(s.sweep.finished < 400);
  // One continuation block: one point runs at a time, so at most one finishes after Stop.
  assert.ok(s.sweep.finished - atStop <= 1, `finished ${s.sweep.finished}, ${atStop} at Stop (${cpus().length} cores)`);
  noProblems(page);
});

test('a click on the strip loads the parameter of the pixel and that point\'s stored end state', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  await runSweep(page, { from: 1.05, to: 1.15, points: 11, dir: 'both' });
  await page.waitForFunction(() => !window.__explorer.sweep.running && window.__explorer.sweep.finished === 22, null, { timeout: TIMEOUT });
  const s0 = await settled(page);
  const { x0, x1, left, top, width } = s0.strip;
  // A pixel a little off the point at 1.08, on the ordinate of its first section point.
  const target = s0.sweep.points.find((p) => p.dir === 'up' && Math.abs(p.value - 1.08) < 1e-9 && p.ys.length);
  assert.ok(target, 'the sweep has a point at 1.08 with impacts');
  const px = Math.round(((target.value - x0) / (x1 - x0)) * width) + 2;
  const yPix = await page.evaluate((y) => window.__explorer.stripY(y), target.ys[0]);
  await page.mouse.click(left + px, top + yPix);
  const s1 = await nextFrame(page, s0.shown);
  // The inverse transform of the pixel, computed here from the strip's scale.
  const clicked = x0 + (px / width) * (x1 - x0);
  const grid = s0.sweep.points.map((p) => p.value);
  const nearest = grid.reduce((a, b) => (Math.abs(b - clicked) < Math.abs(a - clicked) ? b : a));
  assert.ok(Math.abs(s1.click.value - clicked) <= (x1 - x0) / width, 'the page inverted the pixel');
  assert.equal(s1.click.chosen, nearest);
  assert.equal(s1.frame.params.omega, nearest);
  const chosen = s0.sweep.points.find((p) => p.dir === s1.click.dir && p.index === s1.click.index);
  assert.deepEqual(s1.frame.initial, chosen.final_state, 'the run started from the stored end state');
  await page.waitForFunction((g) => window.__explorer.orbitGen === g, s1.shown, { timeout: TIMEOUT });
  await shot(page, '5-clicked');
  noProblems(page);
});

test('the view of docs/img/explorer.png: a continuation and a sweep up and down at the default periods, a click at ω = 1.15', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  await page.fill('#sw-from', '1.0');
  await page.fill('#sw-to', '1.3');
  await page.selectOption('#ct-end', 'from');
  await page.click('#ct-start');
  await page.waitForFunction(() => window.__explorer.cont.done !== null, null, { timeout: TIMEOUT });
  assert.ok((await state(page)).cont.done.bifurcations.length >= 1);
  await page.fill('#sw-points', '61');
  await page.selectOption('#sw-dir', 'both');
  await page.click('#sw-start');
  await page.waitForFunction(() => !window.__explorer.sweep.running && window.__explorer.sweep.finished === 122, null, { timeout: TIMEOUT });
  const s0 = await settled(page);
  const { x0, x1, left, top, width } = s0.strip;
  const target = s0.sweep.points.find((p) => p.dir === 'down' && Math.abs(p.value - 1.15) < 1e-9 && p.ys.length);
  assert.ok(target);
  const px = Math.round(((target.value - x0) / (x1 - x0)) * width);
  const py = await page.evaluate((y) => window.__explorer.stripY(y), target.ys[0]);
  await page.mouse.click(left + px, top + py);
  const s1 = await nextFrame(page, s0.shown);
  assert.equal(s1.frame.params.omega, target.value);
  await page.waitForFunction((g) => window.__explorer.orbitGen === g, s1.shown, { timeout: TIMEOUT });
  await shot(page, 'explorer-docs');
  noProblems(page);
});

// Continuations from the default run's 2/2 orbit at ω = 1.15 down to the strip's `from`:
// to 0.98 the branch passes period doublings, folds and Neimark-Sacker points (82 points,
// 9 located, measured with `wheelrail continue --param omega --from 1.15 --to 0.98`); to 0.9
// it runs for 241 points, long enough to be stopped.
const CONT = { from: 0.98, to: 1.2, end: 'from' };
const CONT_LONG = { from: 0.9, to: 1.2, end: 'from' };

// The rows of a CSV file as strings (bifurcations.csv has text columns).
function csvText(file) {
  const [head, ...rows] = readFileSync(file, 'utf8').trim().split('\n');
  return { cols: head.split(','), rows: rows.map((r) => r.split(',')) };
}

test('a continuation from the current orbit equals `wheelrail continue`, and Tab jumps between its located points', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  await page.fill('#sw-from', String(CONT.from));
  await page.fill('#sw-to', String(CONT.to));
  await page.selectOption('#ct-end', CONT.end);
  const s0 = await state(page);
  await page.click('#ct-start');
  await page.waitForFunction(() => window.__explorer.cont.done !== null, null, { timeout: TIMEOUT });
  const s = await state(page);
  assert.equal(s.cont.done.error, undefined, s.cont.done.error);
  assert.equal(s.cont.done.stopped, false);
  const main = s.cont.done.branches[0];
  assert.equal(main.name, 'main');
  assert.ok(main.points.length > 5, `${main.points.length} points`);
  // The streamed points are the branch's, and the progress never falls.
  assert.equal(s.cont.points.length, main.points.length);
  s.cont.progress.forEach((f, i) => assert.ok(i === 0 || f >= s.cont.progress[i - 1], `progress ${i}`));
  assert.equal(main.end.reason, 'bound');
  assert.equal(s.cont.progress.at(-1), 1, 'the progress reaches the end of the range');
  // The command the page states is the one that computes the same branch.
  const argv = words(s.cont.answer.command);
  assert.deepEqual(argv.slice(0, 2), ['wheelrail', 'continue']);
  assert.equal(s.cont.answer.from, s0.frame.params.omega, 'it starts at the current value');
  const out = mkdtempSync(path.join(tmpdir(), 'explorer-continue-'));
  t.after(() => rmSync(out, { recursive: true, force: true }));
  execFileSync(BIN, [...argv.slice(1), '--out', out], { stdio: 'ignore' });
  const branch = csvText(path.join(out, 'branch.csv'));
  const col = (name) => branch.cols.indexOf(name);
  const rows = branch.rows.filter((r) => r[0] === 'main');
  assert.equal(rows.length, main.points.length, 'as many points as the CLI');
  rows.forEach((r, k) => {
    const p = main.points[k];
    assert.ok(Object.is(Number(r[col('omega')]), p.param), `ω at point ${k}`);
    ['x1', 'v1', 'x2', 'v2'].forEach((c, i) => assert.ok(Object.is(Number(r[col(c)]), p.state[i]), `${c} at point ${k}`));
    assert.equal(Number(r[col('stable')]) === 1, p.stable, `stability at point ${k}`);
  });
  const bifs = csvText(path.join(out, 'bifurcations.csv'));
  assert.equal(bifs.rows.length, s.cont.done.bifurcations.length, 'as many located points as the CLI');
  assert.ok(bifs.rows.length >= 2, `the range holds located points (${bifs.rows.length})`);
  bifs.rows.forEach((r, k) => {
    const b = s.cont.done.bifurcations[k];
    assert.equal(r[1], b.kind, `kind of point ${k}`);
    assert.ok(Object.is(Number(r[2]), b.param), `parameter of point ${k}`);
  });
  await shot(page, '6-continued');
  // Tab on the strip moves the parameter to the next located point, Shift+Tab back; the
  // run starts from that point's located state.
  const sorted = s.cont.done.bifurcations.map((b) => b.param).sort((a, b) => a - b);
  await page.focus('#strip');
  const before = await settled(page);
  const w0 = before.params.omega;
  await page.keyboard.press('Tab');
  const w1 = (await state(page)).params.omega;
  assert.equal(w1, sorted.find((v) => v > w0) ?? sorted[0]);
  const located = s.cont.done.bifurcations.find((b) => b.param === w1);
  const jumped = await nextFrame(page, before.shown);
  assert.equal(jumped.frame.params.omega, w1);
  assert.deepEqual(jumped.frame.initial, located.state, 'the run started from the located state');
  await page.keyboard.press('Tab');
  const w2 = (await state(page)).params.omega;
  assert.equal(w2, sorted.find((v) => v > w1) ?? sorted[0]);
  await page.keyboard.press('Shift+Tab');
  assert.equal((await state(page)).params.omega, w1);
  noProblems(page);
});

test('Stop ends a continuation within one point', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  await page.fill('#sw-from', String(CONT_LONG.from));
  await page.fill('#sw-to', String(CONT_LONG.to));
  await page.selectOption('#ct-end', CONT_LONG.end);
  await page.click('#ct-start');
  await page.waitForFunction(() => window.__explorer.cont.points.length >= 2, null, { timeout: TIMEOUT });
  await page.click('#ct-stop');
  const atStop = (await state(page)).cont.points.length;
  await page.waitForFunction(() => window.__explorer.cont.done !== null, null, { timeout: TIMEOUT });
  const s = await state(page);
  assert.equal(s.cont.done.stopped, true);
  assert.equal(s.cont.done.branches[0].end.reason, 'stopped');
  assert.ok(s.cont.done.branches[0].points.length - atStop <= 1, `${s.cont.done.branches[0].points.length} points, ${atStop} at Stop`);
  noProblems(page);
});

test('dragging a rectangle on the strip sweeps its range again at the same number of points, with back and forward', { timeout: TIMEOUT }, async (t) => {
  const page = await open(t);
  await runSweep(page, { from: 1.0, to: 1.2, points: 11 });
  await page.waitForFunction(() => !window.__explorer.sweep.running && window.__explorer.sweep.finished === 11, null, { timeout: TIMEOUT });
  const s0 = await state(page);
  const { x0, x1, left, top, width, height } = s0.strip;
  const px = (v) => Math.round(((v - x0) / (x1 - x0)) * width);
  const [pa, pb] = [px(1.031), px(1.089)];
  await page.mouse.move(left + pa, top + 8);
  await page.mouse.down();
  await page.mouse.move(left + pb, top + height - 8, { steps: 6 });
  await page.mouse.up();
  await page.waitForFunction(() => window.__explorer.zoom.at === 1 && !window.__explorer.sweep.running && window.__explorer.sweep.finished === 11, null, { timeout: TIMEOUT });
  const s1 = await state(page);
  const perPixel = (x1 - x0) / width;
  const { from, to } = s1.sweep.request;
  assert.ok(Math.abs(from - (x0 + pa * perPixel)) <= perPixel, `from ${from} is the left edge's value`);
  assert.ok(Math.abs(to - (x0 + pb * perPixel)) <= perPixel, `to ${to} is the right edge's value`);
  assert.equal(s1.sweep.request.points, 11, 'the same number of points');
  const values = [...new Set(s1.sweep.points.map((p) => p.value))];
  assert.equal(values.length, 11);
  values.forEach((v) => assert.ok(v >= from && v <= to, `${v} in the zoomed range`));
  // Recomputed, not rescaled: the old grid had at most 2 values there, the new one has 11.
  const old = new Set(s0.sweep.points.map((p) => p.value));
  assert.ok(values.filter((v) => !old.has(v)).length >= 9, 'new grid values');
  assert.equal(s1.strip.x0, from); assert.equal(s1.strip.x1, to);
  await shot(page, '7-zoomed');
  await page.click('#strip-back');
  const s2 = await state(page);
  assert.equal(s2.zoom.at, 0);
  assert.deepEqual(s2.sweep.points.map((p) => p.value), s0.sweep.points.map((p) => p.value), 'back restores the first sweep');
  await page.waitForFunction((a) => window.__explorer.strip.x0 === a, x0, { timeout: TIMEOUT });
  await page.click('#strip-forward');
  const s3 = await state(page);
  assert.equal(s3.zoom.at, 1);
  assert.deepEqual(s3.sweep.points.map((p) => p.value), s1.sweep.points.map((p) => p.value), 'forward restores the zoomed sweep');
  noProblems(page);
});
