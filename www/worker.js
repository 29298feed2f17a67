// The solver worker: owns the wasm module and at most one running Solver, and answers messages.
//
// In:  {type: 'solve', id, scenario, knownIc, multistart, warmStart}   scenario is JSON text
//      {type: 'cancel', id}
// Out: {type: 'ready', version}
//      {type: 'started', id, scenario}          the scenario with its defaults filled in
//      {type: 'progress', id, ...step report}   at most one per POST_MS, and always the last
//      {type: 'result', id, result, seconds}
//      {type: 'cancelled', id}
//      {type: 'error', id, message}             id is null when the module failed to load

import init, { Solver, validateScenario, version } from './pkg/diffusion_guidance.js';

const SLICE_MS = 10;
const POST_MS = 16;

// setTimeout(0) is clamped to 4 ms once nested; a message to ourselves is not, and it still
// lets a queued 'cancel' run between slices.
const channel = new MessageChannel();
const wakers = [];
channel.port1.onmessage = () => wakers.shift()();
const nextTask = () =>
  new Promise((resolve) => {
    wakers.push(resolve);
    channel.port2.postMessage(null);
  });

const errorMessage = (e) => (e instanceof Error ? e.message : String(e));

let current = null; // {id, cancelled}

const ready = init().then(
  () => {
    postMessage({ type: 'ready', version: version() });
    return true;
  },
  (e) => {
    postMessage({ type: 'error', id: null, message: `could not load the solver: ${errorMessage(e)}` });
    return false;
  },
);

async function solve({ id, scenario, knownIc = false, multistart = true, warmStart }) {
  const job = { id, cancelled: false };
  if (current) current.cancelled = true; // a new solve replaces the running one
  current = job;
  const t0 = performance.now();
  let solver;
  try {
    const full = JSON.parse(validateScenario(scenario));
    const warm = warmStart ? Float64Array.from(warmStart) : undefined;
    solver = new Solver(scenario, Boolean(knownIc), Boolean(multistart), warm, undefined, undefined);
    postMessage({ type: 'started', id, scenario: full });
    let lastPost = -Infinity;
    for (;;) {
      const sliceEnd = performance.now() + SLICE_MS;
      let report;
      do {
        report = solver.step();
        const now = performance.now();
        if (report.done || now - lastPost >= POST_MS) {
          postMessage({ type: 'progress', id, ...report });
          lastPost = now;
        }
      } while (!report.done && performance.now() < sliceEnd);
      if (report.done) break;
      await nextTask();
      if (job.cancelled) {
        postMessage({ type: 'cancelled', id });
        return;
      }
    }
    const result = solver.result();
    postMessage({ type: 'result', id, result, seconds: (performance.now() - t0) / 1000 });
  } catch (e) {
    postMessage({ type: 'error', id, message: errorMessage(e) });
  } finally {
    solver?.free();
    if (current === job) current = null;
  }
}

self.onmessage = async ({ data }) => {
  if (!(await ready)) return;
  switch (data?.type) {
    case 'solve':
      solve(data);
      break;
    case 'cancel':
      if (current && current.id === data.id) current.cancelled = true;
      break;
    default:
      postMessage({ type: 'error', id: data?.id ?? null, message: `unknown message type ${data?.type}` });
  }
};
