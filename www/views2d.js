// The views of a 2D result (the square [0, 1]²), drawn on the 1D views' canvases when the
// shown result's `dimension` is 2 (views.js hands over to these):
//
//   field     z(x, y, t) at the player's time as a heatmap (sim.field_2d, a flat Float64Array
//             of field_2d_shape [frame k, row y, column x]: snapshots.js),
//             each actuator's path over the square, its footprint square at that time, and
//             the starts as drag handles (model.starts as [x, y])
//   controls  uᵢ(t) over the horizon with the player's time (the 1D profile has no 2D twin)
//   initial   the worst-case z₀(x, y) (worstProfile, a square grid row by row from y = 0)
//
// A guidance row and a trajectory row hold m·2 numbers, actuator-major (x₁, y₁, x₂, y₂, …).

import { t } from './i18n.js';
import { absMaxOf, fieldRows, frameCount } from './snapshots.js';
import { ACTUATOR_COLOURS, axes, clipTo, colourBar, drawDetailed, heatmap, legend, message, polyline, scale, ticks, track, zeroLine } from './chart.js';

const colour = (i) => ACTUATOR_COLOURS[i % ACTUATOR_COLOURS.length];
const SUB = '₀₁₂₃₄₅₆₇₈₉';
export const sub = (n) => String(n).replace(/\d/g, (d) => SUB[d]);
export const HANDLE_RADIUS = 7;
const BAR = 74; // room right of the square for the colour bar and its labels

/** Whether the editor's scenario is on the square (its starts are [x, y]). */
export const isSquare = (model) => Array.isArray(model.starts[0]);
/** The shown result when it is on the square, else null. */
export const squareResult = (model) => (model.result?.scenario.dimension === 2 ? model.result : null);


/** The largest |v| over arrays of numbers (1 when all are 0). */
export const absMax = (arrays) => {
  let max = 0;
  for (const a of arrays) for (const v of a) max = Math.max(max, Math.abs(v));
  return max || 1;
};

/**
 * The square's rectangle in a canvas of w × h below a legend of height `top`, centred across
 * with room for the axis on the left and the colour bar on the right.
 */
export function squareRect(w, h, top) {
  const left = 56;
  const side = Math.max(10, Math.min(w - left - BAR, h - top - 44));
  return { x: Math.max(left, Math.round((w - side - BAR + left) / 2)), y: top, w: side, h: side };
}

/** The square's axes (x, y in [0, 1]) on `rect`; returns the scales {x, y}. */
export function squareAxes(ctx, rect, theme, grid) {
  const x = scale(0, 1, rect.x, rect.x + rect.w);
  const y = scale(0, 1, rect.y + rect.h, rect.y);
  axes(ctx, rect, theme, { x, y, xTicks: ticks(0, 1, 5), yTicks: ticks(0, 1, 5), xLabel: 'x', yLabel: 'y', grid, yTickPad: 6, yLabelX: rect.x - 44 });
  return { x, y };
}

function dot(ctx, px, py, fill, theme, ring) {
  ctx.save();
  ctx.fillStyle = fill;
  ctx.strokeStyle = theme.panel;
  ctx.lineWidth = 2;
  ctx.beginPath();
  ctx.arc(px, py, HANDLE_RADIUS, 0, 2 * Math.PI);
  ctx.fill();
  ctx.stroke();
  if (ring) {
    ctx.strokeStyle = theme.ink;
    ctx.lineWidth = 1.5;
    ctx.beginPath();
    ctx.arc(px, py, HANDLE_RADIUS + 3, 0, 2 * Math.PI);
    ctx.stroke();
  }
  ctx.restore();
}

/** Each actuator's path through the trajectory rows (x, y per actuator), with a halo unless dashed. */
export function paths(ctx, rows, x, y, theme, { dashed = false } = {}) {
  if (!rows?.length) return;
  const m = rows[0].length / 2;
  ctx.save();
  ctx.lineJoin = 'round';
  for (let i = 0; i < m; i++) {
    const xs = rows.map((r) => r[2 * i]);
    const ys = rows.map((r) => r[2 * i + 1]);
    track(ctx, xs, ys, x, y, { colour: colour(i), dashed, halo: !dashed, theme });
  }
  ctx.restore();
}

