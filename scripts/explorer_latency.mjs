// Latency of the explorer (a benchmark, not a test): starts `wheelrail explore`, drives the
// page in Debian's chromium through playwright-core (installed by scripts/explorer_tests.sh
// in tests/explorer/node_modules) and prints, as JSON:
//  1. an ω edit to the four redrawn panels at the default settings (500 + 100 periods),
//     median and range over 15 edits: from the edit (before the 50 ms debounce) to the next
//     animation frame after the draw; with the server's compute time and the transfer;
//  2. a Poincaré frame of 10^6 points (stroboscopic section, 10^6 recorded periods): compute,
//     transfer and draw time;
//  3. a 200-point sweep (up, 8 blocks, default periods) streamed: time to the first point and
//     to the last;
//  4. a continuation of the default orbit from ω = 1.15 down to 0.98, streamed: the same.
// Usage: node scripts/explorer_latency.mjs [--skip-million]
import { spawn } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const { chromium } = await import(path.join(ROOT, 'tests/explorer/node_modules/playwright-core/index.mjs'));
const BIN = process.env.WHEELRAIL_BIN ?? path.join(ROOT, 'target/release/wheelrail');
const skipMillion = process.argv.includes('--skip-million');

const server = spawn(BIN, ['explore', '--port', '0', '--no-open'], { stdio: ['ignore', 'ignore', 'pipe'] });
const url = await new Promise((resolve, reject) => {
  let err = '';
  server.stderr.on('data', (d) => {
    err += d;
    const m = err.match(/http:\/\/127\.0\.0\.1:\d+\/\?token=[0-9a-f]{64}/);
    if (m) resolve(m[0]);
  });
  server.on('exit', (c) => reject(new Error(`explore exited ${c}: ${err}`)));
});
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
  args: ['--disable-gpu', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
const page = await (await browser.newContext({ viewport: { width: 1500, height: 1050 } })).newPage();
await page.goto(url);
await page.waitForFunction(() => window.__explorer.shown >= 1, null, { timeout: 120000 });

const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
const result = { date: new Date().toISOString(), machine: `${(await import('node:os')).cpus().length} cores` };

async function edit(name, value) {
  const before = await page.evaluate(() => window.__explorer.shown);
  await page.fill(`#box-${name}`, String(value));
  await page.dispatchEvent(`#box-${name}`, 'change');
  await page.waitForFunction((g) => window.__explorer.shown > g && !window.__explorer.busy, before, { timeout: 600000 });
  return page.evaluate(() => window.__explorer.timing);
}

// 1. ω edits at the default settings.
const edits = [];
for (let k = 0; k < 15; k++) edits.push(await edit('omega', +(1.10 + 0.003 * k).toFixed(3)));
const pick = (key) => edits.map((e) => e[key]);
result.omega_edit = {
  edits: edits.length,
  edit_to_draw_ms: { median: median(pick('edit_to_draw_ms')), min: Math.min(...pick('edit_to_draw_ms')), max: Math.max(...pick('edit_to_draw_ms')) },
  server_compute_ms: { median: median(pick('compute_ms')) },
  request_ms: { median: median(pick('request_ms')) },
  draw_ms: { median: median(pick('draw_ms')) },
  note: 'includes the 50 ms debounce',
};

// 2. A 10^6-point Poincaré frame.
if (!skipMillion) {
  await page.selectOption('#section', 'strobe');
  await page.waitForFunction(() => !window.__explorer.busy);
  await page.fill('#transient', '0');
  await page.dispatchEvent('#transient', 'change');
  await page.waitForFunction(() => !window.__explorer.busy);
  const before = await page.evaluate(() => window.__explorer.shown);
  await page.fill('#record', '1000000');
  await page.dispatchEvent('#record', 'change');
  // Ends with the frame, or with the server's error (past the 120 s per-request limit on a
  // loaded machine), which is then reported instead of waiting on.
  const t0m = Date.now();
  await page.waitForFunction((g) => (window.__explorer.shown > g && !window.__explorer.busy) || (window.__explorer.lastError && window.__explorer.lastError.gen > g),
    before, { timeout: 600000 });
  const t = await page.evaluate(() => window.__explorer.timing);
  const err = await page.evaluate(() => window.__explorer.lastError);
  result.million = err && err.gen > before ? { error: err.error, after_ms: Date.now() - t0m }
    : { points: t.points, bytes: t.bytes, server_compute_ms: t.compute_ms,
      transfer_ms: t.request_ms - t.compute_ms, draw_ms: t.draw_ms, edit_to_draw_ms: t.edit_to_draw_ms };
  await page.click('#reset');
  await page.waitForFunction(() => window.__explorer.frame.record === 100 && !window.__explorer.busy, null, { timeout: 600000 });
}

// 3. A 200-point streamed sweep.
await page.fill('#sw-from', '1.0');
await page.fill('#sw-to', '1.3');
await page.fill('#sw-points', '200');
const t0 = Date.now();
await page.click('#sw-start');
await page.waitForFunction(() => window.__explorer.sweep.points.length >= 1, null, { timeout: 600000 });
const first = Date.now() - t0;
await page.waitForFunction(() => !window.__explorer.sweep.running && window.__explorer.sweep.finished === 200, null, { timeout: 600000 });
result.sweep200 = { first_point_ms: first, all_points_ms: Date.now() - t0 };

// 4. A continuation of the default run's orbit (ω = 1.15) down to 0.98, streamed.
await page.fill('#box-omega', '1.15');
await page.dispatchEvent('#box-omega', 'change');
await page.waitForFunction(() => window.__explorer.frame.params.omega === 1.15 && !window.__explorer.busy, null, { timeout: 600000 });
await page.fill('#sw-from', '0.98');
await page.selectOption('#ct-end', 'from');
const c0 = Date.now();
await page.click('#ct-start');
await page.waitForFunction(() => window.__explorer.cont.points.length >= 1, null, { timeout: 600000 });
const cFirst = Date.now() - c0;
await page.waitForFunction(() => window.__explorer.cont.done !== null, null, { timeout: 600000 });
const cont = await page.evaluate(() => window.__explorer.cont.done);
result.continuation = { first_point_ms: cFirst, all_points_ms: Date.now() - c0,
  points: cont.branches.reduce((a, b) => a + b.points.length, 0), located: cont.bifurcations.length };

console.log(JSON.stringify(result, null, 2));
await browser.close();
server.kill('SIGTERM');
