// The solver worker: owns the wasm module and at most one running Solver, and answers
// messages. Every number the page shows is computed here. Scenarios travel as JSON text.
//
// In:  {type: 'module', module}               first: the solver's WebAssembly.Module, compiled
//                                               once by the page for itself and every worker
//      {type: 'validate', id, scenario, knownIc}
//      {type: 'solve', id, scenario, knownIc, multistart, warmStart?, first?, stride?, loop?}
//                                               loop: false leaves out the closed loop (the
//                                               page asks another worker, 'simulate')
//      {type: 'cancel', id}
//      {type: 'simulate', id, scenario, knownIc, guidance, worstCaseIc, gridPoints?, profilePoints?}
//                                               (the points default to a result's: the
//                                               library's sampling for the dimension)
//      {type: 'estimate', id, solve}               the error bars of solve `solve`'s best: the
//                                                   last solve's Solver is kept for them until
//                                                   the next solve starts
//      Tasks, which run beside a solve (all are sliced, so they share the worker with it and
//      stop between two slices when cancelled):
//      {type: 'optimize', id, scenario, knownIc, multistart, warmStart?}   one whole solve
//      {type: 'placement', id, scenario, knownIc}     the best stationary placement
//      {type: 'compare', id, scenario}                one point of Fig. 1, the library's
//                                                     SweepPoint (as the CLI's sweep)
// Out: {type: 'ready', version, schema, started, posted}   schema: the library's scenarioSchema();
//                                               started, posted: when this script started and
//                                               when it was ready (timeOrigin + now, ms)
//      {type: 'valid', id, scenario}            the scenario with its defaults filled in
//      {type: 'invalid', id, error}             the library's {path, got, allowed, message}
//      {type: 'progress', id, run, label, iteration, cost, best_cost, finished, starts, done,
//                         trajectory, history}   at most one per POST_MS, and always the last;
//                                               history = [run, label, iteration, cost] of
//                                               every step since the previous post, run
//                                               numbered in the whole multistart
//      {type: 'result', id, result, simulation, worstProfile, givenProfile, parked, seconds, loopSeconds, posted}
//                                               this share's result and the closed loop of its
//                                               best, its snapshots flat Float64Arrays whose
//                                               buffers are transferred, not copied
//                                               (snapshots.js); the Solver keeps its scenario; without
//                                               the loop's four fields when loop is false;
//                                               loopSeconds the closed loop's share of seconds); its
//                                               error bars are asked for apart ('estimate')
//      {type: 'cancelled', id}
//      {type: 'estimated', id, estimate}         estimate: the library's {cost, time, modes,
//                                               refined_modes}, or null when `solve` is no
//                                               longer the last solve
//      {type: 'simulated', id, simulation, worstProfile, givenProfile, parked, seconds, posted}
//                                               posted: when it was sent (timeOrigin + now, ms)
//      {type: 'task-progress', id, phase, finished, starts}   at most one per 100 ms (for
//                                               placement: phase 'placement', evaluations,
//                                               sweep, actuator, axis (0: x, 1: y), cost)
//      {type: 'optimized', id, result, seconds}
//      {type: 'placed', id, placement, seconds}
//      {type: 'compared', id, ap, p1, parked, seconds}   ap, p1: solve results
//      {type: 'error', id, message, fatal}      fatal: a wasm trap; this worker must be replaced.
//                                               id is null when the module failed to load.

import init, {
  Placement,
  Solver,
  SweepPoint,
  closedLoopOf,
  scenarioSchema,
  validateScenario,
  version,
} from './pkg/diffusion_guidance.js';
import { snapshotBuffers } from './snapshots.js';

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

// When a message is posted, on the clock the page shares (performance.timeOrigin differs by
// thread): the page tells from it how long the message took to reach it (pool.js).
const stamp = () => performance.timeOrigin + performance.now();
const started = stamp();

const errorMessage = (e) => (e instanceof Error ? e.message : String(e));
// After a trap the module's memory may be inconsistent (a panic aborts mid-update).
const isTrap = (e) => e instanceof WebAssembly.RuntimeError;

function fail(id, e) {
  postMessage({ type: 'error', id, message: errorMessage(e), fatal: isTrap(e) });
}

let current = null; // {id, cancelled}
let trail = null; // what the last solve's optimum offers a re-solve from it (Solver.trail)
// The last finished solve, {id, solver}: its error bars are asked for apart from its result
// ('estimate'), once the page has shown it and no other solve is due (not during a drag).
let finished = null;
function dropFinished() {
  finished?.solver.free();
  finished = null;
}

// The page compiles the wasm once and sends the module (pool.js): one compile and one
// tier-up to optimised code for all workers, not one per worker, while the page opens.
let receiveModule;
const moduleSent = new Promise((resolve) => {
  receiveModule = resolve;
});
const ready = moduleSent.then((module) => init({ module_or_path: module })).then(
  () => {
    postMessage({ type: 'ready', version: version(), schema: scenarioSchema(), started, posted: stamp() });
    return true;
  },
  (e) => {
    postMessage({ type: 'error', id: null, message: `could not load the solver: ${errorMessage(e)}`, fatal: true });
    return false;
  },
);

function validate({ id, scenario, knownIc = false }) {
  try {
    const v = validateScenario(scenario, Boolean(knownIc));
    postMessage(v.error ? { type: 'invalid', id, error: v.error } : { type: 'valid', id, scenario: v.scenario });
  } catch (e) {
    fail(id, e);
  }
}

