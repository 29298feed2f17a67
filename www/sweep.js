// Figure 1 of the paper: V(AP) and V(P1) against the initial position ξ0, one pair of curves
// per a_IC², and the gap V(AP) − V(P1) on its own, magnified axis (as docs/figures/fig1.svg).
// A point is the CLI's `sweep` point, worker.js's 'compare' task: the editor's scenario with
// actuators[0].start = ξ0 and ic_norm_squared = a_IC², AP from the nine starts, then P1 at
// AP's worst-case z₀. The points are queued a_IC² outer and ξ0 inner (the CLI's order) in the
// app's job queue, which keeps app.workers tasks in flight, so each worker solves its own
// point, as the CLI gives each core its own.

import { sweepCsv, sweepGrid, sweepPoints } from './pkg/diffusion_guidance.js'; // initialised by pool.js (start() waits for it)
import { describeCanvas } from './describe.js';
import { download } from './exports.js';
import { SERIES_COLOURS, axes, clipTo, createCanvasView, extent, legend, message, polyline, scale, ticks, zeroLine } from './chart.js';
import { $, byIds, row, sig, status } from './format.js';
import { libraryMessage, readDecimal, t } from './i18n.js';
import { sweepSpec } from './scenario.js';
import { drawSquareSweep } from './sweep2d.js';

// The grid's defaults, bounds and checks, its points and each point's scenario, and the CSV are
// the library's (src/grid.rs, src/csv.rs): the same as the CLI's `sweep --xi0 --aic2`.

/**
 * The sweep's points from the inputs for a scenario of `dimension` (the library's page_grid):
 * {xi0, aic2, points} (a_IC² outer, ξ0 inner), or {error, input}: the message and the input
 * to blame.
 */
function readGrid(ui, dimension) {
  // A single number may be typed with a decimal comma (readDecimal); the a_IC² list is comma separated.
  const one = (input) => readDecimal(input.value).text;
  const read = sweepGrid(one(ui.from), one(ui.to), one(ui.step), ui.aic2.value, dimension);
  return read.error ? { error: libraryMessage(read.error.message), input: ui[read.error.input] } : read.grid;
}


// "8 s", "2 min 05 s".
function clock(seconds) {
  const s = Math.round(seconds);
  return s < 60 ? `${s} s` : `${Math.floor(s / 60)} min ${String(s % 60).padStart(2, '0')} s`;
}

// ---------------------------------------------------------------- the two charts

const colourOf = (run, aic2) => SERIES_COLOURS[run.aic2.indexOf(aic2) % SERIES_COLOURS.length];

// The rows done, per a_IC² in the order typed; within each, ξ0 ascending.
function groups(run) {
  return run.aic2.map((aic2) => ({ aic2, colour: colourOf(run, aic2), rows: run.rows.filter((r) => r?.aic2 === aic2) }));
}

// What both charts share: the legend on top, ξ0 across over the run's grid, `values` up from
// 0, then `paint({rect, x, y})` clipped to the plot. Returns the plot rectangle, or null
// before the first point.
function chart(ctx, w, h, theme, run, { items, values, yLabel }, paint) {
  const lg = legend(ctx, theme, items, w - 60);
  const rect = { x: 60, y: 10 + lg.height + 6, w: Math.max(10, w - 60 - 16), h: 0 };
  rect.h = Math.max(10, h - rect.y - 40);
  const [x0, x1] = extent(run ? [run.xi0[0], run.xi0.at(-1)] : [0.1, 0.9], { pad: 0.03 });
  const x = scale(x0, x1, rect.x, rect.x + rect.w);
  const [lo, hi] = extent(values, { zero: true });
  const y = scale(lo, hi, rect.y + rect.h, rect.y);
  const xTicks = ticks(x0, x1, Math.max(3, Math.round(rect.w / 70)));
  const yTicks = ticks(lo, hi, Math.max(2, Math.round(rect.h / 40)));
  axes(ctx, rect, theme, { x, y, xTicks, yTicks, xLabel: t('sweep.axis.xi0'), yLabel });
  lg.draw(rect.x, 8);
  if (!values.length) {
    message(ctx, rect, theme, t(run ? 'sweep.chart.first' : 'sweep.chart.press'));
    return null;
  }
  clipTo(ctx, rect, 5); // a little beyond the frame, so the marks on it are whole
  paint({ rect, x, y });
  ctx.restore();
  return rect;
}

