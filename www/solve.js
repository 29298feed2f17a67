// The solve state machine: the editor's edits go to the worker pool (validate, then a warm or
// cold solve whose result carries its closed loop); what comes back is put in the store
// (app.js): `result`, and while a solve runs `live`, `history` and `bestCost`. The store's
// `state` is one of loading, ready (before the first solve), solving, done, cancelled,
// invalid, error, failed; `pending` marks an edit whose solve has not started yet
// (debounced, or being validated): `state` is still the previous solve's until then.

import { warmStartFits } from './pkg/diffusion_guidance.js'; // initialised by pool.js before the first solve
import { FOLLOW_QUIET_MS } from './app.js';
import { chartsHeld } from './chart.js';
import { $, duration, sig, status } from './format.js';
import { libraryMessage, startLabel, t } from './i18n.js';
import { draftFromScenario, scenarioFromDraft } from './scenario.js';

const DEBOUNCE_MS = 150;
const PROGRESS_DRAW_MS = 100;

/** Adds to `app` loadScenario, requestSolve, debounce, throttle, cancelSolve, setState, setProgress. */
export function setupSolve(app) {
  const { store, editor } = app;
  const ui = { solve: $('solve'), cancel: $('cancel'), progress: $('progress') };
  const setProgress = (text, kind) => status(ui.progress, text, kind);

  function setState(state) {
    ui.solve.disabled = state === 'loading' || state === 'failed';
    ui.cancel.disabled = state !== 'solving';
    store.set({ state });
  }

  // An edit is pending while its debounce timer runs, while a loaded scenario (preset, link,
  // JSON box, file) is validated, or while an edit is validated; recomputed from those three.
  let validatingLoads = 0;
  let validatingEdit = false;
  let timer = 0;
  function setPending() {
    store.set({ pending: Boolean(timer) || followUp || validatingLoads > 0 || validatingEdit });
  }

  function debounce() {
    clearTimeout(timer);
    timer = setTimeout(() => requestSolve(), DEBOUNCE_MS);
    setPending();
  }
  // While dragging: a re-solve as soon as the last one has its optimum (so the path follows
  // the hand as fast as results arrive, and none is replaced half-way), and one when the drag
  // ends. During the drag a warm re-solve's closed loop is simulated on another worker
  // (pool.solve's deferLoop), so the next re-solve runs while it is, and its result is shown
  // after it. A single edit keeps the loop on the solving worker: the hand-over cost a
  // round trip and a colder worker (10 – 25 ms against 6 – 8 ms for the loop).
  let followUp = false;
  function throttle() {
    if ((current && !current.solved) || validatingEdit) {
      followUp = true;
      setPending();
    } else {
      requestSolve();
    }
  }

  // Loads scenario text into the editor (after validating it) and solves it.
  async function loadScenario(text, knownIc, { cold = false, errorAt = null } = {}) {
    validatingLoads += 1;
    setPending();
    const v = await app.pool.validate(text, knownIc).catch(() => null);
    validatingLoads -= 1;
    setPending(); // requestSolve below marks its own validation
    if (!v) return false;
    if (!v.ok) {
      if (errorAt) {
        errorAt.textContent = libraryMessage(v.message);
        errorAt.hidden = false;
      } else {
        editor.showError(v.error);
      }
      return false;
    }
    editor.setDraft(draftFromScenario(v.scenario));
    editor.knownIc = knownIc;
    store.set({ starts: editor.starts(), selected: 0 });
    requestSolve({ cold });
    return true;
  }

  let editSeq = 0; // the newest edit; older validations are dropped
  let solveSeq = 0;
  let current = null; // the solve in flight: {seq, key, scenario, text, knownIc, warm, t0}

  /**
   * Validates the draft and solves it: warm-started from the shown optimum when the library
   * says it fits (`warmStartFits`: the same problem and guidance shape) and `cold` is not
   * asked for, else a multistart over the workers.
   */
  async function requestSolve({ cold = false } = {}) {
    clearTimeout(timer);
    timer = 0;
    followUp = false;
    const seq = ++editSeq;
    validatingEdit = true; // until this edit has a state of its own (below, or a newer edit's)
    setPending();
    const text = app.scenarioText();
    const knownIc = editor.knownIc;
    const t0 = performance.now();
    let v;
    try {
      v = await app.pool.validate(text, knownIc);
    } catch {
      if (seq === editSeq) {
        validatingEdit = false;
        setPending();
      }
      return; // the worker died; the pool has said so
    }
    if (seq !== editSeq) return;
    // Each branch below sets the state or keeps the one that holds; an edit typed meanwhile
    // is still pending (its debounce timer is running).
    validatingEdit = false;
    setPending();
    if (!v.ok) {
      editor.showError(v.error);
      if (current) {
        app.pool.cancel();
        current = null;
      }
      store.set({ live: null });
      setState('invalid');
      setProgress(t('solve.invalid', { message: libraryMessage(v.message) }), 'error');
      return;
    }
    editor.clearErrors();
    const complete = v.scenario;
    const key = JSON.stringify([complete, knownIc]);
    // Each validated edit is told, the same scenario again too: links.js writes the link back
    // over a refused one.
    store.set({ edit: { seq, key, complete, knownIc } });
    if (!cold && current?.key === key) return; // already being solved
    // the newest optimum: a solve whose closed loop is still being simulated, else the shown one
    const shown = current?.solved ? current : store.get().result;
    if (!cold && !current && shown?.key === key) {
      setState('done');
      return;
    }
    const warm = !cold && shown != null && warmStartFits(JSON.stringify(shown.scenario), shown.knownIc, JSON.stringify(complete), knownIc);
    startSolve({ key, scenario: complete, text, knownIc, warmStart: warm ? shown.best.guidance.flat() : null, t0 });
  }

  function startSolve({ key, scenario, text, knownIc, warmStart, t0 }) {
    clearTimeout(estimateTimer);
    const rec = { seq: ++solveSeq, key, scenario, text, knownIc, warm: Boolean(warmStart), t0, count: 0, history: new Map(), bestCost: null, live: null };
    const W = app.workers;
    current = rec;
    store.set({ history: rec.history, bestCost: null, live: null });
    ui.progress.dataset.count = '0';
    delete ui.progress.dataset.starts;
    setState('solving');
    performance.mark('solve-sent'); // for tests/e2e/bench.mjs: where the time to a first result goes
    setProgress(rec.warm ? t('solve.warm') : t(W === 1 ? 'solve.multistart.one' : 'solve.multistart.other', { n: W }));
    // A solve that ended without a result: the previous result stays.
    const ended = (state, text, kind) => {
      current = null;
      followUp = false;
      setPending();
      store.set({ live: null });
      setState(state);
      setProgress(text, kind);
    };
    app.pool.solve(
      { scenario: text, knownIc, multistart: !rec.warm, warmStart: warmStart ?? undefined, workers: W, deferLoop: rec.warm && W > 1 && store.get().following },
      {
        solved: (merged) => onSolved(rec, merged),
        progress: (summary, worker, report) => current === rec && onProgress(rec, summary, report),
        result: (merged, seconds) => onResult(rec, merged, seconds),
        cancelled: () => {
          if (current !== rec) return;
          const s = rec.summary;
          ended('cancelled', s ? t('solve.cancelled.after', { finished: s.finished, starts: s.starts ?? '?' }) : t('solve.cancelled'), 'cancelled');
        },
        error: ({ message, crashed }) => {
          if (current !== rec) return;
          if (crashed) {
            ended('error', t('solve.crashed'), 'error');
            app.banner.show(t('solve.crashed.banner', { message }));
          } else {
            // The scenario was validated for its problem first, so no field is to blame here.
            ended('error', t('solve.error', { message: libraryMessage(message) }), 'error');
            app.banner.show(t('solve.failed', { message: libraryMessage(message) }));
          }
        },
      },
    );
  }

  function onProgress(rec, summary, report) {
    rec.count += 1;
    rec.summary = summary;
    ui.progress.dataset.count = String(rec.count);
    if (summary.starts != null) ui.progress.dataset.starts = String(summary.starts);
    let added = false;
    for (const [start, label, iteration, cost] of report.history) {
      let series = rec.history.get(label);
      if (!series) {
        series = { start, points: [] };
        rec.history.set(label, series);
        added = true;
      }
      series.points.push([iteration, cost]);
    }
    // Legend and colours in start order, whichever worker reported first.
    if (added) rec.history = new Map([...rec.history].sort((a, b) => a[1].start - b[1].start));
    rec.bestCost = summary.bestCost;
    if (summary.leader) rec.live = { trajectory: summary.leader.trajectory, horizon: rec.scenario.horizon, dimension: rec.scenario.dimension };
    showProgress(rec);
  }

  // The progress line and what it moves in the store (so the views it moves redraw) change at
  // most every PROGRESS_DRAW_MS: the workers post up to 60 reports a second each, and
  // redrawing at that rate kept the main thread busy for most of a multistart, taking a core
  // from the two workers. Each change is a new Map: the store tells a change by identity.
  // While the page opens (its charts wait for the first result, chart.js) a solve's progress
  // is not shown either: each line of it laid the whole page out again (20-40 ms of the main
  // thread, while the workers solve for the first result).
  let progressTimer = 0;
  function showProgress(rec) {
    if (progressTimer || chartsHeld()) return;
    progressTimer = setTimeout(() => {
      progressTimer = 0;
      if (current !== rec) return;
      const summary = rec.summary;
      const lead = summary.leader;
      if (rec.warm) {
        setProgress(t('solve.warm.progress', { iteration: lead.iteration, cost: sig(lead.cost, 8) }));
      } else {
        const best = summary.bestCost == null ? '' : t('solve.progress.best', { cost: sig(summary.bestCost, 8) });
        const running = summary.running.map((r) => t('solve.progress.start', { label: startLabel(r.label), iteration: r.iteration, cost: sig(r.cost, 6) })).join('; ');
        setProgress(t('solve.progress', { finished: summary.finished, starts: summary.starts ?? '…', best, running: running ? t('solve.progress.running', { running }) : '' }));
      }
      store.set({ history: new Map(rec.history), bestCost: rec.bestCost, live: rec.live });
    }, PROGRESS_DRAW_MS);
  }

  // A warm re-solve has its optimum; its closed loop follows (onResult). The drag's next
  // re-solve starts from this optimum now.
  function onSolved(rec, merged) {
    rec.solved = true;
    rec.best = merged.best;
    if (current === rec && followUp) requestSolve();
  }

  function onResult(rec, merged, seconds) {
    const latency = (performance.now() - rec.t0) / 1000;
    const { seq, key, scenario, knownIc, warm } = rec;
    const result = { seq, key, scenario, knownIc, warm, seconds, latency, ...merged };
    // The last progress is drawn with the result (a pending progress tick then draws nothing).
    // A deferred loop's result may come after the next solve has started: its progress stays.
    store.set({ result, estimate: null, ...(current === rec ? { live: null, history: new Map(rec.history), bestCost: rec.bestCost } : {}) });
    performance.mark('result-shown');
    if (current === rec) {
      current = null;
      setState('done');
      const all = merged.runs.reduce((n, run) => n + run.iterations, 0);
      const how = rec.warm
        ? t(merged.followed ? 'solve.how.warm.curvature' : 'solve.how.warm')
        : t(merged.workers === 1 ? 'solve.how.starts.one' : 'solve.how.starts.other', { starts: merged.runs.length, n: merged.workers });
      setProgress(t('solve.done', { time: duration(seconds), how, iterations: all }), 'done');
      if (followUp) requestSolve(); // the drag has moved on meanwhile: no error bars for this one
      else if (store.get().following) estimateWhenStill(result);
      else estimate(result);
    }
  }

  // During a drag a result's error bars wait FOLLOW_QUIET_MS for a newer solve: otherwise the
  // drag's next re-solve would wait for them on the solving worker.
  let estimateTimer = 0;
  function estimateWhenStill(r) {
    clearTimeout(estimateTimer);
    estimateTimer = setTimeout(() => {
      if (!current && store.get().result === r) estimate(r);
    }, FOLLOW_QUIET_MS);
  }

  // The shown result's error bars come after it (they cost about a third of a warm re-solve):
  // the store's `estimate` {result, value, error}, unless another result is shown by then. A
  // failed estimate is told as its message (error).
  function estimate(r) {
    app.pool.estimate().then(
      (e) => {
        if (store.get().result !== r || e == null) return;
        store.set({ estimate: { result: r, value: e, error: null } });
      },
      (err) => {
        if (store.get().result !== r) return;
        store.set({ estimate: { result: r, value: null, error: err.message } });
      },
    );
  }

  function cancelSolve() {
    if (!current) return;
    app.pool.cancel();
    setProgress('Cancelling…');
  }
  ui.solve.addEventListener('click', () => requestSolve({ cold: true }));
  ui.cancel.addEventListener('click', cancelSolve);

  Object.assign(app, { loadScenario, requestSolve, debounce, throttle, cancelSolve, setState, setProgress });
  app.scenarioText = () => JSON.stringify(scenarioFromDraft(editor.draft));
}
