// The solver worker: owns the wasm module and at most one running Solver, and answers
// messages. Every number the page shows is computed here. Scenarios travel as JSON text.
//
// In:  {type: 'validate', id, scenario}
//      {type: 'solve', id, scenario, knownIc, multistart, warmStart?, first?, stride?}
//      {type: 'cancel', id}
//      {type: 'simulate', id, scenario, knownIc, guidance, worstCaseIc, gridPoints, profilePoints}
// Out: {type: 'ready', version}
//      {type: 'valid', id, scenario}            the scenario with its defaults filled in
//      {type: 'invalid', id, message}           the library's message, which names the field
//      {type: 'started', id, scenario}
//      {type: 'progress', id, ...step report, history}   at most one per POST_MS, and always
//                                               the last; history = [start, label, iteration,
//                                               cost] of every step since the previous post,
//                                               start numbered in the whole multistart
//      {type: 'result', id, result, seconds}
//      {type: 'cancelled', id}
//      {type: 'simulated', id, simulation, worstProfile, givenProfile, parked, seconds}
//      {type: 'error', id, message, fatal}      fatal: a wasm trap; this worker must be replaced.
//                                               id is null when the module failed to load.

import init, {
  Solver,
  fieldProfile,
  parkedCost,
  projectSamples,
  simulate,
  validateScenario,
  version,
} from './pkg/diffusion_guidance.js';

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
// After a trap the module's memory may be inconsistent (a panic aborts mid-update).
const isTrap = (e) => e instanceof WebAssembly.RuntimeError;

function fail(id, e) {
  postMessage({ type: 'error', id, message: errorMessage(e), fatal: isTrap(e) });
}

let current = null; // {id, cancelled}

const ready = init().then(
  () => {
    postMessage({ type: 'ready', version: version() });
    return true;
  },
  (e) => {
    postMessage({ type: 'error', id: null, message: `could not load the solver: ${errorMessage(e)}`, fatal: true });
    return false;
  },
);

function validate({ id, scenario }) {
  try {
    postMessage({ type: 'valid', id, scenario: JSON.parse(validateScenario(scenario)) });
  } catch (e) {
    if (isTrap(e)) fail(id, e);
    else postMessage({ type: 'invalid', id, message: errorMessage(e) });
  }
}

async function solve({ id, scenario, knownIc = false, multistart = true, warmStart, first, stride }) {
  const job = { id, cancelled: false };
  if (current) current.cancelled = true; // a new solve replaces the running one
  current = job;
  const t0 = performance.now();
  let solver;
  try {
    const full = JSON.parse(validateScenario(scenario));
    const warm = warmStart ? Float64Array.from(warmStart) : undefined;
    solver = new Solver(scenario, Boolean(knownIc), Boolean(multistart), warm, first, stride);
    postMessage({ type: 'started', id, scenario: full });
    let lastPost = -Infinity;
    let history = [];
    let result;
    const global = (run) => (first ?? 0) + run * (stride ?? 1);
    for (;;) {
      const sliceEnd = performance.now() + SLICE_MS;
      let report;
      do {
        report = solver.step();
        if (report.done) {
          // The last start's final point (a done report describes the best start).
          result = solver.result();
          const { runs } = result;
          const [label, cost, iterations] = runs.at(-1);
          history.push([global(runs.length - 1), label, iterations, cost]);
        } else {
          history.push([global(report.run), report.label, report.iteration, report.cost]);
        }
        const now = performance.now();
        if (report.done || now - lastPost >= POST_MS) {
          postMessage({ type: 'progress', id, ...report, history });
          history = [];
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
    postMessage({ type: 'result', id, result, seconds: (performance.now() - t0) / 1000 });
  } catch (e) {
    fail(id, e);
  } finally {
    solver?.free();
    if (current === job) current = null;
  }
}

function initialCoefficients(full) {
  const ic = full.initial_condition;
  if (!ic) return null;
  return ic.coefficients ? Float64Array.from(ic.coefficients) : projectSamples(Float64Array.from(ic.samples), full.modes);
}

function runSimulation({ id, scenario, knownIc, guidance, worstCaseIc, gridPoints = 101, profilePoints = 201 }) {
  const t0 = performance.now();
  try {
    const full = JSON.parse(validateScenario(scenario));
    const given = initialCoefficients(full);
    const worst = Float64Array.from(worstCaseIc);
    const z0 = knownIc && given ? given : worst;
    const simulation = simulate(scenario, Float64Array.from(guidance), z0, gridPoints);
    const parked = parkedCost(scenario, Boolean(knownIc && given));
    postMessage({
      type: 'simulated',
      id,
      simulation,
      worstProfile: Array.from(fieldProfile(worst, profilePoints)),
      givenProfile: given ? Array.from(fieldProfile(given, profilePoints)) : null,
      parked,
      seconds: (performance.now() - t0) / 1000,
    });
  } catch (e) {
    fail(id, e);
  }
}

self.onmessage = async ({ data }) => {
  if (!(await ready)) return;
  switch (data?.type) {
    case 'validate':
      validate(data);
      break;
    case 'solve':
      solve(data);
      break;
    case 'cancel':
      if (current && current.id === data.id) current.cancelled = true;
      break;
    case 'simulate':
      runSimulation(data);
      break;
    default:
      postMessage({ type: 'error', id: data?.id ?? null, message: `unknown message type ${data?.type}`, fatal: false });
  }
};
