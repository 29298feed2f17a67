// The five canvas views. Each subscribes to the fields of the page's store (app.js) that it
// draws (DRAWS below), redraws itself when one of them changes, reads the store's state when
// it draws, and returns the rectangle it plotted in. The fields (`model` below is the state):
//
//   model.result    the shown solve: {scenario, knownIc, best, sim, worstProfile, givenProfile, …}
//   model.live      {trajectory, horizon, dimension} of the leading start while a solve runs
//   model.starts    the editor's start positions ξᵢ(0) (drag handles)
//   model.time      the player's index into sim.field_times
//   model.selected  the actuator the keyboard moves
//   model.history   Map label -> {start, points: [[iteration, cost], …]} of the current or
//                   last solve, in start order
//   model.bestCost  the best cost so far

import {
  ACTUATOR_COLOURS,
  SERIES_COLOURS,
  axes,
  clipTo,
  colourBar,
  createCanvasView,
  drawDetailed,
  extent,
  heatmap,
  legend,
  logTicks,
  message,
  polyline,
  track,
  zeroLine,
  rightAxis,
  scale,
  ticks,
} from './chart.js';

import { startLabel, t } from './i18n.js';
import { absMaxOf, frameCount, lineField } from './snapshots.js';
import { createSquareField, createSquareInitial, drawControls, isSquare, squareResult } from './views2d.js';

const SUB = '₀₁₂₃₄₅₆₇₈₉';
const sub = (n) => String(n).replace(/\d/g, (d) => SUB[d]);
const colour = (i) => ACTUATOR_COLOURS[i % ACTUATOR_COLOURS.length];
const HANDLE_RADIUS = 7;
// Left margin of the views with drag handles: the handle sits on the axis, so the tick labels
// move left of it, and the axis label further still.
const HANDLE_LEFT = 64;

function timeMarker(ctx, rect, x, time, theme) {
  ctx.save();
  ctx.strokeStyle = theme.ink;
  ctx.globalAlpha = 0.7;
  ctx.setLineDash([4, 4]);
  ctx.lineWidth = 1;
  const px = Math.round(x(time)) + 0.5;
  ctx.beginPath();
  ctx.moveTo(px, rect.y);
  ctx.lineTo(px, rect.y + rect.h);
  ctx.stroke();
  ctx.restore();
}

// Trajectories ξᵢ(t) through the K + 1 interval boundaries, with a halo so they read on
// any background.
// A 2D row holds (x, y) per actuator (dim 2): x solid, y dashed, in the actuator's colour.
function trajectories(ctx, rows, horizon, x, y, theme, { halo = false, dashed = false, dim = 1 } = {}) {
  if (!rows?.length) return;
  if (dim === 2) {
    for (const axis of [0, 1]) {
      const picked = rows.map((r) => r.filter((_, c) => c % 2 === axis));
      trajectories(ctx, picked, horizon, x, y, theme, { halo, dashed: dashed || axis === 1 });
    }
    return;
  }
  const m = rows[0].length;
  const ts = rows.map((_, k) => (horizon * k) / (rows.length - 1));
  ctx.save();
  ctx.lineJoin = 'round';
  ctx.rect(x(0), y(1), x(horizon) - x(0), y(0) - y(1));
  ctx.clip();
  for (let i = 0; i < m; i++) {
    track(ctx, ts, rows.map((r) => r[i]), x, y, { colour: colour(i), dashed, halo, theme });
  }
  ctx.restore();
}

function handles(ctx, starts, px, y, selected, theme) {
  starts.forEach((xi, i) => {
    if (!Number.isFinite(xi)) return;
    const py = y(Math.min(1, Math.max(0, xi)));
    ctx.save();
    ctx.fillStyle = colour(i);
    ctx.strokeStyle = theme.panel;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(px, py, HANDLE_RADIUS, 0, 2 * Math.PI);
    ctx.fill();
    ctx.stroke();
    if (i === selected) {
      ctx.strokeStyle = theme.ink;
      ctx.lineWidth = 1.5;
      ctx.beginPath();
      ctx.arc(px, py, HANDLE_RADIUS + 3, 0, 2 * Math.PI);
      ctx.stroke();
    }
    ctx.restore();
  });
}

function actuatorLegend(m, extra = []) {
  const items = [];
  for (let i = 0; i < m; i++) items.push({ label: `ξ${sub(i + 1)}(t)`, colour: colour(i) });
  return items.concat(extra);
}

