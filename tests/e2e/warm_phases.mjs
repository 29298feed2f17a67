// Times the phases of a warm re-solve in Node with the page's wasm module (a script, not a
// test): a cold multistart of the paper example, then four re-solves after ξ0 += 0.01, each
// following the trail of the one before as the worker does, split into `new Solver` (which
// chooses the time step), the L-BFGS steps, `result()` and `closedLoop` (the closed loop, the
// parked cost and the error bars).
//
//   node tests/e2e/warm_phases.mjs [WWW_DIR]      (default www/, with www/pkg built)
import { readFileSync } from 'node:fs';
const root = process.argv[2] ?? new URL('../../www/', import.meta.url).pathname;
const m = await import(`${root}/pkg/diffusion_guidance.js`);
m.initSync({ module: readFileSync(`${root}/pkg/diffusion_guidance_bg.wasm`) });
const { Solver } = m;
const sc = JSON.stringify({});
// cold single start "constant +" optimum as the shown one
let s = new Solver(sc, false, true, undefined, 0, 1);
let r; do { r = s.step(); } while (!r.done);
const res = s.result();
let trail = s.trail();
const g = Float64Array.from(res.best.guidance.flat());
s.free();
for (let k = 1; k <= 4; k++) {
  const text = JSON.stringify({ actuators: [{ start: 0.5 + 0.01 * k }] });
  const t0 = performance.now();
  const w = new Solver(text, false, false, g, undefined, undefined);
  const t1 = performance.now();
  const followed = w.follow(trail);
  let steps = 0; do { r = w.step(); steps++; } while (!r.done);
  const t2 = performance.now();
  const out = w.result();
  const t3 = performance.now();
  const loop = w.closedLoop(101, 201);
  const t4 = performance.now();
  trail = w.trail();
  console.log(`ξ0 ${0.5 + 0.01 * k}: new ${(t1 - t0).toFixed(1)} ms, ${steps} steps ${(t2 - t1).toFixed(1)} ms (followed ${followed}, ${out.best.evaluations} evaluations), result ${(t3 - t2).toFixed(1)} ms, closedLoop ${(t4 - t3).toFixed(1)} ms; cost ${out.best.cost.total}`);
  g.set(out.best.guidance.flat());
  w.free();
}