// A curve through the points with a mark at each (a filled dot, or a hollow square for P1,
// as the CLI's figure), so a lone point shows too.
function curve(ctx, theme, rows, value, { x, y }, colour, { dashed = false, hollow = false } = {}) {
  const xs = rows.map((r) => r.xi0);
  const ys = rows.map(value);
  ctx.save();
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineJoin = 'round';
  ctx.lineWidth = 2;
  ctx.setLineDash(dashed ? [7, 4] : []);
  polyline(ctx, xs, ys, x, y);
  ctx.setLineDash([]);
  ctx.lineWidth = 1.4;
  for (let i = 0; i < xs.length; i++) {
    ctx.beginPath();
    if (hollow) {
      ctx.rect(x(xs[i]) - 3, y(ys[i]) - 3, 6, 6);
      ctx.fillStyle = theme.panel;
      ctx.fill();
      ctx.stroke();
    } else {
      ctx.arc(x(xs[i]), y(ys[i]), 3.2, 0, 2 * Math.PI);
      ctx.fill();
    }
  }
  ctx.restore();
}

const gapOf = (r) => r.v_ap - r.v_p1;

function createCostsView(canvas, shown) {
  return createCanvasView(canvas, (ctx, w, h, theme) => {
    const run = shown();
    if (run?.two) return drawSquareSweep(ctx, w, h, theme, run, (r) => r.v_ap, 'V(AP)');
    const gs = run ? groups(run) : [];
    const items = gs.flatMap((g) => [
      { label: `V(AP), a_IC² = ${g.aic2}`, colour: g.colour },
      { label: `V(P1), a_IC² = ${g.aic2}`, colour: g.colour, kind: 'dash' },
    ]);
    const values = gs.flatMap((g) => g.rows.flatMap((r) => [r.v_ap, r.v_p1]));
    return chart(ctx, w, h, theme, run, { items, values, yLabel: t('sweep.axis.cost') }, (f) => {
      for (const g of gs) {
        curve(ctx, theme, g.rows, (r) => r.v_ap, f, g.colour);
        curve(ctx, theme, g.rows, (r) => r.v_p1, f, g.colour, { dashed: true, hollow: true });
      }
    });
  });
}

function createGapView(canvas, shown) {
  return createCanvasView(canvas, (ctx, w, h, theme) => {
    const run = shown();
    if (run?.two) return drawSquareSweep(ctx, w, h, theme, run, gapOf, 'V(AP) − V(P1)');
    const gs = run ? groups(run) : [];
    const items = gs.map((g) => ({ label: `a_IC² = ${g.aic2}`, colour: g.colour }));
    const values = gs.flatMap((g) => g.rows.map(gapOf));
    return chart(ctx, w, h, theme, run, { items, values, yLabel: 'V(AP) − V(P1)' }, (f) => {
      zeroLine(ctx, f.rect, f.y, theme);
      for (const g of gs) curve(ctx, theme, g.rows, gapOf, f, g.colour);
    });
  });
}

// ---------------------------------------------------------------- the panel