// The store's fields each view draws (a view on the square also draws `live`'s paths). The
// profile (the controls, on the square) draws no start: of `starts` it reads only whether they
// are the square's (isSquare), and is redrawn when that changes, not at each move of a drag.
const DRAWS = {
  map: ['result', 'live', 'starts', 'time', 'selected'],
  profile: ['result', 'time'],
  norms: ['result', 'live', 'starts', 'time', 'selected'],
  initial: ['result', 'starts'],
  cost: ['history', 'bestCost'],
};
// A canvas view (chart.js) of the store's state, redrawn when a field of `keys` changes.
function storeView(canvas, store, keys, draw) {
  const view = createCanvasView(canvas, (ctx, w, h, theme) => draw(ctx, w, h, theme, store.get(), view));
  store.watch(keys, () => view.invalidate());
  return view;
}

const horizonOf = (model) => model.result?.scenario.horizon ?? model.live?.horizon ?? 1;
// The shown result when it is on the interval and the editor is too (a 2D result, or a 2D
// draft, has the square's views: views2d.js).
const lineResult = (model) => (isSquare(model) || model.result?.scenario.dimension === 2 ? null : model.result);

/** (1) z(x, t) under the optimal closed loop, t across and x up, with the trajectories. */
export function createMapView(canvas, store) {
  let cache = null; // {sim, image, max}

  function image(sim) {
    if (cache?.sim === sim) return cache;
    const max = absMaxOf(sim.field);
    // Row j of the image is x = grid[j] (drawn upwards), column k the time step k.
    const [frames, points] = sim.field_shape;
    const off = heatmap(Array.from({ length: points }, (_, j) => Array.from({ length: frames }, (_, k) => sim.field[k * points + j])), max);
    cache = { sim, image: off, max };
    return cache;
  }

  const square = createSquareField();
  return storeView(canvas, store, DRAWS.map, (ctx, w, h, theme, model, view) => {
    if (isSquare(model)) return square(ctx, w, h, theme, model, view);
    const r = lineResult(model);
    const horizon = horizonOf(model);
    const m = r?.scenario.actuators.length ?? model.starts.length;
    const lg = legend(ctx, theme, actuatorLegend(m), w - 60);
    const rect = { x: HANDLE_LEFT, y: 10 + lg.height + 6, w: Math.max(10, w - HANDLE_LEFT - 74), h: 0 };
    rect.h = Math.max(10, h - rect.y - 40);
    const x = scale(0, horizon, rect.x, rect.x + rect.w);
    const y = scale(0, 1, rect.y + rect.h, rect.y);
    view.handles = { rect, x, y, px: x(0) };
    canvas.dataset.handles = [x(0), y(1), y(0) - y(1)].map((v) => v.toFixed(1)).join(',');
    const sim = r?.sim;
    if (sim) {
      const { image: img, max } = image(sim);
      drawDetailed(ctx, img, rect);
      colourBar(ctx, { x: rect.x + rect.w + 14, y: rect.y + 14, w: 12, h: rect.h - 14 }, theme, -max, max, 'z');
    }
    axes(ctx, rect, theme, {
      x,
      y,
      xTicks: ticks(0, horizon, 5),
      yTicks: ticks(0, 1, 4),
      xLabel: t('axis.time'),
      yLabel: t('axis.position-x'),
      grid: !sim,
      yTickPad: HANDLE_RADIUS + 6,
    });
    lg.draw(rect.x, 8);
    if (!sim) {
      message(ctx, rect, theme, t('chart.field-after-solve'));
      handles(ctx, model.starts, x(0), y, model.selected, theme);
      return null;
    }
    trajectories(ctx, r.best.trajectory, horizon, x, y, theme, { halo: true });
    timeMarker(ctx, rect, x, sim.field_times[model.time] ?? 0, theme);
    handles(ctx, model.starts, x(0), y, model.selected, theme);
    return rect;
  });
}

// Index into sim.times nearest to t (the times are equally spaced).
function nearestTime(sim, t) {
  const n = sim.times.length - 1;
  const T = sim.times[n];
  return Math.max(0, Math.min(n, Math.round((t / T) * n)));
}