/** A field on the square flattened row by row from y = 0 (a profile of the library's) as rows. */
export function profileRows(profile) {
  const n = Math.round(Math.sqrt(profile.length));
  return Array.from({ length: n }, (_, j) => profile.slice(j * n, (j + 1) * n));
}

/**
 * An image from chart.js `heatmap` stretched over the square `rect`, and its colour bar for
 * ±max labelled `label` on the right.
 */
export function squareMap(ctx, rect, theme, image, max, label) {
  drawDetailed(ctx, image, rect);
  colourBar(ctx, { x: rect.x + rect.w + 14, y: rect.y + 14, w: 12, h: rect.h - 14 }, theme, -max, max, label);
}

/** The field view on the square; sets view.handles = {rect, x, y, square: true}. */
export function createSquareField() {
  let cache = null; // {sim, max, frames: Map k -> image}
  return function draw(ctx, w, h, theme, model, view) {
    const r = squareResult(model);
    const m = r?.scenario.actuators.length ?? model.starts.length;
    const items = [];
    for (let i = 0; i < m; i++) items.push({ label: t('legend.path-footprint', { xi: `ξ${sub(i + 1)}(t)` }), colour: colour(i) });
    const lg = legend(ctx, theme, items, w - 60);
    const rect = squareRect(w, h, 10 + lg.height + 6);
    const sim = r?.sim;
    if (sim?.field_2d && cache?.sim !== sim) cache = { sim, max: absMaxOf(sim.field_2d), frames: new Map() };
    const k = sim ? Math.min(model.time, frameCount(sim.field_2d_shape) - 1) : 0;
    if (sim?.field_2d) {
      if (!cache.frames.has(k)) cache.frames.set(k, heatmap(fieldRows(sim, k), cache.max));
      squareMap(ctx, rect, theme, cache.frames.get(k), cache.max, 'z');
    }
    const { x, y } = squareAxes(ctx, rect, theme, !sim);
    view.handles = { rect, x, y, square: true };
    canvas2dData(view.canvas, rect);
    lg.draw(rect.x, 8);
    clipTo(ctx, rect, HANDLE_RADIUS + 4);
    if (r) {
      paths(ctx, r.best.trajectory, x, y, theme);
      const row = r.best.trajectory[Math.min(k, r.best.trajectory.length - 1)];
      r.scenario.actuators.forEach((a, i) => {
        const [cx, cy] = [row[2 * i], row[2 * i + 1]];
        const [x0, x1] = [Math.max(0, cx - a.half_width), Math.min(1, cx + a.half_width)];
        const [y0, y1] = [Math.max(0, cy - a.half_width), Math.min(1, cy + a.half_width)];
        ctx.save();
        ctx.strokeStyle = colour(i);
        ctx.fillStyle = colour(i);
        ctx.lineWidth = 2;
        if (x1 > x0 && y1 > y0) {
          const bw = Math.max(3, x(x1) - x(x0));
          const bh = Math.max(3, y(y0) - y(y1));
          const bx = (x(x0) + x(x1)) / 2 - bw / 2;
          const by = (y(y0) + y(y1)) / 2 - bh / 2;
          ctx.globalAlpha = 0.3;
          ctx.fillRect(bx, by, bw, bh);
          ctx.globalAlpha = 1;
          ctx.strokeRect(bx, by, bw, bh);
        }
        ctx.beginPath();
        ctx.arc(x(cx), y(cy), 3.5, 0, 2 * Math.PI);
        ctx.fill();
        ctx.restore();
      });
    }
    if (model.live?.dimension === 2) paths(ctx, model.live.trajectory, x, y, theme, { dashed: true });
    model.starts.forEach((s, i) => {
      if (!Array.isArray(s) || !s.every(Number.isFinite)) return;
      const [sx, sy] = s.map((v) => Math.min(1, Math.max(0, v)));
      dot(ctx, x(sx), y(sy), colour(i), theme, i === model.selected);
    });
    ctx.restore();
    if (!sim) {
      message(ctx, rect, theme, t(model.live ? 'chart.solving' : 'chart.field-after-solve'));
      return null;
    }
    return rect;
  };
}