/** Wires the Figure 1 panel of index.html to the page (see app.js). */
export function setupSweep(app) {
  const ui = byIds('sweep', 'grid from to step aic2 error run cancel csv progress');
  ui.rows = document.querySelector('#sweep-table tbody');
  // The run in progress or the last one, whose points the charts and the table show:
  // {xi0, aic2, points, labels, scenarios (by point), rows (by point, null until done), inFlight, done, t0,
  //  stopping, cancelled, failure}
  let run = null;
  const views = [createCostsView($('sweep-costs'), () => run), createGapView($('sweep-gap'), () => run)];

  // The library's default grid in the inputs, and its size in the progress line.
  app.formatKnown.then(() => {
    const spec = sweepSpec();
    ui.from.value = String(spec.from);
    ui.to.value = String(spec.to);
    ui.step.value = String(spec.step);
    ui.aic2.value = spec.aic2.join(', ');
    const { points } = readGrid(ui, 1);
    ui.progress.textContent = t('sweep.intro', { max: spec.max_points, points: points.length });
  });

  function setState(state, text) {
    ui.progress.dataset.state = state;
    status(ui.progress, text, { done: 'done', cancelled: 'cancelled', error: 'error', invalid: 'error' }[state]);
    const busy = state === 'running' || state === 'cancelling' || state === 'checking';
    ui.run.disabled = busy;
    ui.grid.disabled = busy;
    ui.cancel.disabled = state !== 'running';
  }

  function clearInputError() {
    ui.error.hidden = true;
    ui.error.textContent = '';
    for (const input of ui.grid.querySelectorAll('[aria-invalid]')) input.removeAttribute('aria-invalid');
  }

  // A refusal: of the grid (with its input marked), the editor's scenario, the solver.
  function refuse(message) {
    ui.error.textContent = message;
    ui.error.hidden = false;
    setState('invalid', t('sweep.not-run'));
  }

  // A grid the library refuses: its message, its input marked.
  function refuseGrid({ error, input }) {
    refuse(error);
    input.setAttribute('aria-invalid', 'true');
  }

  async function start() {
    clearInputError();
    try {
      await app.pool.ready;
    } catch (e) {
      refuse(t('sweep.no-solver', { message: e.message }));
      return;
    }
    // The grid's own errors first, before the scenario is asked for.
    const line = readGrid(ui, 1);
    if (line.error) return refuseGrid(line);
    setState('checking', t('sweep.checking'));
    let v;
    try {
      v = await app.pool.validate(app.scenarioText());
    } catch (e) {
      refuse(t('sweep.no-solver', { message: e.message }));
      return;
    }
    if (!v.ok) {
      refuse(t('sweep.invalid', { message: libraryMessage(v.message) }));
      return;
    }
    // On the square the starts are the grid ξ0 × ξ0 (the CLI's --xi0 on both axes).
    const two = v.scenario.dimension === 2;
    const grid = two ? readGrid(ui, 2) : line;
    if (grid.error) return refuseGrid(grid);
    // Each point's scenario, by the CLI's rule (one actuator, its start moved, a_IC² set).
    const points = sweepPoints(JSON.stringify(v.scenario), grid.points);
    if (points.error) {
      refuse(t('sweep.scenario-error', { message: libraryMessage(points.error.message) }));
      return;
    }
    run = {
      ...grid,
      two,
      scenarios: points.scenarios,
      rows: grid.points.map(() => null),
      inFlight: new Map(),
      done: 0,
      t0: performance.now(),
      stopping: false,
      cancelled: false,
      failure: null,
    };
    ui.progress.dataset.total = String(grid.points.length);
    ui.progress.dataset.done = '0';
    ui.csv.disabled = true;
    ui.rows.replaceChildren();
    views.forEach((view) => view.invalidate());
    launch(run);
    showRunning(run);
  }

  // Queues every point; the job queue runs app.workers of them (tasks) at a time.
  function launch(r) {
    r.points.forEach((point, index) => {
      const live = { point, label: r.labels[index], phase: 'AP', finished: 0, starts: null, task: null };
      live.task = app.jobs.submit('sweep', { type: 'compare', scenario: r.scenarios[index] }, (message) => {
        Object.assign(live, { phase: message.phase, finished: message.finished, starts: message.starts });
        if (!r.stopping) showRunning(r);
      });
      r.inFlight.set(index, live);
      live.task.promise
        .then(
          (answer) => arrived(r, index, answer),
          (e) => {
            if (!e.cancelled && !r.failure) {
              r.failure = `${r.labels[index]}: ${e.message}`;
              stop(r);
            }
          },
        )
        .finally(() => {
          r.inFlight.delete(index);
          if (r.inFlight.size === 0) finished(r);
          else if (!r.stopping) showRunning(r);
        });
    });
  }

  function arrived(r, index, { ap, p1, parked, seconds }) {
    const { xi0, yi0, aic2 } = r.points[index];
    r.rows[index] = {
      xi0,
      ...(yi0 === undefined ? {} : { yi0 }),
      aic2,
      v_ap: ap.best.cost.total,
      v_p1: p1.best.cost.total,
      v_stationary: parked.total,
      iterations: ap.best.iterations,
      seconds,
    };
    r.done += 1;
    ui.progress.dataset.done = String(r.done);
    ui.csv.disabled = false;
    showRows(r);
    views.forEach((view) => view.invalidate());
  }

  function stop(r) {
    r.stopping = true;
    for (const live of r.inFlight.values()) live.task.cancel();
  }

  function finished(r) {
    const took = clock((performance.now() - r.t0) / 1000);
    const done = t(r.points.length === 1 ? 'sweep.points-of.one' : 'sweep.points-of.other', { done: r.done, points: r.points.length });
    if (r.failure) {
      setState('error', t('sweep.stopped', { done, took, failure: r.failure }));
    } else if (r.cancelled) {
      setState('cancelled', t('sweep.cancelled', { done, took }));
    } else {
      setState('done', t(app.workers === 1 ? 'sweep.done.one' : 'sweep.done.other', { done, took, n: app.workers }));
    }
  }

  // Points done, each running point's phase, and the time: so far and, at the pace so far
  // (a running point counted by its share of starts done, AP and P1 as halves), still to go.
  function showRunning(r) {
    const elapsed = (performance.now() - r.t0) / 1000;
    let share = r.done;
    const running = [];
    for (const { label, phase, finished, starts, task } of r.inFlight.values()) {
      if (!task.started) continue; // still queued
      if (starts) share += ((phase === 'P1' ? 1 : 0) + finished / starts) / 2;
      running.push(t('sweep.running.point', { label, phase, finished, starts: starts ?? '…' }));
    }
    const left = share > 0 ? t('sweep.left', { time: clock((elapsed * (r.points.length - share)) / share) }) : '';
    const now = running.length ? t('sweep.running', { running: running.join('; ') }) : t('sweep.waiting');
    setState('running', t('sweep.progress', { done: r.done, points: r.points.length, elapsed: clock(elapsed), left, now }));
  }

  // Both charts in words: how many points, where V(AP) is lowest, how large the gap gets.
  function describeRun(r) {
    const rows = r?.rows.filter(Boolean) ?? [];
    if (!rows.length) {
      const empty = t(r ? 'sweep.chart.first' : 'sweep.chart.press');
      describeCanvas($('sweep-costs'), empty);
      describeCanvas($('sweep-gap'), empty);
      return;
    }
    const best = rows.reduce((b, p) => (p.v_ap < b.v_ap ? p : b));
    const at = best.yi0 === undefined ? String(best.xi0) : `(${best.xi0}, ${best.yi0})`;
    const gaps = rows.map(gapOf);
    describeCanvas($('sweep-costs'), t('describe.sweep', { done: rows.length, points: r.points.length, min: sig(best.v_ap, 6), at, aic2: best.aic2 }));
    describeCanvas($('sweep-gap'), t('describe.sweep-gap', { min: sig(Math.min(...gaps), 3), max: sig(Math.max(...gaps), 3) }));
  }
  describeRun(null);

  function showRows(r) {
    describeRun(r);
    ui.rows.replaceChildren(
      ...r.rows.filter(Boolean).map((p) =>
        row([
          [p.yi0 === undefined ? String(p.xi0) : `(${p.xi0}, ${p.yi0})`, p.xi0],
          [String(p.aic2), p.aic2],
          [sig(p.v_ap, 10), p.v_ap],
          [sig(p.v_p1, 10), p.v_p1],
          [sig(gapOf(p), 4), gapOf(p)],
          [sig(p.v_stationary, 10), p.v_stationary],
          [String(p.iterations), p.iterations],
          [p.seconds.toFixed(2), p.seconds],
        ]),
      ),
    );
  }

  ui.run.addEventListener('click', start);
  ui.grid.addEventListener('keydown', (event) => {
    if (event.key === 'Enter' && !ui.run.disabled) start();
  });
  ui.grid.addEventListener('input', clearInputError);
  // A number typed with a decimal comma: the note under its input says how it was read.
  for (const input of [ui.from, ui.to, ui.step]) {
    const note = $(`${input.id}-note`);
    input.addEventListener('input', () => {
      const { read } = readDecimal(input.value);
      note.hidden = read === null;
      note.textContent = read === null ? '' : t('input.read-as', { value: String(read) });
    });
  }
  ui.cancel.addEventListener('click', () => {
    if (!run || run.stopping) return;
    run.cancelled = true;
    stop(run);
    setState('cancelling', t('sweep.cancelling', { done: run.done, points: run.points.length }));
  });
  ui.csv.addEventListener('click', () => {
    if (run?.done) download(new Blob([sweepCsv(run.rows.filter(Boolean))], { type: 'text/csv' }), 'sweep.csv');
  });
}
