// The page's side of the worker protocol (see worker.js): a pool of solver workers.
// A cold multistart is shared out (worker w of W runs starts w, w + W, …) and the results are
// merged; a warm re-solve and a simulation go to one worker, and a validation is done here
// (by a worker if this thread's module is not ready). A worker that
// dies (an uncaught error, or a wasm trap it reports) is replaced, and whoever was waiting on
// it is told.

import init, { mergeResults, validateScenario } from './pkg/diffusion_guidance.js';

const WORKER_URL = './worker.js';
const WASM_URL = new URL('./pkg/diffusion_guidance_bg.wasm', import.meta.url);

// The solver compiled once, for the page and every worker (a WebAssembly.Module is sent to a
// worker without a copy, and its optimised code is shared). A server that does not send
// application/wasm (compileStreaming refuses the response) gets the bytes compiled instead.
async function compileSolver() {
  try {
    return await WebAssembly.compileStreaming(fetch(WASM_URL));
  } catch (e) {
    if (!(e instanceof TypeError)) throw e;
    const response = await fetch(WASM_URL);
    if (!response.ok) throw new Error(`${WASM_URL.pathname}: ${response.status} ${response.statusText}`);
    return WebAssembly.compile(await response.arrayBuffer());
  }
}

/**
 * @param {number} size  number of workers
 * @param {(event: {type: 'restarted' | 'failed', message: string, interrupted: boolean}) => void} onRestart
 *        told when a worker was replaced (or could not be); `interrupted` when a solve it was
 *        running has failed (that solve's error handler has been told first)
 * @param {(status: {workers: number, ready: number, tasks: number}) => void} [onStatus]
 *        told when a worker becomes ready or dies and when a task starts or ends: how many
 *        workers are ready, and how many tasks they are running (a cancelled task counts
 *        until its worker has acknowledged the cancel)
 * @returns the pool: {ready, version, schema (the library's scenarioSchema(), once ready), size,
 *          validate, solve, estimate, cancel, simulate, task, busy, status (what onStatus is told)}
 */
