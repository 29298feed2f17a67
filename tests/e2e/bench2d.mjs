// Times a single 2D start in headless Chromium with the page's wasm module (a script, not a
// test): the 2D preset of issue 15 (n = 8, K = 50, two actuators, v = (0.3, 0),
// examples/common/preset_2d.rs), one start run the way a worker runs one share
// (new Solver(scenario, false, true, undefined, first, stride) and step() until done), and
// then the re-solve after moving actuator 1's start x by 0.01 that follows the last optimum,
// the way a drag re-solves (new Solver with the warm start, follow(trail)).
//
//   node tests/e2e/bench2d.mjs [--repeat N] [--start K] [--root DIR]
//
// (default 3 repeats; start 7 of the 13 documented 2D starts, "y constant +", the best on this
// preset; DIR the www/ of another checkout with its pkg/ built, to time a baseline side by side)
//
// "first step" is when the first progress report exists (the page shows each one).
//
// With --drag, a 2D drag in the page instead: one of the page's 2D presets (www/scenario.js)
// opened by its link, then actuator 1's start dragged across the square with the scripted drag
// (scripted_drag.mjs, one pointer move an animation frame) for MS milliseconds, and every
// result shown meanwhile: how many a second, whether each was a warm re-solve following the
// last optimum, and where a result's time went: the solve and the closed loop in the workers,
// the closed loop's message to the page (the worker's post to this thread's handler: the copy
// and the wait in the queue), and the page's drawing (all canvases' draw time during the drag,
// per result). Then the closed loop's message on its own: closedLoopOf for that scenario and a
// structuredClone of its answer (what postMessage copies), the median of 20.
// With --presets, each 2D preset chosen in the page's preset menu: the time from the choice to
// its result shown.
//
//   node tests/e2e/bench2d.mjs --drag [--preset P] [--ms MS] [--repeat R] [--root DIR] [--baseline DIR]
//   node tests/e2e/bench2d.mjs --presets [--repeat R] [--root DIR] [--baseline DIR]
//
// (P: 0 still water, 1 the cross flow (default), 2 the strong flow; MS default 5000; R default
// 1; --root the www/ to time (default this checkout's), --baseline another www/ with its pkg/
// built, timed in turn with it, run by run: tests/e2e/bench2d_drag.mjs)

import { readFileSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? args[at + 1] : fallback;
};
const REPEAT = Number(option('--repeat', 3));
const START = Number(option('--start', 7));
const ROOT = option('--root', undefined);

// The preset, from the one place it is written.
const rust = readFileSync(new URL('../../examples/common/preset_2d.rs', import.meta.url), 'utf8');
const PRESET = JSON.parse(/PRESET_2D: &str = r#"([\s\S]*?)"#;/.exec(rust)[1]);

if (args.includes('--drag') || args.includes('--presets')) {
  const { drag, presets } = await import('./bench2d_drag.mjs');
  const own = ROOT ?? new URL('../../www/', import.meta.url).pathname;
  const baseline = option('--baseline', undefined);
  const roots = [own, ...(baseline ? [baseline] : [])].map((r) => r.replace(/\/$/, ''));
  const repeat = Number(option('--repeat', 1));
  if (args.includes('--drag')) await drag({ roots, preset: Number(option('--preset', 1)), ms: Number(option('--ms', 5000)), repeat });
  else await presets({ roots, repeat });
  process.exit(0);
}

const { server, url } = await startServer({ port: 0, ...(ROOT ? { root: ROOT } : {}) });
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
const page = await browser.newPage();
page.on('pageerror', (e) => console.error(`page error: ${e.message}`));
await page.goto(url);
console.log(`2D preset ${JSON.stringify(PRESET)}; start ${START}; ${ROOT ?? 'www/'}; ${cpus().length} cores, load average ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);

const runs = [];
for (let k = 0; k < REPEAT; k++) {
  runs.push(
    await page.evaluate(
      async ({ preset, index }) => {
        const m = await import('./pkg/diffusion_guidance.js');
        await m.default();
        const text = (x) => JSON.stringify({ ...preset, actuators: preset.actuators.map((a, i) => (i === 0 ? { ...a, start: [x, a.start[1]] } : a)) });
        const x0 = preset.actuators[0].start[0];
        const time = (make) => {
          const t0 = performance.now();
          const solver = make();
          const built = performance.now() - t0;
          let r;
          let label = null;
          let first = null;
          let steps = 0;
          let longest = 0;
          do {
            const a = performance.now();
            r = solver.step();
            const b = performance.now();
            longest = Math.max(longest, b - a);
            first ??= b - t0;
            label ??= r.label;
            steps++;
          } while (!r.done);
          const result = solver.result();
          return { solver, label, built, first, total: performance.now() - t0, steps, longest, evaluations: result.best.evaluations, cost: result.best.cost.total, guidance: result.best.guidance.flat() };
        };
        // A one-start share of the 13 documented 2D starts.
        const cold = time(() => new m.Solver(text(x0), false, true, undefined, index, 13));
        const trail = cold.solver.trail();
        const warm = time(() => {
          const s = new m.Solver(text(x0 + 0.01), false, false, cold.guidance);
          s.follow(trail);
          return s;
        });
        const strip = ({ solver, guidance, ...rest }) => rest;
        return { cold: strip(cold), warm: strip(warm) };
      },
      { preset: PRESET, index: START },
    ),
  );
}
await browser.close();
server.close();

const median = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const s = (v) => `${(v / 1000).toFixed(2)} s`;
for (const kind of ['cold', 'warm']) {
  const of = (f) => runs.map((r) => f(r[kind]));
  const name = kind === 'cold' ? `single start "${runs[0].cold.label}"` : 're-solve after x += 0.01 (following)';
  console.log(`${name.padEnd(38)} median ${s(median(of((r) => r.total)))} (${of((r) => s(r.total)).join(', ')}); new Solver ${s(median(of((r) => r.built)))}, first step at ${s(median(of((r) => r.first)))}, longest step ${median(of((r) => r.longest)).toFixed(0)} ms, ${of((r) => r.evaluations).join('/')} evaluations, cost ${runs[0][kind].cost}`);
}
console.log(`load average after: ${loadavg().map((l) => l.toFixed(2)).join(' ')}`);
