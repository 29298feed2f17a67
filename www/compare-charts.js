// The comparison panels' two chart types: a pair of closed loops (‖Z(t)‖ above ξ(t), one
// solid and one dashed, the paper's Fig. 2; on the square, ‖Z(t)‖ beside the paths over it)
// and bars of costs.

import { ACTUATOR_COLOURS, axes, clipTo, createCanvasView, extent, legend, message, polyline, scale, ticks } from './chart.js';
import { sig } from './format.js';
import { t } from './i18n.js';
import { HANDLE_RADIUS, paths, squareAxes, startRings } from './views2d.js';

const actuatorColour = (i) => ACTUATOR_COLOURS[i % ACTUATOR_COLOURS.length];

// A series is told apart by its dash, so that the colours can stay the actuators'.
function strokeSeries(ctx, dashed, colour, xs, ys, x, y) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = dashed ? 1.75 : 2.25;
  ctx.setLineDash(dashed ? [6, 4] : []);
  polyline(ctx, xs, ys, x, y);
}

// On the square (2D): ‖Z(t)‖ with its own time axis, and the square with each series' paths
// (a trajectory row holds x, y per actuator), beside each other on a wide canvas, else one
// above the other.
function drawSquarePair(ctx, w, h, theme, key, data, series, empty) {
  const top = 16 + key.height;
  const left = 56;
  // The layout that gives the square the larger side (the other chart is at least as wide).
  const room = Math.max(100, h - top - 44);
  const across = Math.max(10, Math.min(room, (w - left - 14 - 64) / 2));
  const above = Math.round(room * 0.3);
  const below = Math.max(10, Math.min(w - left - 14, room - above - 52));
  let upper;
  let square;
  if (across >= below) {
    square = { x: w - 14 - across, y: top, w: across, h: across };
    upper = { x: left, y: top, w: Math.max(10, square.x - 64 - left), h: across };
  } else {
    upper = { x: left, y: top, w: Math.max(10, w - left - 14), h: above };
    square = { x: Math.round(left + (w - left - 14 - below) / 2), y: upper.y + above + 52, w: below, h: below };
  }
  const horizon = data.scenario.horizon;
  const x = scale(0, horizon, upper.x, upper.x + upper.w);
  const [, nMax] = extent(series.flatMap((s) => s.sim.norms), { zero: true });
  const yn = scale(0, nMax, upper.y + upper.h, upper.y);
  axes(ctx, upper, theme, { x, y: yn, xTicks: ticks(0, horizon, 4), yTicks: ticks(0, nMax, 3), xLabel: t('axis.time'), yLabel: '‖Z(t)‖' });
  const s2 = squareAxes(ctx, square, theme, true);
  key.draw(left, 8);
  if (!series.length) {
    message(ctx, upper, theme, empty);
    return null;
  }
  ctx.save();
  ctx.lineJoin = 'round';
  for (const s of series) strokeSeries(ctx, s.dashed, theme.ink, s.sim.times, s.sim.norms, x, yn);
  ctx.restore();
  clipTo(ctx, square, HANDLE_RADIUS);
  for (const s of series) paths(ctx, s.trajectory, s2.x, s2.y, theme, { dashed: s.dashed });
  startRings(ctx, data.scenario, s2.x, s2.y);
  ctx.restore();
  return { x: upper.x, y: top, w: square.x + square.w - upper.x, h: Math.max(upper.h, square.y + square.h - top) };
}

/**
 * ‖Z(t)‖ above ξ(t) for closed loops drawn one solid and one dashed (the paper's Fig. 2); on
 * the square, ‖Z(t)‖ and the paths over the square. `get()` returns {scenario, series:
 * [{sim, trajectory}, …]} (series empty: the axes for that scenario, with `empty` said) or
 * null; `labels` name the series.
 */
