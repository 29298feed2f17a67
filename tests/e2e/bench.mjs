// Times the explorer in headless Chromium (a script, not a test):
//   (a) a cold multistart on one worker,
//   (b) the same multistart shared over the pool (navigator.hardwareConcurrency workers, at most 4),
//   (c) a warm re-solve after moving actuators[0].start on by 0.01 (Enter, so no debounce),
//   (d) opening the page: from the navigation's start to the first result on screen (a fresh
//       page each time, the pool of navigator.hardwareConcurrency workers),
//   (e) a scripted drag of actuator 1's start from 0.1 to 0.9 over one second on the map (a
//       pointer move each animation frame): the
//       results shown during it, each against a native cold multistart at its ξ0,
// and the same scenario solved by the native CLI when target/release/diffusion-guidance exists.
//
//   node tests/e2e/bench.mjs [SCENARIO_JSON] [--repeat N] [--root DIR]
//   node tests/e2e/bench.mjs --open [--pages N] [--root WWW] [--vs WWW]   (bench_open.mjs: opening
//       the page and its first edits, fresh pages, one page's www/ against another's)
//
// (default '{}', 5 repeats; DIR is another checkout: its www/, with www/pkg built, is served
// and its target/release/diffusion-guidance timed, to measure a baseline side by side)
//
// "solve" is the page's own measure: from sending the solve to the workers to the merged
// result. "edit → shown" adds the validation before it and the closed-loop simulation after
// it, until the views have the new result.

import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';
import { scriptedDrag } from './scripted_drag.mjs';

const args = process.argv.slice(2);
if (args.includes('--open')) {
  const { benchOpen } = await import('./bench_open.mjs');
  await benchOpen(args.filter((a) => a !== '--open'));
  process.exit(0);
}
const repeatAt = args.indexOf('--repeat');
const REPEAT = repeatAt >= 0 ? Number(args.splice(repeatAt, 2)[1]) : 5;
const rootAt = args.indexOf('--root');
const ROOT = rootAt >= 0
  ? `${args.splice(rootAt, 2)[1].replace(/\/$/, '')}/`
  : fileURLToPath(new URL('../../', import.meta.url));
const SCENARIO = args[0] ?? '{}';
const TIMEOUT = 300_000;

const b64url = (text) => Buffer.from(text).toString('base64url');
const hash = SCENARIO.trim() === '{}' ? '' : `#j=${b64url(SCENARIO)}`;

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const ms = (s) => `${(s * 1000).toFixed(0)} ms`;
const line = (name, xs) =>
  console.log(`${name.padEnd(44)} median ${ms(median(xs)).padStart(8)}   min ${ms(Math.min(...xs)).padStart(8)}   max ${ms(Math.max(...xs)).padStart(8)}   (n = ${xs.length})`);

const { server, url } = await startServer({ port: 0, root: `${ROOT}www` });
console.log(`serving ${ROOT}www`);
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });

async function open(workers) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
  await page.goto(`${url}?workers=${workers}${hash}`);
  await waitForResult(page, 0);
  return page;
}

const seq = (page) => page.evaluate(() => Number(document.getElementById('cost-total').dataset.seq ?? 0));

async function waitForResult(page, after) {
  await page.waitForFunction(
    // and the error bars, which follow the result (so that the next solve is timed alone)
    (n) =>
      Number(document.getElementById('cost-total').dataset.seq ?? 0) > n &&
      document.body.dataset.state === 'done' &&
      document.getElementById('cost-error').textContent !== 'estimating…',
    after,
    { timeout: TIMEOUT },
  );
  return page.evaluate(() => {
    const el = document.getElementById('solve-time');
    return {
      solve: Number(el.dataset.value),
      shown: Number(el.dataset.latency),
      mode: el.dataset.mode,
      cost: Number(document.getElementById('cost-total').dataset.value),
    };
  });
}