/** The square's place in CSS pixels (data-square: left, top, side), for tools and tests. */
export function canvas2dData(canvas, rect) {
  canvas.dataset.square = [rect.x, rect.y, rect.w].map((v) => v.toFixed(1)).join(',');
}

/** uᵢ(t) over the horizon (2D's profile panel), the player's time dashed. */
export function drawControls(ctx, w, h, theme, model) {
  const r = model.result;
  const sim = r.sim;
  const m = r.scenario.actuators.length;
  const items = [];
  for (let i = 0; i < m; i++) items.push({ label: `u${sub(i + 1)}(t)`, colour: colour(i) });
  const lg = legend(ctx, theme, items, w - 60);
  const rect = { x: 56, y: 10 + lg.height + 6, w: Math.max(10, w - 56 - 16), h: 0 };
  rect.h = Math.max(10, h - rect.y - 40);
  const horizon = r.scenario.horizon;
  const uMax = absMax(sim.controls) * 1.08;
  const x = scale(0, horizon, rect.x, rect.x + rect.w);
  const y = scale(-uMax, uMax, rect.y + rect.h, rect.y);
  axes(ctx, rect, theme, { x, y, xTicks: ticks(0, horizon, 5), yTicks: ticks(-uMax, uMax, 4), xLabel: t('axis.time'), yLabel: t('axis.control') });
  lg.draw(rect.x, 8);
  clipTo(ctx, rect);
  zeroLine(ctx, rect, y, theme);
  for (let i = 0; i < m; i++) {
    ctx.strokeStyle = colour(i);
    ctx.lineWidth = 2;
    polyline(
      ctx,
      sim.times,
      sim.controls.map((u) => u[i]),
      x,
      y,
    );
  }
  const now = sim.field_times[model.time] ?? 0;
  ctx.strokeStyle = theme.ink;
  ctx.globalAlpha = 0.7;
  ctx.setLineDash([4, 4]);
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(Math.round(x(now)) + 0.5, rect.y);
  ctx.lineTo(Math.round(x(now)) + 0.5, rect.y + rect.h);
  ctx.stroke();
  ctx.restore();
  return rect;
}

/** A ring in each actuator's colour at its start ξᵢ(0) (the scenario's actuators[i].start). */
export function startRings(ctx, scenario, x, y) {
  scenario.actuators.forEach((a, i) => {
    const [sx, sy] = a.start;
    ctx.save();
    ctx.strokeStyle = colour(i);
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(x(sx), y(sy), 5, 0, 2 * Math.PI);
    ctx.stroke();
    ctx.restore();
  });
}

/** The worst-case z₀(x, y) (and the given one for P1, beside it) with the starts. */
export function createSquareInitial() {
  let cache = null; // {profile, image, max}
  const image = (profile) => {
    if (cache?.profile === profile) return cache;
    const max = absMax([profile]);
    cache = { profile, image: heatmap(profileRows(profile), max), max };
    return cache;
  };
  return function draw(ctx, w, h, theme, model) {
    const r = model.result;
    const m = r.scenario.actuators.length;
    const items = [];
    for (let i = 0; i < m; i++) items.push({ label: `ξ${sub(i + 1)}(0)`, colour: colour(i) });
    const lg = legend(ctx, theme, items, w - 60);
    const rect = squareRect(w, h, 10 + lg.height + 6);
    const { image: img, max } = image(r.worstProfile);
    squareMap(ctx, rect, theme, img, max, 'z₀');
    const { x, y } = squareAxes(ctx, rect, theme, false);
    lg.draw(rect.x, 8);
    startRings(ctx, r.scenario, x, y);
    return rect;
  };
}
