// Opening the page and its first edits, one www/ against another in the same run (a script, not
// a test; tests/e2e/bench.mjs --open runs it):
//
//   node tests/e2e/bench.mjs --open [--pages N] [--root WWW] [--vs WWW] [--edits K]
//
// WWW is a www/ directory with pkg/ built, or a checkout holding one (default: this checkout's
// www/ alone). Each of N rounds (default 5) opens a fresh page (a new browser context: no
// cache, the development server sends no-store) of each root, their order alternating, and
// times in the page:
//   open   from the navigation's start to the first result in the DOM (#cost-total's data-seq
//          set), and to the frame after it (the next animation frame: the result drawn); and
//          the CPU time the page's renderer processes took until the opening had settled
//          (its result and error bars shown), which a busy machine disturbs less;
//   edits  once that result's error bars are shown, K edits (default 5) of actuator 1's start
//          ξ0 by +0.01, each typed and committed with Enter: from the Enter keydown to the new
//          cost in the DOM; each edit waits for the last one's result and error bars.
// The page's own performance marks (solve.js, pool.js, main.js) are reported as medians, to
// tell where the opening's time goes.

import { existsSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { resolve } from 'node:path';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

const median = (xs) => {
  const s = xs.filter((x) => Number.isFinite(x)).sort((a, b) => a - b);
  if (!s.length) return NaN;
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const ms = (x) => (Number.isFinite(x) ? `${x.toFixed(0)} ms` : '—');

function wwwOf(dir) {
  const d = resolve(dir);
  if (existsSync(`${d}/www/index.html`)) return `${d}/www`;
  if (existsSync(`${d}/index.html`)) return d;
  throw new Error(`${dir}: neither a www/ nor a checkout holding one`);
}

// Installed before the page's own scripts: the Enter keydowns and every change of
// #cost-total's data-seq (with the animation frame after it), on the page's clock; and
// `settled(after)`, a promise of the page being settled on a result newer than `after` (see
// `settled` below), told by the DOM's changes: no polling from Playwright (whose injected
// script and polling frames took the page's main thread while it opened).
function recorder() {
  const rec = { keys: [], shown: [] };
  window.__open = rec;
  rec.settled = (after) =>
    new Promise((resolve) => {
      const check = () => {
        const total = document.getElementById('cost-total');
        const error = document.getElementById('cost-error');
        const b = document.body;
        if (!total || !error || !b) return false;
        const ok = Number(total.dataset.seq ?? -1) > after && b.dataset.state === 'done' && !b.hasAttribute('data-pending') && error.dataset.seq === total.dataset.seq;
        if (ok) resolve();
        return ok;
      };
      if (check()) return;
      const watch = new MutationObserver(() => check() && watch.disconnect());
      watch.observe(document, { attributes: true, subtree: true, attributeFilter: ['data-seq', 'data-state', 'data-pending'] });
    });
  document.addEventListener('keydown', (e) => e.key === 'Enter' && rec.keys.push(e.timeStamp), true);
  const watch = (el) =>
    new MutationObserver(() => {
      const r = { seq: Number(el.dataset.seq ?? -1), t: performance.now(), frame: NaN };
      rec.shown.push(r);
      requestAnimationFrame(() => (r.frame = performance.now()));
    }).observe(el, { attributes: true, attributeFilter: ['data-seq'] });
  const find = new MutationObserver(() => {
    const el = document.getElementById('cost-total');
    if (!el) return;
    find.disconnect();
    watch(el);
  });
  find.observe(document, { childList: true, subtree: true });
}

// Waits until the shown result is newer than `after`, the page is done with no edit due, and
// its error bars are shown.
const settled = (page, after) => page.evaluate((after) => window.__open.settled(after), after);

// The CPU time (s) of the browser's renderer processes: the page's, its workers' and V8's
// compile threads in it; less disturbed by a busy machine than a wall time.
const rendererCpu = async (cdp) => {
  const { processInfo } = await cdp.send('SystemInfo.getProcessInfo');
  return new Map(processInfo.filter((p) => p.type === 'renderer').map((p) => [p.id, p.cpuTime]));
};

async function run(browser, cdp, url, edits) {
  const cpuBefore = await rendererCpu(cdp);
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  await context.addInitScript(recorder);
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(url, { waitUntil: 'commit' });
  await settled(page, -1);
  // The renderers that are new (this page's) and what the others spent meanwhile.
  let cpu = 0;
  for (const [id, t] of await rendererCpu(cdp)) cpu += t - (cpuBefore.get(id) ?? 0);
  const first = await page.evaluate(() => {
    const r = window.__open.shown[0];
    const marks = {};
    for (const m of performance.getEntriesByType('mark')) marks[m.name] ??= m.startTime;
    const nav = performance.getEntriesByType('navigation')[0];
    marks['(DOMContentLoaded)'] = nav.domContentLoadedEventEnd;
    return { t: r.t, frame: r.frame, seq: r.seq, marks };
  });
  const start = Number(await page.inputValue('#f-actuators-0-start'));
  const latencies = [];
  const modes = [];
  const parts = []; // where each edit's time went: the pool's solve (sent → result) and in it the worker's solve, loop and message
  for (let k = 0; k < edits; k++) {
    const before = await page.evaluate(() => Number(document.getElementById('cost-total').dataset.seq));
    await page.fill('#f-actuators-0-start', String(Number((start + 0.01 * (k + 1)).toFixed(3))));
    await page.press('#f-actuators-0-start', 'Enter');
    await settled(page, before);
    const { key, shown, mode, pool, timing, iterations } = await page.evaluate((before) => {
      const rec = window.__open;
      const d = document.getElementById('solve-time').dataset;
      const iterations = Number(/(\d+) iterations/.exec(document.getElementById('progress').textContent)?.[1] ?? NaN);
      return { key: rec.keys.at(-1), shown: rec.shown.find((r) => r.seq > before)?.t, mode: d.mode, pool: Number(d.value) * 1000, timing: JSON.parse(d.timing ?? 'null'), iterations };
    }, before);
    latencies.push(shown - key);
    modes.push(mode);
    parts.push({ pool, solve: (timing?.solve ?? NaN) * 1000, loop: (timing?.loop ?? NaN) * 1000, transfer: timing?.transfer ?? NaN, iterations });
  }
  await context.close();
  if (errors.length) console.error(`page errors at ${url}: ${errors.join('; ')}`);
  return { open: first.t, frame: first.frame, cpu: cpu * 1000, marks: first.marks, edits: latencies, modes, parts };
}

export async function benchOpen(argv) {
  const opt = (name, fallback) => {
    const at = argv.indexOf(name);
    return at >= 0 ? argv[at + 1] : fallback;
  };
  const pages = Number(opt('--pages', 5));
  const edits = Number(opt('--edits', 5));
  const roots = [['before', opt('--root', null)], ['after', opt('--vs', null)]].filter(([, d]) => d);
  if (!roots.length) roots.push(['this', new URL('../../', import.meta.url).pathname]);
  const sites = [];
  for (const [name, dir] of roots) {
    const www = wwwOf(dir);
    const { server, url } = await startServer({ port: 0, root: www });
    sites.push({ name, www, server, url, runs: [] });
  }
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
  const cdp = await browser.newBrowserCDPSession();
  console.log(`${cpus().length} cores, load average ${loadavg().map((l) => l.toFixed(2)).join(' ')}; ${pages} fresh pages of each, ${edits} edits each`);
  for (const s of sites) console.log(`${s.name.padEnd(7)} ${s.www}`);
  for (let k = 0; k < pages; k++) {
    const order = k % 2 ? [...sites].reverse() : sites;
    for (const s of order) {
      const r = await run(browser, cdp, s.url, edits);
      s.runs.push(r);
      console.log(`  ${s.name.padEnd(7)} #${k + 1}: open ${ms(r.open)} (frame ${ms(r.frame)}, renderer CPU ${ms(r.cpu)}); edits ${r.edits.map((x) => x.toFixed(0)).join(', ')} ms (iterations ${r.parts.map((p) => p.iterations).join(', ')})${r.modes.every((m) => m === 'warm') ? '' : ` (modes ${r.modes.join(', ')})`}`);
    }
  }
  await browser.close();
  for (const s of sites) s.server.close();

  const col = (xs) => ms(median(xs)).padStart(9);
  const header = `${''.padEnd(46)}${sites.map((s) => s.name.padStart(9)).join('')}`;
  console.log(`\nmedians over ${pages} fresh pages (ms from the navigation's start, or from Enter)\n${header}`);
  const row = (name, get) => console.log(`${name.padEnd(46)}${sites.map((s) => col(s.runs.map(get))).join('')}`);
  row('open: first result in the DOM', (r) => r.open);
  row('open: the frame after it', (r) => r.frame);
  row('open: renderer CPU time until settled', (r) => r.cpu);
  for (let e = 0; e < edits; e++) row(`edit ${e + 1}: Enter → new cost in the DOM`, (r) => r.edits[e]);
  row('all edits: median', (r) => median(r.edits));
  row('all edits: the slowest', (r) => Math.max(...r.edits));
  console.log('where an edit\'s time went (edits 1–2, then 3 on)');
  for (const [name, key] of [['the pool: solve sent → result', 'pool'], ['  the worker: warm solve', 'solve'], ['  the worker: closed loop', 'loop'], ['  the result\'s message', 'transfer']]) {
    row(`  ${name}, edits 1–2`, (r) => median(r.parts.slice(0, 2).map((p) => p[key])));
    row(`  ${name}, edits 3–`, (r) => median(r.parts.slice(2).map((p) => p[key])));
  }
  const names = [...new Set(sites.flatMap((s) => s.runs.flatMap((r) => Object.keys(r.marks))))];
  names.sort((a, b) => median(sites.flatMap((s) => s.runs.map((r) => r.marks[a] ?? NaN))) - median(sites.flatMap((s) => s.runs.map((r) => r.marks[b] ?? NaN))));
  console.log('marks (first of each name)');
  for (const n of names) row(`  ${n}`, (r) => r.marks[n] ?? NaN);
  console.log(`load average after: ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);
}