// The main thread's busy time (Chromium's TaskDuration metric) over each cold multistart:
// what the page's own drawing takes from the workers' cores.
async function cold(page) {
  const times = [];
  const busy = [];
  let cost;
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Performance.enable');
  const taskSeconds = async () => (await cdp.send('Performance.getMetrics')).metrics.find((m) => m.name === 'TaskDuration').value;
  for (let k = 0; k < REPEAT; k++) {
    const before = await seq(page);
    const t0 = await taskSeconds();
    await page.click('#solve');
    const r = await waitForResult(page, before);
    busy.push((await taskSeconds()) - t0);
    times.push(r.solve);
    cost = r.cost;
  }
  return { times, busy, cost };
}

console.log(`scenario ${SCENARIO}; ${cpus().length} cores, load average ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);

const one = await open(1);
const cores = await one.evaluate(() => navigator.hardwareConcurrency);
const a = await cold(one);
await one.close();

const pool = await open(Math.min(4, cores));
const poolSize = await pool.evaluate(() => Number(/(\d+) workers?/.exec(document.getElementById('status').textContent)[1]));
const b = await cold(pool);

// (d) A fresh page each time (the development server sends no-store, so each is a first visit).
// Where the time goes (the page's performance marks, solve.js and main.js): the page's modules
// loaded and run (DOMContentLoaded), the workers ready, the first solve sent, its result drawn.
const first = [];
const phases = { loaded: [], ready: [], sent: [], solve: [] };
for (let k = 0; k < REPEAT; k++) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(`${url}${hash}`);
  const seconds = (await waitForResult(page, 0)).solve;
  const t = await page.evaluate(() => {
    const mark = (name) => performance.getEntriesByName(name)[0]?.startTime ?? NaN;
    return {
      now: performance.now(),
      loaded: performance.getEntriesByType('navigation')[0].domContentLoadedEventEnd,
      ready: mark('pool-ready'),
      sent: mark('solve-sent'),
    };
  });
  first.push(t.now / 1000);
  phases.loaded.push(t.loaded / 1000);
  phases.ready.push(t.ready / 1000);
  phases.sent.push(t.sent / 1000);
  phases.solve.push(seconds);
  await page.close();
}

// (c) ξ0 += 0.01, REPEAT + 2 times: the first two edits after a cold solve have fewer optima
// to predict the next from (multistart::Trail) and are told apart.
const warm = { solve: [], shown: [], first: [] };
const start = Number(await pool.inputValue('#f-actuators-0-start'));
for (let k = 0; k < REPEAT + 2; k++) {
  const before = await seq(pool);
  const xi = start + 0.01 * (k + 1);
  await pool.fill('#f-actuators-0-start', String(Number(xi.toFixed(3))));
  await pool.press('#f-actuators-0-start', 'Enter');
  const r = await waitForResult(pool, before);
  if (r.mode !== 'warm') throw new Error(`expected a warm re-solve, got ${r.mode}`);
  if (k < 2) {
    warm.first.push(r.shown);
    continue;
  }
  warm.solve.push(r.solve);
  warm.shown.push(r.shown);
}

// (e) A scripted drag of actuator 1's start from 0.1 to 0.9 over one second on the map: every
// result shown meanwhile (the page re-solves as soon as the last result is shown).
const at = async (xi) => {
  const box = await pool.locator('#map').boundingBox();
  const [x, y, h] = (await pool.getAttribute('#map', 'data-handles')).split(',').map(Number);
  return { x: box.x + x, y: box.y + y + (1 - xi) * h };
};
{
  const before = await seq(pool);
  await pool.fill('#f-actuators-0-start', '0.1');
  await pool.press('#f-actuators-0-start', 'Enter');
  await waitForResult(pool, before);
}
await pool.locator('#map').scrollIntoViewIfNeeded();
await pool.evaluate(() => {
  const el = document.getElementById('cost-total');
  window.__shown = [];
  new MutationObserver(() =>
    window.__shown.push({ t: performance.now(), seq: Number(el.dataset.seq), starts: el.dataset.starts, cost: Number(el.dataset.value), mode: document.getElementById('solve-time').dataset.mode }),
  ).observe(el, { attributes: true, attributeFilter: ['data-seq'] });
});
const from = await at(0.1);
const to = await at(0.9);
const { dragStart, dragEnd, moves } = await pool.evaluate(scriptedDrag, [from, to]);
await pool.waitForFunction(() => document.body.dataset.state === 'done' && !document.body.hasAttribute('data-pending'), null, { timeout: TIMEOUT });
const shown = await pool.evaluate(() => window.__shown);
const during = shown.filter((r) => r.t >= dragStart && r.t <= dragEnd);

await pool.close();
await browser.close();
server.close();

console.log(`browser: Chromium headless, navigator.hardwareConcurrency = ${cores}`);
line('(a) cold multistart, 1 worker: solve', a.times);
line(`(b) cold multistart, ${poolSize} workers: solve`, b.times);
line('    main thread busy meanwhile', b.busy);
line('(c) warm re-solve after ξ0 += 0.01: solve', warm.solve);
line('    warm re-solve: edit → shown', warm.shown);
console.log(`    the first two edits after the cold solve: edit → shown ${warm.first.map(ms).join(', ')}`);
line('(d) opening the page: first result on screen', first);
line('    the page\'s modules run (DOMContentLoaded)', phases.loaded);
line('    the workers ready', phases.ready);
line('    the first solve sent', phases.sent);
line('    that solve (sent → merged result)', phases.solve);
console.log(`(e) drag of ξ0 from 0.1 to 0.9 over ${ms((dragEnd - dragStart) / 1000)} (${moves} pointer moves): ${during.length} results shown during it (${(during.length / ((dragEnd - dragStart) / 1000)).toFixed(1)} per second), ${shown.length} in all`);
console.log(`cost (a) ${a.cost}, (b) ${b.cost}`);

const cli = `${ROOT}target/release/diffusion-guidance`;
const timeNative = (command, argv) => {
  const times = [];
  for (let k = 0; k < REPEAT; k++) {
    const t0 = process.hrtime.bigint();
    const run = spawnSync(command, argv, { input: SCENARIO, encoding: 'utf8' });
    if (run.status !== 0) throw new Error(`the native CLI failed: ${run.stderr}`);
    times.push(Number(process.hrtime.bigint() - t0) / 1e9);
  }
  return times;
};
if (existsSync(cli)) {
  // The CLI runs one thread per core it may use; pinned to one core it is single-threaded,
  // like (a).
  const native = timeNative(cli, ['solve', '-']);
  line(`native CLI, ${cpus().length} threads: wall`, native);
  const pinned = spawnSync('taskset', ['--version']).status === 0 ? timeNative('taskset', ['-c', '0', cli, 'solve', '-']) : null;
  if (pinned) line('native CLI pinned to one core: wall', pinned);
  const ratio = (x, y) => (median(x) / median(y)).toFixed(2);
  console.log(`ratios: (b) / native ${ratio(b.times, native)}${pinned ? `, (a) / native on one core ${ratio(a.times, pinned)}` : ''}`);
  // Each result of the drag against a native cold multistart at its ξ0.
  const off = [];
  for (const r of shown) {
    const scenario = JSON.parse(SCENARIO);
    const starts = r.starts.split(' ').map(Number);
    scenario.actuators = starts.map((start, i) => ({ ...(scenario.actuators?.[i] ?? {}), start }));
    const run = spawnSync(cli, ['solve', '-', '--out', '-'], { input: JSON.stringify(scenario), encoding: 'utf8' });
    if (run.status !== 0) throw new Error(`the native CLI failed: ${run.stderr}`);
    const best = JSON.parse(run.stdout).cost.total;
    off.push({ xi: starts[0], shown: r.cost, cold: best, rel: (r.cost - best) / best });
  }
  const worst = off.reduce((a, b) => (Math.abs(b.rel) > Math.abs(a.rel) ? b : a), off[0]);
  console.log(`(e) against a native cold multistart at each ξ0: ${off.filter((o) => Math.abs(o.rel) <= 1e-6).length} of ${off.length} within 1e-6 relative; largest difference ${worst ? `${worst.rel.toExponential(2)} at ξ0 = ${worst.xi}` : '—'}`);
  for (const o of off.filter((x) => Math.abs(x.rel) > 1e-6)) console.log(`    ξ0 = ${o.xi}: shown ${o.shown}, cold multistart ${o.cold} (another local minimum)`);
} else {
  console.log('native CLI not built (cargo build --release --bin diffusion-guidance) — no native comparison');
}
console.log(`load average after: ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);