export function createPool(size, onRestart, onStatus = () => {}) {
  // What boot.js started (the compile, the workers, the first solve), when it started as many
  // workers as this pool has.
  const boot = globalThis.dgBoot?.size === size ? globalThis.dgBoot : null;
  // Its compiled module serves any pool size; its workers only a pool of their number.
  const bootCompiled = globalThis.dgBoot?.compiled;
  if (globalThis.dgBoot && !boot) for (const b of globalThis.dgBoot.workers) b.worker.terminate();
  delete globalThis.dgBoot;
  let nextId = boot?.nextId ?? 1;
  const slots = [];
  let job = null; // the running solve: {id, parts, handlers, ...}
  let shown = null; // the part that holds the last merged result's best (its worker keeps its Solver)
  const waiting = new Map(); // id -> {slot, resolve, reject, progress?} for requests and tasks

  let resolveReady;
  let rejectReady;
  const workersReady = new Promise((resolve, reject) => {
    resolveReady = resolve;
    rejectReady = reject;
  });
  const compiled = bootCompiled ?? compileSolver();
  compiled.catch((e) => rejectReady(new Error(`could not load the solver: ${e.message}`)));
  // The module here merges the workers' shares (mergeResults) and validates the editor's
  // scenarios (validateScenario, bounded work: 0.06 ms on the paper example, where a round trip
  // to a worker took 7–11 ms of every edit's latency).
  let local = false; // whether this thread's module is ready (and has not trapped)
  const localReady = compiled
    .then((module) => init({ module_or_path: module }))
    .then(() => {
      local = true;
    });
  const ready = Promise.all([workersReady, localReady]).then(([version]) => version);
  const pool = { ready, version: null, schema: null, size };
  pool.status = () => {
    let tasks = 0;
    for (const w of waiting.values()) if (w.task) tasks += 1;
    return { workers: size, ready: slots.filter((s) => s.ready).length, tasks };
  };
  const report = () => onStatus(pool.status());

  // A new worker, or (`booted`) one boot.js started and sent the module: the events it held
  // are handled now, in order, after this slot's own.
  function spawn(index, failures = 0, booted = null) {
    const worker = booted?.worker ?? new Worker(WORKER_URL, { type: 'module' });
    const slot = { index, worker, ready: false, failures };
    slots[index] = slot;
    if (booted && job?.early) job.parts[index].slot = slot; // its share of the first solve
    const onMessage = ({ data }) => receive(slot, data);
    const onError = (event) => {
      event.preventDefault();
      die(slot, event.message || 'the worker stopped');
    };
    const onMessageError = () => die(slot, 'a message from the worker could not be read');
    worker.onmessage = onMessage;
    worker.onerror = onError;
    worker.onmessageerror = onMessageError;
    if (booted) {
      for (const event of booted.held) {
        if (slots[index] !== slot) break; // it died meanwhile
        ({ message: onMessage, error: onError, messageerror: onMessageError })[event.type](event);
      }
    } else {
      compiled.then((module) => worker.postMessage({ type: 'module', module }), () => {});
    }
    return slot;
  }

  // Replaces a dead worker; the solve or request it was serving fails with `message`
  // (`reported`: it has already been told). A worker that keeps dying before it is ready is
  // not replaced again.
  function die(slot, message, reported = false) {
    if (slots[slot.index] !== slot) return; // already replaced
    slot.worker.terminate();
    for (const [id, w] of waiting) {
      if (w.slot === slot) {
        waiting.delete(id);
        w.reject(new Error(message));
      }
    }
    const running = Boolean(job && job.parts.some((p) => p.slot === slot && !p.finished));
    const interrupted = reported || running;
    if (running) {
      const failed = job;
      job = null;
      cancelParts(failed);
      if (!failed.cancelling) failed.handlers.error?.({ message, crashed: true });
      else failed.handlers.cancelled?.();
    }
    const failures = slot.ready ? 0 : slot.failures + 1;
    slot.ready = false;
    if (pool.version === null) {
      report();
      rejectReady(new Error(message));
      return;
    }
    if (failures > 3) {
      report();
      onRestart({ type: 'failed', message, interrupted });
      return;
    }
    spawn(slot.index, failures);
    report();
    onRestart({ type: 'restarted', message, interrupted });
  }

  function receive(slot, data) {
    // How long a result or closed loop took to come from the worker (worker.js `posted`): the
    // copy of the message and its wait in this thread's queue.
    if (data.posted !== undefined) data.transfer = performance.timeOrigin + performance.now() - data.posted;
    if (data.type === 'ready') {
      // Where the opening's time goes, for tools (tests/e2e/bench.mjs --open): each worker's
      // start and readiness on this page's clock.
      const at = (t) => ({ startTime: Math.max(0, t - performance.timeOrigin) });
      performance.mark(`worker-${slot.index}-started`, at(data.started));
      performance.mark(`worker-${slot.index}-ready`, at(data.posted));
      slot.ready = true;
      pool.version = data.version;
      pool.schema = data.schema;
      slot.failures = 0;
      report();
      if (slots.every((s) => s.ready)) resolveReady(data.version);
      return;
    }
    if (data.type === 'error' && data.fatal) {
      // Answer the request first (so its message is the one shown), then replace the worker.
      die(slot, data.message, routeError(data));
      return;
    }
    if (data.type === 'error' && data.id == null) {
      rejectReady(new Error(data.message));
      return;
    }
    const w = waiting.get(data.id);
    if (w) {
      if (data.type === 'task-progress') {
        w.progress?.(data);
        return;
      }
      waiting.delete(data.id);
      if (w.task) report();
      if (data.type === 'error') w.reject(new Error(data.message));
      else if (data.type === 'cancelled') w.reject(cancelledError());
      else w.resolve(data);
      return;
    }
    if (!job) return;
    const part = job.parts.find((p) => p.id === data.id);
    if (part) onPart(job, part, data);
  }

  // Fails the request or solve that a fatal error belongs to; true when it was a solve (whose
  // error handler tells the user; a failed request leaves that to the restart notice).
  function routeError(data) {
    const w = waiting.get(data.id);
    if (w) {
      waiting.delete(data.id);
      if (w.task) report();
      w.reject(new Error(data.message));
      return false;
    }
    const part = job?.parts.find((p) => p.id === data.id);
    if (part) onPart(job, part, { ...data, crashed: true });
    return Boolean(part);
  }

  function onPart(j, part, data) {
    switch (data.type) {
      case 'progress':
        part.report = data;
        if (!j.cancelling) j.handlers.progress?.(summarise(j), part.index, data);
        break;
      case 'result':
      case 'cancelled':
        if (data.posted !== undefined) performance.mark(`worker-${part.index}-result`, { startTime: Math.max(0, data.posted - performance.timeOrigin) });
        part.finished = true;
        if (data.type === 'result') part.result = data;
        if (j.parts.every((p) => p.finished)) {
          job = null;
          if (j.cancelling) j.handlers.cancelled?.();
          else if (local) merged(j);
          else localReady.then(() => merged(j), () => {}); // boot.js's first solve, done before this thread's module
        }
        break;
      case 'error':
        job = null;
        cancelParts(j);
        j.handlers.error?.({ message: data.message, crashed: Boolean(data.crashed) });
        break;
      default:
    }
  }

  // Progress over all parts: starts done and in all, the best finished cost, and the running
  // start with the lowest current cost (whose trajectory the page shows).
  function summarise(j) {
    let finished = 0;
    let starts = 0;
    let best = null;
    let leader = null;
    for (const p of j.parts) {
      const r = p.report;
      if (!r) continue;
      finished += r.finished;
      starts += r.starts;
      if (r.best_cost != null && (best === null || r.best_cost < best)) best = r.best_cost;
      if (!r.done && (leader === null || r.cost < leader.cost)) leader = r;
    }
    const known = j.parts.filter((p) => p.report).length;
    return {
      finished,
      starts: known === j.parts.length ? starts : null,
      bestCost: best,
      leader: leader ?? j.parts.map((p) => p.report).find(Boolean),
      running: j.parts.filter((p) => p.report && !p.report.done).map((p) => p.report),
      workers: j.parts.length,
    };
  }

  // The library merges the shares (runs back in start order, the minima told apart again);
  // the closed loop is the one the share holding the best chained onto its result.
  function merged(j) {
    let m;
    try {
      m = mergeResults(j.parts.map((p) => p.result.result));
    } catch (e) {
      j.handlers.error?.({ message: e instanceof Error ? e.message : String(e), crashed: false });
      return;
    }
    const best = j.parts[m.part];
    const { simulation, worstProfile, givenProfile, parked, followed } = best.result;
    shown = best;
    const result = { best: m.best, minima: m.minima, runs: m.runs, gapSmall: m.gap_small, workers: j.parts.length, followed: Boolean(followed) };
    // Where a result's time went, for tools: the best share's solve and closed loop in its
    // worker (seconds) and the closed loop's message from the worker (ms).
    const r = best.result;
    const timing = { solve: r.seconds - (r.loopSeconds ?? 0), loop: r.loopSeconds ?? 0, transfer: r.transfer };
    const seconds = (performance.now() - j.t0) / 1000;
    if (!j.deferLoop) {
      j.handlers.result?.({ ...result, sim: simulation, worstProfile, givenProfile, parked, timing }, seconds);
      return;
    }
    // The closed loop on another worker, while this one can take the next re-solve.
    j.handlers.solved?.(result);
    const other = slots.find((s) => s !== best.slot && s.ready) ?? best.slot;
    const { scenario, knownIc } = j.args;
    request(other, { type: 'simulate', scenario, knownIc, guidance: m.best.guidance.flat(), worstCaseIc: m.best.worst_case_ic }).then(
      (loop) =>
        j.handlers.result?.(
          { ...result, sim: loop.simulation, worstProfile: loop.worstProfile, givenProfile: loop.givenProfile, parked: loop.parked, timing: { ...timing, loop: loop.seconds, transfer: loop.transfer } },
          seconds,
        ),
      (e) => j.handlers.error?.({ message: e.message, crashed: false }),
    );
  }

  function cancelParts(j) {
    for (const p of j.parts) {
      if (!p.finished) p.slot.worker.postMessage({ type: 'cancel', id: p.id });
    }
  }

  function request(slot, message, extra = {}, id = nextId++) {
    return new Promise((resolve, reject) => {
      waiting.set(id, { slot, resolve, reject, ...extra });
      slot.worker.postMessage({ ...message, id });
    });
  }

  // Requests go to the worker that is not solving, if there is one.
  function freeSlot() {
    const busy = new Set(job ? job.parts.filter((p) => !p.finished).map((p) => p.slot) : []);
    return slots.find((s) => !busy.has(s)) ?? slots[0];
  }

  /**
   * Validates scenario text for a problem (`knownIc`: P1). Resolves to {ok: true, scenario}
   * (complete) or {ok: false, message, error}, `error` the library's {path, got, allowed,
   * message}.
   */
  pool.validate = async (text, knownIc = false) => {
    let reply = null;
    if (local) {
      try {
        const v = validateScenario(text, Boolean(knownIc));
        reply = v.error ? { type: 'invalid', error: v.error } : { type: 'valid', scenario: v.scenario };
      } catch (e) {
        // A trap leaves this thread's module unusable: the workers validate from now on.
        if (e instanceof WebAssembly.RuntimeError) local = false;
      }
    }
    reply ??= await request(freeSlot(), { type: 'validate', scenario: text, knownIc });
    return reply.type === 'valid' ? { ok: true, scenario: reply.scenario } : { ok: false, message: reply.error.message, error: reply.error };
  };

  // Whether two scenario texts are the same complete scenario (this thread's module fills in
  // the defaults).
  function sameScenario(a, b) {
    if (!local) return false;
    try {
      const [x, y] = [a, b].map((text) => validateScenario(text, false));
      return !x.error && !y.error && JSON.stringify(x.scenario) === JSON.stringify(y.scenario);
    } catch {
      return false;
    }
  }

  /**
   * Starts a solve, replacing any running one. `workers` > 1 shares a multistart.
   * handlers: progress(summary, worker, report), result(merged, seconds), cancelled(),
   * error({message, crashed}); merged = {best, minima, runs, gapSmall, workers, sim,
   * worstProfile, givenProfile, parked, timing}, timing = {solve, loop (s, in the workers),
   * transfer (ms, the closed loop's message)}. With `deferLoop` (a single-start solve), the solving
   * worker leaves out the closed loop: `solved(merged without those four)` comes first, and
   * `result` once another worker has simulated the best guidance, so that the next re-solve
   * can start meanwhile. The solve is no longer running once `solved` has come.
   */
  pool.solve = ({ scenario, knownIc, multistart, warmStart, workers = 1, deferLoop = false }, handlers) => {
    const count = multistart ? Math.max(1, Math.min(workers, slots.length)) : 1;
    if (early) {
      const j = early;
      early = null;
      if (multistart && !warmStart && count === j.parts.length && Boolean(knownIc) === j.early.knownIc && sameScenario(scenario, j.early.scenario)) {
        // boot.js's first solve is this one: its handlers are told what it has reported.
        j.handlers = handlers;
        j.args = { scenario, knownIc };
        queueMicrotask(() => {
          for (const [name, args] of j.early.calls) handlers[name]?.(...args);
        });
        return j;
      }
    }
    if (job) {
      // A replaced solve reports nothing more; its workers stop at their next slice.
      cancelParts(job);
      job = null;
    }
    shown = null; // the workers let go of the last solve's Solvers now
    const j = { handlers, parts: [], t0: performance.now(), deferLoop: deferLoop && count === 1, args: { scenario, knownIc } };
    for (let w = 0; w < count; w++) {
      const part = { id: nextId++, index: w, slot: slots[w], finished: false, report: null, result: null };
      j.parts.push(part);
      part.slot.worker.postMessage({
        type: 'solve',
        id: part.id,
        scenario,
        knownIc,
        multistart,
        warmStart,
        first: count > 1 ? w : undefined,
        stride: count > 1 ? count : undefined,
        loop: !j.deferLoop,
      });
    }
    job = j;
    return j;
  };

  /**
   * The error bars of the last solve's merged result (the library's {cost, time, modes,
   * refined_modes}), from the worker that kept its best's Solver; resolves to null once
   * another solve has started.
   */
  pool.estimate = async () => {
    const part = shown;
    if (!part || slots[part.slot.index] !== part.slot) return null;
    const reply = await request(part.slot, { type: 'estimate', solve: part.id });
    return reply.estimate;
  };

  /** Cancels the running solve; its `cancelled` handler runs once every worker has stopped. */
  pool.cancel = () => {
    if (!job || job.cancelling) return false;
    job.cancelling = true;
    cancelParts(job);
    return true;
  };

  // Tasks go to the worker with the fewest tasks running, the solve's workers counting one more.
  function quietSlot() {
    const load = new Map(slots.map((s) => [s, 0]));
    for (const w of waiting.values()) if (w.task && load.has(w.slot)) load.set(w.slot, load.get(w.slot) + 1);
    if (job) for (const p of job.parts) if (!p.finished && load.has(p.slot)) load.set(p.slot, load.get(p.slot) + 1);
    return slots.reduce((a, b) => (load.get(b) < load.get(a) ? b : a));
  }

  /**
   * Runs a task (worker.js: 'optimize', 'placement' or 'compare') beside any solve.
   * Returns {promise, cancel}: the promise resolves to the worker's answer and rejects with
   * an error whose `cancelled` is true once `cancel()` has stopped it; `progress(message)`
   * gets its 'task-progress' messages.
   */
  pool.task = (message, progress) => {
    const slot = quietSlot();
    const id = nextId++;
    const promise = request(slot, message, { progress, task: true }, id);
    report();
    const cancel = () => {
      if (waiting.has(id)) slot.worker.postMessage({ type: 'cancel', id });
    };
    return { promise, cancel };
  };

  /** Resolves to the 'simulated' message. */
  pool.simulate = (args) => request(freeSlot(), { type: 'simulate', ...args });

  pool.busy = () => job !== null;

  // boot.js's first solve is a running solve from the start: what it reports is kept (its
  // handlers below record the calls) until pool.solve is asked for the same solve, which takes
  // it over and is told what it missed; any other solve replaces it.
  let early = null; // boot.js's first solve, until pool.solve is first called
  if (boot?.early) {
    const calls = [];
    const record = (name) => (...args) => calls.push([name, args]);
    job = {
      early: { scenario: boot.early.scenario, knownIc: boot.early.knownIc, calls },
      handlers: { progress: record('progress'), result: record('result'), cancelled: record('cancelled'), error: record('error') },
      parts: boot.early.ids.map((id, w) => ({ id, index: w, slot: null, finished: false, report: null, result: null })), // slots: spawn
      get t0() {
        return boot.early.t0;
      },
      deferLoop: false,
      args: { scenario: boot.early.scenario, knownIc: boot.early.knownIc },
    };
    early = job;
  }
  for (let i = 0; i < size; i++) spawn(i, 0, boot?.workers[i]);
  return pool;
}

/** The error a cancelled task rejects with. */
export function cancelledError() {
  const e = new Error('cancelled');
  e.cancelled = true;
  return e;
}