/** (2) The profile z(x, t) at the player's time, each footprint and control amplitude. */
export function createProfileView(canvas, store) {
  let cache = null; // {sim, zMax, uMax}
  const ranges = (sim) => {
    if (cache?.sim === sim) return cache;
    const zMax = absMaxOf(sim.field);
    let uMax = 0;
    for (const row of sim.controls) for (const v of row) uMax = Math.max(uMax, Math.abs(v));
    cache = { sim, zMax, uMax: uMax || 1 };
    return cache;
  };

  let square = isSquare(store.get());
  store.watch(['starts'], (model) => {
    if (isSquare(model) === square) return;
    square = !square;
    view.invalidate();
  });
  const view = storeView(canvas, store, DRAWS.profile, (ctx, w, h, theme, model) => {
    if (isSquare(model) && squareResult(model)) return drawControls(ctx, w, h, theme, model);
    const r = lineResult(model);
    const sim = r?.sim;
    const items = [
      { label: 'z(x, t)', colour: theme.ink },
      { label: t('legend.footprint'), colour: colour(0), kind: 'band' },
      { label: t('legend.control-right'), colour: colour(0), kind: 'stem' },
    ];
    const lg = legend(ctx, theme, items, w - 60);
    const rect = { x: 52, y: 10 + lg.height + 6, w: Math.max(10, w - 52 - 60), h: 0 };
    rect.h = Math.max(10, h - rect.y - 40);
    const { zMax, uMax } = sim ? ranges(sim) : { zMax: 1, uMax: 1 };
    const x = scale(0, 1, rect.x, rect.x + rect.w);
    const y = scale(-zMax * 1.08, zMax * 1.08, rect.y + rect.h, rect.y);
    const yu = scale(-uMax * 1.08, uMax * 1.08, rect.y + rect.h, rect.y);
    lg.draw(rect.x, 8);
    if (!sim) {
      axes(ctx, rect, theme, { x, y, xTicks: ticks(0, 1, 5), yTicks: ticks(-1, 1, 4), xLabel: t('axis.position-x'), yLabel: 'z' });
      message(ctx, rect, theme, t('chart.profile-after-solve'));
      return null;
    }
    const k = Math.min(model.time, frameCount(sim.field_shape) - 1);
    const now = sim.field_times[k];
    const j = nearestTime(sim, now);
    const acts = r.scenario.actuators;
    // Footprints first, under the curve.
    acts.forEach((a, i) => {
      const xi = r.best.trajectory[k][i];
      const left = x(xi - a.half_width);
      const width = Math.max(2, x(xi + a.half_width) - left);
      ctx.save();
      ctx.fillStyle = colour(i);
      ctx.globalAlpha = 0.28;
      ctx.fillRect(left, rect.y, width, rect.h);
      ctx.restore();
    });
    axes(ctx, rect, theme, {
      x,
      y,
      xTicks: ticks(0, 1, 5),
      yTicks: ticks(-zMax, zMax, 4),
      xLabel: t('axis.position-x'),
      yLabel: 'z(x, t)',
    });
    rightAxis(ctx, rect, theme, yu, ticks(-uMax, uMax, 4), t('axis.control'));
    clipTo(ctx, rect);
    zeroLine(ctx, rect, y, theme);
    ctx.strokeStyle = theme.ink;
    ctx.lineWidth = 2;
    polyline(ctx, sim.grid, lineField(sim, k), x, y);
    acts.forEach((_, i) => {
      const xi = r.best.trajectory[k][i];
      const u = sim.controls[j][i];
      ctx.strokeStyle = colour(i);
      ctx.fillStyle = colour(i);
      ctx.lineWidth = 2.5;
      ctx.beginPath();
      ctx.moveTo(x(xi), yu(0));
      ctx.lineTo(x(xi), yu(u));
      ctx.stroke();
      ctx.beginPath();
      ctx.arc(x(xi), yu(u), 4, 0, 2 * Math.PI);
      ctx.fill();
    });
    ctx.restore();
    return rect;
  });
  return view;
}

