// Where a drag's time goes in the page (a script, not a test): the scripted drag of bench.mjs
// (e), then for each re-solve the page's own marks — 'solve-sent' → 'result-shown' (validation
// done to the result on screen), and 'result-shown' → the next 'solve-sent' (the main thread
// between two re-solves) — with the main thread's long tasks (over 50 ms) meanwhile. During a
// drag the next re-solve is sent when the last one is solved, before its closed loop is shown,
// so "shown → next sent" is then negative or missing. --profile adds the main thread's script
// time by function, --trace its trace events (Commit, Paint, Layout, the messages received),
// --cpu the CPU time of Chromium's threads during the drag by thread name (from /proc: the
// renderer's main thread is "chromium", the workers "DedicatedWorker"; 10 ms ticks).
//
//   node tests/e2e/drag_probe.mjs [--root DIR] [--profile] [--trace] [--cpu]
import { execSync } from 'node:child_process';
import { readdirSync, readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';
import { scriptedDrag } from './scripted_drag.mjs';

const args = process.argv.slice(2);
const rootAt = args.indexOf('--root');
const ROOT = rootAt >= 0 ? `${args[rootAt + 1].replace(/\/$/, '')}/` : fileURLToPath(new URL('../../', import.meta.url));
// CPU ms by process type and thread name over all of Chromium's processes.
function cpuByThread() {
  const out = new Map();
  const pids = execSync('pgrep -f chromium').toString().trim().split('\n');
  for (const pid of pids) {
    try {
      const type = readFileSync(`/proc/${pid}/cmdline`).toString().match(/--type=([a-z-]+)/)?.[1] ?? 'browser';
      for (const tid of readdirSync(`/proc/${pid}/task`)) {
        const stat = readFileSync(`/proc/${pid}/task/${tid}/stat`).toString();
        const name = stat.slice(stat.indexOf('(') + 1, stat.lastIndexOf(')')).replace(/[0-9]+$/, '');
        const fields = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
        const key = `${type}:${name}`;
        out.set(key, (out.get(key) ?? 0) + (Number(fields[11]) + Number(fields[12])) * 10);
      }
    } catch {
      // the process or thread ended meanwhile
    }
  }
  return out;
}

const { server, url } = await startServer({ port: 0, root: `${ROOT}www` });
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
const settled = () => page.waitForFunction(() => document.body.dataset.state === 'done' && !document.body.hasAttribute('data-pending') && document.getElementById('cost-error')?.dataset.seq === document.getElementById('cost-total')?.dataset.seq, null, { timeout: 300_000 });
await page.goto(url);
await settled();
await page.fill('#f-actuators-0-start', '0.1');
await page.press('#f-actuators-0-start', 'Enter');
await page.waitForFunction(() => Number(document.getElementById('f-actuators-0-start').value) === 0.1);
await settled();
await page.locator('#map').scrollIntoViewIfNeeded();
const box = await page.locator('#map').boundingBox();
const [hx, hy, hh] = (await page.getAttribute('#map', 'data-handles')).split(',').map(Number);
const at = (xi) => ({ x: box.x + hx, y: box.y + hy + (1 - xi) * hh });
// --profile: the main thread's own time by function during the drag (CDP's sampling profiler)
const cdp = args.includes('--profile') ? await page.context().newCDPSession(page) : null;
// --trace: the renderer main thread's own time by trace event during the drag
const tracing = args.includes('--trace');
if (tracing) await browser.startTracing(page, { categories: ['devtools.timeline', 'disabled-by-default-devtools.timeline'] });
if (cdp) {
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('Profiler.start');
}
await page.evaluate(() => {
  window.__long = [];
  new PerformanceObserver((l) => window.__long.push(...l.getEntries().map((e) => [e.startTime, e.duration]))).observe({ type: 'longtask' });
  performance.clearMarks();
});
const cpu0 = args.includes('--cpu') ? cpuByThread() : null;
const { dragStart: t0, dragEnd: t1, moves: frames } = await page.evaluate(scriptedDrag, [at(0.1), at(0.9)]);
const cpu1 = cpu0 ? cpuByThread() : null;
const out = await page.evaluate(([t0, t1]) => {
  const marks = (name) => performance.getEntriesByName(name).map((e) => e.startTime).filter((t) => t >= t0 && t <= t1);
  return { sent: marks('solve-sent'), shown: marks('result-shown'), long: window.__long };
}, [t0, t1]);
const profile = cdp ? (await cdp.send('Profiler.stop')).profile : null;
const trace = tracing ? JSON.parse((await browser.stopTracing()).toString()) : null;
await settled();
await browser.close();
server.close();
const { sent, shown, long } = out;
console.log(`${shown.length} results in ${(t1 - t0).toFixed(0)} ms, ${frames} frames`);
if (cpu1) {
  const used = [...cpu1].map(([k, v]) => [k, v - (cpu0.get(k) ?? 0)]).filter(([, v]) => v > 0);
  console.log(`CPU ms by thread: ${used.sort((a, b) => b[1] - a[1]).map(([k, v]) => `${k} ${v}`).join(', ')}`);
}
const rows = [];
for (const s of sent) {
  const r = shown.find((t) => t > s);
  const next = r == null ? undefined : sent.find((t) => t > r);
  rows.push([s - t0, r == null ? NaN : r - s, next == null ? NaN : next - r]);
}
for (const [at, solve, gap] of rows) console.log(`sent at ${at.toFixed(0).padStart(5)} ms: sent → shown ${solve.toFixed(1).padStart(6)} ms, shown → next sent ${gap.toFixed(1).padStart(6)} ms`);
console.log(`long tasks: ${long.map(([s, d]) => `${(s - t0).toFixed(0)}+${d.toFixed(0)}`).join(', ') || 'none'}`);
if (profile) {
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  profile.samples.forEach((id, i) => {
    const f = byId.get(id).callFrame;
    const key = `${f.functionName || '(anonymous)'} ${f.url.split('/').pop()}:${f.lineNumber + 1}`;
    self.set(key, (self.get(key) ?? 0) + profile.timeDeltas[i] / 1000);
  });
  const total = [...self.values()].reduce((a, b) => a + b, 0);
  const busy = [...self].filter(([k]) => !k.startsWith('(idle)') && !k.startsWith('(program)')).reduce((a, [, v]) => a + v, 0);
  console.log(`main thread: ${busy.toFixed(0)} ms of ${total.toFixed(0)} ms in script (idle and (program) left out)`);
  for (const [k, v] of [...self].sort((a, b) => b[1] - a[1]).slice(0, 15)) console.log(`  ${v.toFixed(1).padStart(7)} ms  ${k}`);
}
if (trace) {
  const events = trace.traceEvents ?? trace;
  const main = events.find((e) => e.name === 'thread_name' && e.args?.name === 'CrRendererMain');
  const own = new Map();
  // complete events ('X') on the main thread, by name; nested ones are counted in their own right too
  for (const e of events) {
    if (e.ph !== 'X' || e.pid !== main?.pid || e.tid !== main?.tid) continue;
    own.set(e.name, (own.get(e.name) ?? 0) + e.dur / 1000);
  }
  console.log('renderer main thread, trace events (inclusive ms):');
  for (const [k, v] of [...own].sort((a, b) => b[1] - a[1]).slice(0, 18)) console.log(`  ${v.toFixed(1).padStart(7)} ms  ${k}`);
}