export function createPairView(canvas, labels, empty, get) {
  return createCanvasView(canvas, (ctx, w, h, theme) => {
    const data = get();
    const series = (data?.series ?? []).map((s, i) => ({ ...s, label: labels[i], dashed: i > 0 }));
    const m = data?.scenario.actuators.length ?? 1;
    const items = series.map((s) => ({ label: s.label, colour: theme.ink, kind: s.dashed ? 'dash' : 'line' }));
    for (let i = 0; m > 1 && i < m; i++) items.push({ label: t('legend.actuator', { n: i + 1 }), colour: actuatorColour(i), kind: 'dot' });
    const key = legend(ctx, theme, items, w - 60);
    // The square's layout wants a taller canvas (style.css).
    canvas.dataset.layout = data?.scenario.dimension === 2 ? 'square' : 'interval';
    if (data?.scenario.dimension === 2) return drawSquarePair(ctx, w, h, theme, key, data, series, empty);
    const left = 56;
    const width = Math.max(10, w - left - 14);
    const top = 16 + key.height;
    const room = Math.max(60, h - top - 54);
    const upper = { x: left, y: top, w: width, h: Math.round(room * 0.45) };
    const lower = { x: left, y: top + upper.h + 14, w: width, h: room - upper.h };
    const horizon = data?.scenario.horizon ?? 1;
    const x = scale(0, horizon, left, left + width);
    const [, nMax] = extent(series.flatMap((s) => s.sim.norms), { zero: true });
    const yn = scale(0, nMax, upper.y + upper.h, upper.y);
    const y = scale(0, 1, lower.y + lower.h, lower.y);
    const tTicks = ticks(0, horizon, 5);
    axes(ctx, upper, theme, { x, y: yn, xTicks: tTicks, yTicks: ticks(0, nMax, 3), yLabel: '‖Z(t)‖', xTickLabels: false });
    axes(ctx, lower, theme, { x, y, xTicks: tTicks, yTicks: ticks(0, 1, 4), xLabel: t('axis.time'), yLabel: t('axis.position-xi') });
    key.draw(left, 8);
    if (!series.length) {
      message(ctx, upper, theme, empty);
      return null;
    }
    ctx.save();
    ctx.lineJoin = 'round';
    for (const s of series) strokeSeries(ctx, s.dashed, theme.ink, s.sim.times, s.sim.norms, x, yn);
    ctx.beginPath();
    ctx.rect(lower.x, lower.y, lower.w, lower.h);
    ctx.clip();
    for (const s of series) {
      const times = s.trajectory.map((_, k) => (horizon * k) / (s.trajectory.length - 1));
      for (let i = 0; i < m; i++) {
        strokeSeries(ctx, s.dashed, actuatorColour(i), times, s.trajectory.map((row) => row[i]), x, y);
      }
    }
    ctx.restore();
    return { x: left, y: upper.y, w: width, h: lower.y + lower.h - upper.y };
  });
}

/**
 * A pair view's data before its closed loops exist: the square's axes for a 2D `scenario`;
 * null (the interval's axes) otherwise.
 */
export const emptyPair = (scenario) => (scenario?.dimension === 2 ? { scenario, series: [] } : null);

/** Bars of `get()` = [{label, value, colour}] from zero, each with its value on top. */
export function createBarView(canvas, get) {
  return createCanvasView(canvas, (ctx, w, h, theme) => {
    const bars = get() ?? [];
    const rect = { x: 56, y: 14, w: Math.max(10, w - 56 - 14), h: Math.max(10, h - 14 - 40) };
    const [, top] = extent(bars.map((b) => b.value), { zero: true, pad: 0.15 });
    const x = scale(0, Math.max(1, bars.length), rect.x, rect.x + rect.w);
    const y = scale(0, top, rect.y + rect.h, rect.y);
    const centres = bars.map((_, i) => i + 0.5);
    axes(ctx, rect, theme, {
      x,
      y,
      xTicks: centres,
      yTicks: ticks(0, top, 4),
      xFormat: (c) => bars[Math.floor(c)].label,
      yLabel: t('axis.cost'),
      grid: false,
    });
    if (!bars.length) return null;
    const half = Math.min(36, (x(1) - x(0)) * 0.3);
    ctx.save();
    ctx.font = theme.type(11);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    bars.forEach((b, i) => {
      const px = x(centres[i]);
      ctx.fillStyle = b.colour;
      ctx.fillRect(px - half, y(b.value), 2 * half, y(0) - y(b.value));
      ctx.fillStyle = theme.ink;
      ctx.fillText(sig(b.value, 4), px, y(b.value) - 3);
    });
    ctx.restore();
    return rect;
  });
}