/** (3) ‖Z(t)‖ over time above the trajectories ξᵢ(t) (the paper's Fig. 2). */
export function createNormView(canvas, store) {
  return storeView(canvas, store, DRAWS.norms, (ctx, w, h, theme, model, view) => {
    const r = model.result;
    const sim = r?.sim;
    const horizon = horizonOf(model);
    const m = r?.scenario.actuators.length ?? model.starts.length;
    const dim = r?.scenario.dimension;
    const extra = [{ label: '‖Z(t)‖', colour: theme.ink }];
    if (dim === 2) extra.push({ label: t('legend.x-solid-y-dashed'), colour: theme.muted, kind: 'dash' });
    if (model.live) extra.push({ label: t('legend.optimiser-now'), colour: theme.muted, kind: 'dash' });
    const lg = legend(ctx, theme, actuatorLegend(m, extra), w - 60);
    const top = 10 + lg.height + 6;
    const inner = Math.max(40, h - top - 40 - 14);
    const upper = { x: HANDLE_LEFT, y: top, w: Math.max(10, w - HANDLE_LEFT - 16), h: Math.round(inner * 0.42) };
    const lower = { x: upper.x, y: upper.y + upper.h + 14, w: upper.w, h: inner - upper.h };
    const x = scale(0, horizon, upper.x, upper.x + upper.w);
    const [, nMax] = sim ? extent(sim.norms, { zero: true }) : [0, 1];
    const yn = scale(0, nMax, upper.y + upper.h, upper.y);
    const y = scale(0, 1, lower.y + lower.h, lower.y);
    view.handles = { rect: lower, x, y, px: x(0) };
    canvas.dataset.handles = [x(0), y(1), y(0) - y(1)].map((v) => v.toFixed(1)).join(',');
    const xTicks = ticks(0, horizon, 5);
    axes(ctx, upper, theme, { x, y: yn, xTicks, yTicks: ticks(0, nMax, 3), yLabel: '‖Z(t)‖', xTickLabels: false, yTickPad: HANDLE_RADIUS + 6 });
    axes(ctx, lower, theme, { x, y, xTicks, yTicks: ticks(0, 1, 4), xLabel: t('axis.time'), yLabel: t(dim === 2 ? 'axis.position-xi.2d' : 'axis.position-xi'), yTickPad: HANDLE_RADIUS + 6 });
    lg.draw(upper.x, 8);
    if (sim) {
      ctx.save();
      ctx.strokeStyle = theme.ink;
      ctx.lineWidth = 2;
      polyline(ctx, sim.times, sim.norms, x, yn);
      ctx.restore();
      trajectories(ctx, r.best.trajectory, horizon, x, y, theme, { dim });
      const now = sim.field_times[model.time] ?? 0;
      timeMarker(ctx, upper, x, now, theme);
      timeMarker(ctx, lower, x, now, theme);
    } else if (!model.live) {
      message(ctx, upper, theme, t('chart.waiting'));
    }
    if (model.live) {
      ctx.save();
      ctx.globalAlpha = 0.9;
      trajectories(ctx, model.live.trajectory, model.live.horizon, x, y, theme, { dashed: true, dim: model.live.dimension });
      ctx.restore();
    }
    handles(ctx, model.starts, x(0), y, model.selected, theme);
    return sim || model.live ? { x: upper.x, y: upper.y, w: upper.w, h: lower.y + lower.h - upper.y } : null;
  });
}

/** (4) The worst-case initial condition z₀(x) = a_IC vᵀΦ_N(x) (and the given one, for P1). */
export function createInitialView(canvas, store) {
  const square = createSquareInitial();
  return storeView(canvas, store, DRAWS.initial, (ctx, w, h, theme, model) => {
    if (isSquare(model) && squareResult(model)) return square(ctx, w, h, theme, model);
    const r = lineResult(model);
    const showGiven = Boolean(r?.knownIc && r.givenProfile);
    const items = [{ label: t('legend.worst-case'), colour: theme.ink }];
    if (showGiven) items.push({ label: t('legend.given'), colour: SERIES_COLOURS[1] });
    const m = r?.scenario.actuators.length ?? 0;
    for (let i = 0; i < m; i++) items.push({ label: `ξ${sub(i + 1)}(0)`, colour: colour(i), kind: 'dash' });
    const lg = legend(ctx, theme, items, w - 60);
    const rect = { x: 52, y: 10 + lg.height + 6, w: Math.max(10, w - 52 - 16), h: 0 };
    rect.h = Math.max(10, h - rect.y - 40);
    const values = r ? [...r.worstProfile, ...(showGiven ? r.givenProfile : [])] : [-1, 1];
    const [lo, hi] = extent(values, { zero: true });
    const x = scale(0, 1, rect.x, rect.x + rect.w);
    const y = scale(lo, hi, rect.y + rect.h, rect.y);
    axes(ctx, rect, theme, { x, y, xTicks: ticks(0, 1, 5), yTicks: ticks(lo, hi, 4), xLabel: t('axis.position-x'), yLabel: 'z₀(x)' });
    lg.draw(rect.x, 8);
    if (!r) {
      message(ctx, rect, theme, t('chart.waiting'));
      return null;
    }
    const xs = r.worstProfile.map((_, j) => j / (r.worstProfile.length - 1));
    clipTo(ctx, rect);
    r.scenario.actuators.forEach((a, i) => {
      ctx.strokeStyle = colour(i);
      ctx.lineWidth = 1.5;
      ctx.setLineDash([5, 4]);
      ctx.beginPath();
      ctx.moveTo(x(a.start), rect.y);
      ctx.lineTo(x(a.start), rect.y + rect.h);
      ctx.stroke();
    });
    ctx.setLineDash([]);
    zeroLine(ctx, rect, y, theme);
    if (showGiven) {
      ctx.strokeStyle = SERIES_COLOURS[1];
      ctx.lineWidth = 2;
      polyline(ctx, xs, r.givenProfile, x, y);
    }
    ctx.strokeStyle = theme.ink;
    ctx.lineWidth = 2;
    polyline(ctx, xs, r.worstProfile, x, y);
    ctx.restore();
    return rect;
  });
}