async function solve({ id, scenario, knownIc = false, multistart = true, warmStart, first, stride, loop: withLoop = true }) {
  const job = { id, cancelled: false };
  if (current) current.cancelled = true; // a new solve replaces the running one
  current = job;
  dropFinished();
  const t0 = performance.now();
  let solver;
  try {
    const warm = warmStart ? Float64Array.from(warmStart) : undefined;
    solver = new Solver(scenario, Boolean(knownIc), Boolean(multistart), warm, first, stride);
    // A re-solve from the optimum this worker found last follows it (the library's Trail).
    const followed = Boolean(trail && warm && solver.follow(trail));
    let lastPost = -Infinity;
    let history = [];
    for (;;) {
      const sliceEnd = performance.now() + SLICE_MS;
      let report;
      do {
        report = solver.step();
        history.push([report.run, report.label, report.iteration, report.cost]);
        const now = performance.now();
        if (report.done || now - lastPost >= POST_MS) {
          postMessage({ type: 'progress', id, ...report, trajectory: solver.trajectory(), history });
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
    const result = solver.result();
    trail?.free();
    trail = solver.trail() ?? null;
    const solvedAt = performance.now();
    const loop = withLoop ? solver.closedLoop() : {};
    const loopSeconds = (performance.now() - solvedAt) / 1000;
    postMessage({ type: 'result', id, result, ...loop, followed, seconds: (performance.now() - t0) / 1000, loopSeconds, posted: stamp() }, snapshotBuffers(loop));
    finished = { id, solver };
    solver = null;
  } catch (e) {
    fail(id, e);
  } finally {
    solver?.free();
    if (current === job) current = null;
  }
}

function estimate({ id, solve: of }) {
  try {
    postMessage({ type: 'estimated', id, estimate: finished?.id === of ? finished.solver.errorEstimate() : null });
  } catch (e) {
    fail(id, e);
  }
}

// The library's closed loop of a guidance, as a result's (Solver.closedLoop): one parse.
function runSimulation({ id, scenario, knownIc, guidance, worstCaseIc, gridPoints, profilePoints }) {
  const t0 = performance.now();
  try {
    const loop = closedLoopOf(scenario, Boolean(knownIc), Float64Array.from(guidance), Float64Array.from(worstCaseIc), gridPoints, profilePoints);
    postMessage({ type: 'simulated', id, ...loop, seconds: (performance.now() - t0) / 1000, posted: stamp() }, snapshotBuffers(loop));
  } catch (e) {
    fail(id, e);
  }
}

// ---------------------------------------------------------------- tasks

const TASK_POST_MS = 100;
const tasks = new Map(); // id -> {cancelled}

class Cancelled extends Error {}

// Runs a stepper (a Solver, Placement or SweepPoint: `step()` returns a report with `done`,
// `result()` the answer) to the end in slices, yielding between them, and frees it; throws Cancelled
// when the task was cancelled meanwhile. `describe(report)` is the progress message's content.
async function drive(stepper, task, describe) {
  try {
    let lastPost = -Infinity;
    for (;;) {
      const sliceEnd = performance.now() + SLICE_MS;
      let report;
      do {
        report = stepper.step();
      } while (!report.done && performance.now() < sliceEnd);
      const now = performance.now();
      if (report.done || now - lastPost >= TASK_POST_MS) {
        postMessage({ type: 'task-progress', id: task.id, ...describe(report) });
        lastPost = now;
      }
      if (report.done) return stepper.result();
      await nextTask();
      if (task.cancelled) throw new Cancelled();
    }
  } finally {
    stepper.free();
  }
}

// The best stationary placement, one cost evaluation per step.
const place = (task, scenario, knownIc) =>
  drive(new Placement(scenario, Boolean(knownIc)), task, ({ evaluations, sweep, actuator, axis, best_total: cost }) => ({
    phase: 'placement',
    evaluations,
    sweep,
    actuator,
    axis,
    cost,
  }));

function optimizeOnce(task, scenario, knownIc, multistart, warmStart) {
  const warm = warmStart ? Float64Array.from(warmStart) : undefined;
  const solver = new Solver(scenario, Boolean(knownIc), Boolean(multistart), warm);
  return drive(solver, task, (r) => ({ phase: 'solve', finished: r.finished, starts: r.starts, cost: r.best_cost ?? r.cost }));
}

async function runTask(data) {
  const task = { id: data.id, cancelled: false };
  tasks.set(task.id, task);
  const t0 = performance.now();
  const seconds = () => (performance.now() - t0) / 1000;
  try {
    switch (data.type) {
      case 'optimize': {
        const result = await optimizeOnce(task, data.scenario, data.knownIc, data.multistart ?? true, data.warmStart);
        postMessage({ type: 'optimized', id: task.id, result, seconds: seconds() });
        break;
      }
      case 'placement': {
        const placement = await place(task, data.scenario, data.knownIc);
        postMessage({ type: 'placed', id: task.id, placement, seconds: seconds() });
        break;
      }
      case 'compare': {
        const describe = ({ phase, finished, starts, cost }) => ({ phase, finished, starts, cost });
        const { ap, p1, parked } = await drive(new SweepPoint(data.scenario), task, describe);
        postMessage({ type: 'compared', id: task.id, ap, p1, parked, seconds: seconds() });
        break;
      }
      default:
    }
  } catch (e) {
    if (e instanceof Cancelled) postMessage({ type: 'cancelled', id: task.id });
    else fail(task.id, e);
  } finally {
    tasks.delete(task.id);
  }
}

self.onmessage = async ({ data }) => {
  if (data?.type === 'module') return receiveModule(data.module);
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
      if (tasks.has(data.id)) tasks.get(data.id).cancelled = true;
      break;
    case 'optimize':
    case 'placement':
    case 'compare':
      runTask(data);
      break;
    case 'simulate':
      runSimulation(data);
      break;
    case 'estimate':
      estimate(data);
      break;
    default:
      postMessage({ type: 'error', id: data?.id ?? null, message: `unknown message type ${data?.type}`, fatal: false });
  }
};
