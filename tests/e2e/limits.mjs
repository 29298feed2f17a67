// The page at the library's bounds in headless Chromium (a script, not a test): opens a link to
// each of the largest scenarios, lets the cold multistart run, times the first optimiser
// iterations from the progress line, presses Cancel and times how long it takes to stop.
//
//   node tests/e2e/limits.mjs [--iterations N] [--workers W]     (default 5 iterations, the page's own W)
//
// Needs www/pkg (bash scripts/build.sh).

import { cpus, loadavg } from 'node:os';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

const args = process.argv.slice(2);
const opt = (name, def) => {
  const at = args.indexOf(name);
  return at >= 0 ? Number(args[at + 1]) : def;
};
const ITERATIONS = opt('--iterations', 5);
const WORKERS = opt('--workers', 0);
const BUDGET = 120_000; // ms to wait for the first iterations

const spread = Array.from({ length: 8 }, (_, i) => ({ start: (2 * i + 1) / 16 }));
const CASES = [
  { name: 'N = 64, K = 200 (1 actuator)', scenario: { modes: 64, intervals: 200 } },
  { name: 'K = 1000, 8 actuators spread over [0, 1]', scenario: { intervals: 1000, actuators: spread } },
];

const { server, url } = await startServer({ port: 0 });
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
console.log(`${cpus().length} cores (${cpus()[0]?.model}), load average ${loadavg().map((x) => x.toFixed(2)).join(' ')}`);

// Records every change of the progress line and of the page state, with its time.
function recorder() {
  window.__log = [];
  const t0 = performance.now();
  document.addEventListener('DOMContentLoaded', () => {
    const progress = document.getElementById('progress');
    const note = (kind, text) => window.__log.push({ t: performance.now() - t0, kind, text });
    new MutationObserver(() => note('progress', progress.textContent)).observe(progress, { childList: true, characterData: true, subtree: true });
    new MutationObserver(() => note('state', document.body.dataset.state)).observe(document.body, { attributes: true, attributeFilter: ['data-state'] });
  });
}

// "… · running parked: iteration 3, cost 1.2; constant +: iteration 2, cost 1.1" -> {parked: 3, 'constant +': 2}
function running(text) {
  const at = text.indexOf(' · running ');
  if (at < 0) return {};
  const out = {};
  for (const m of text.slice(at + 11).matchAll(/\s*([^;]+?): iteration (\d+), cost/g)) out[m[1]] = Number(m[2]);
  return out;
}

for (const c of CASES) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
  page.on('console', (m) => m.type() === 'error' && console.error(`console error: ${m.text()}`));
  await page.addInitScript(recorder);
  const hash = `#j=${Buffer.from(JSON.stringify(c.scenario)).toString('base64url')}`;
  await page.goto(`${url}${WORKERS ? `?workers=${WORKERS}` : ''}${hash}`);
  await page.waitForFunction(() => document.body.dataset.state === 'solving', null, { timeout: 60_000 });
  const workers = Number(/(\d+) workers?\)/.exec(await page.textContent('#status'))[1]);

  // Wait until some start has reached ITERATIONS (or the solve ended).
  await page.waitForFunction(
    (n) => {
      const s = document.body.dataset.state;
      if (s !== 'solving') return true;
      return [...document.getElementById('progress').textContent.matchAll(/iteration (\d+)/g)].some((m) => Number(m[1]) >= n);
    },
    ITERATIONS,
    { timeout: BUDGET, polling: 50 },
  );
  const finished = (await page.locator('body').getAttribute('data-state')) !== 'solving';
  let cancelMs = null;
  let endState = await page.locator('body').getAttribute('data-state');
  if (!finished) {
    const tClick = await page.evaluate(() => performance.now());
    await page.click('#cancel');
    await page.waitForFunction(() => document.body.dataset.state !== 'solving', null, { timeout: 60_000 });
    cancelMs = (await page.evaluate(() => performance.now())) - tClick;
    endState = await page.locator('body').getAttribute('data-state');
  }
  const log = await page.evaluate(() => window.__log);
  const tSolve = log.find((e) => e.kind === 'state' && e.text === 'solving').t;
  const tValidated = tSolve; // the page validates, then starts the solve
  // First time each (start, iteration) shows on the progress line.
  const seen = new Map();
  for (const e of log) {
    if (e.kind !== 'progress') continue;
    for (const [label, it] of Object.entries(running(e.text))) {
      const key = `${label}#${it}`;
      if (!seen.has(key)) seen.set(key, e.t);
    }
  }
  const labels = [...new Set([...seen.keys()].map((k) => k.split('#')[0]))];
  console.log(`\n${c.name}: ${JSON.stringify(c.scenario).length} characters of JSON, ${workers} worker(s)`);
  console.log(`  page opened → solve started: ${(tValidated / 1000).toFixed(2)} s (module load, validation)`);
  for (const label of labels) {
    const its = [...seen.entries()].filter(([k]) => k.startsWith(`${label}#`)).map(([k, t]) => [Number(k.split('#')[1]), t]).sort((a, b) => a[0] - b[0]);
    const first = its[0];
    const steps = its.slice(1).map(([, t], i) => t - its[i][1]);
    console.log(
      `  start "${label}": iteration ${first[0]} shown ${((first[1] - tSolve) / 1000).toFixed(2)} s after the solve started;` +
        ` then per iteration ${steps.map((s) => `${(s / 1000).toFixed(2)}`).join(', ')} s (iterations ${its.map(([i]) => i).join(', ')})`,
    );
  }
  if (finished) console.log(`  the solve ended (${endState}) before ${ITERATIONS} iterations of any start`);
  else console.log(`  Cancel → state '${endState}' in ${cancelMs.toFixed(0)} ms; progress line: ${await page.textContent('#progress')}`);
  await page.close();
}

await browser.close();
server.close();