/** The optimiser's cost per iteration, one line per start, growing while it runs. */
export function createCostView(canvas, store) {
  const tint = (start) => SERIES_COLOURS[start % SERIES_COLOURS.length];
  return storeView(canvas, store, DRAWS.cost, (ctx, w, h, theme, model) => {
    const series = [...model.history.entries()];
    const items = series.map(([label, s]) => ({ label: startLabel(label), colour: tint(s.start) }));
    if (model.bestCost != null) items.push({ label: t('legend.best-so-far'), colour: theme.ink, kind: 'dash' });
    const lg = legend(ctx, theme, items, w - 60);
    const rect = { x: 56, y: 10 + lg.height + 6, w: Math.max(10, w - 56 - 16), h: 0 };
    rect.h = Math.max(10, h - rect.y - 40);
    let itMax = 1;
    const costs = [];
    for (const [, s] of series) {
      for (const [it, c] of s.points) {
        itMax = Math.max(itMax, it);
        costs.push(c);
      }
    }
    let [lo, hi] = extent(costs, { pad: 0.04 });
    const log = costs.length > 0 && lo > 0 && hi / lo > 20;
    if (log) [lo, hi] = [Math.min(...costs) / 1.1, Math.max(...costs) * 1.1];
    const x = scale(0, itMax, rect.x, rect.x + rect.w);
    const ly = scale(Math.log10(lo), Math.log10(hi), rect.y + rect.h, rect.y);
    const y = log ? (v) => ly(Math.log10(v)) : scale(lo, hi, rect.y + rect.h, rect.y);
    axes(ctx, rect, theme, {
      x,
      y,
      xTicks: ticks(0, itMax, 5),
      yTicks: log ? logTicks(lo, hi) : ticks(lo, hi, 4),
      xLabel: t('axis.iteration'),
      yLabel: t(log ? 'axis.cost.log' : 'axis.cost'),
    });
    lg.draw(rect.x, 8);
    if (!costs.length) {
      message(ctx, rect, theme, t('chart.cost-while-solving'));
      return null;
    }
    clipTo(ctx, rect, 5);
    for (const [, s] of series) {
      ctx.strokeStyle = tint(s.start);
      ctx.fillStyle = tint(s.start);
      ctx.lineWidth = 1.75;
      polyline(
        ctx,
        s.points.map((p) => p[0]),
        s.points.map((p) => p[1]),
        x,
        y,
      );
      // The newest point of each start, so a start with a single point shows too.
      const [it, c] = s.points.at(-1);
      ctx.beginPath();
      ctx.arc(x(it), y(c), 3, 0, 2 * Math.PI);
      ctx.fill();
    }
    if (model.bestCost != null) {
      ctx.strokeStyle = theme.ink;
      ctx.setLineDash([5, 4]);
      ctx.lineWidth = 1;
      const py = Math.round(y(model.bestCost)) + 0.5;
      ctx.beginPath();
      ctx.moveTo(rect.x, py);
      ctx.lineTo(rect.x + rect.w, py);
      ctx.stroke();
    }
    ctx.restore();
    return rect;
  });
}

export { HANDLE_RADIUS };
