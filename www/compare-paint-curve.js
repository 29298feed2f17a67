// The paint panel's surface on the interval (compare-paint.js): z₀(x) drawn as a curve with a
// mouse, pen or finger on the library's painted_points samples of [0, 1] (ends included), over
// AP's worst-case z₀ and, once solved, the projection the solver saw.

import { sampleNorm } from './pkg/diffusion_guidance.js'; // initialised by pool.js before the schema is known
import { SERIES_COLOURS, axes, clipTo, createCanvasView, legend, polyline, scale, ticks, zeroLine } from './chart.js';
import { t } from './i18n.js';
import { sampling } from './scenario.js';

// Preset shapes of z₀(x), before scaling to ‖z₀‖ ≈ a_IC.
const SHAPES = {
  sine: { label: 'sin πx', f: (x) => Math.sin(Math.PI * x) },
  bump: { label: t('page.shape.bump'), f: (x) => Math.exp(-(((x - 0.25) / 0.08) ** 2)) },
  step: { label: t('page.shape.step'), f: (x) => (x >= 0.6 && x <= 0.9 ? 1 : 0) },
};

/**
 * The curve on `canvas`. `state()` is the panel's {ap, current} (current: what was solved for
 * these samples, {coefficients, profile}, or null); `changed()` is called when a stroke ends.
 * Returns the painter the panel drives (see compare-paint.js). Made once the library's format
 * is known (its sample count).
 */
export function createCurvePainter(canvas, { state, changed }) {
  const SAMPLES = sampling().painted_points;
  const gridX = (j) => j / (SAMPLES - 1);
  const samples = new Float64Array(SAMPLES);
  let aIc = 1;
  let yMax = 2; // the drawing range ±yMax: 2·a_IC, or more for a tall shape (strokes stay inside)
  let frame = null; // the last draw's {rect, x, y}

  const view = createCanvasView(canvas, (ctx, w, h, theme) => {
    const { ap, current } = state();
    const items = [{ label: t('legend.painted'), colour: theme.muted }];
    if (current) items.push({ label: t('legend.projected', { n: current.coefficients.length }), colour: SERIES_COLOURS[1] });
    if (ap) items.push({ label: t('legend.ap-worst'), colour: theme.ink, kind: 'dash' });
    const key = legend(ctx, theme, items, w - 60);
    const rect = { x: 52, y: 16 + key.height, w: Math.max(10, w - 52 - 14), h: 0 };
    rect.h = Math.max(10, h - rect.y - 40);
    const x = scale(0, 1, rect.x, rect.x + rect.w);
    const y = scale(-yMax, yMax, rect.y + rect.h, rect.y);
    frame = { rect, x, y };
    canvas.dataset.yRange = `${-yMax},${yMax}`;
    axes(ctx, rect, theme, { x, y, xTicks: ticks(0, 1, 5), yTicks: ticks(-yMax, yMax, 4), xLabel: t('axis.position-x'), yLabel: 'z₀(x)' });
    key.draw(rect.x, 8);
    clipTo(ctx, rect);
    zeroLine(ctx, rect, y, theme);
    ctx.lineJoin = 'round';
    if (ap) {
      ctx.strokeStyle = theme.ink;
      ctx.lineWidth = 1.25;
      ctx.setLineDash([5, 4]);
      polyline(ctx, ap.worstProfile.map((_, j) => j / (ap.worstProfile.length - 1)), ap.worstProfile, x, y);
      ctx.setLineDash([]);
    }
    ctx.strokeStyle = theme.muted;
    ctx.lineWidth = 5;
    ctx.globalAlpha = 0.55;
    polyline(ctx, Array.from(samples, (_, j) => gridX(j)), samples, x, y);
    ctx.globalAlpha = 1;
    if (current) {
      ctx.strokeStyle = SERIES_COLOURS[1];
      ctx.lineWidth = 2;
      polyline(ctx, current.profile.map((_, j) => j / (current.profile.length - 1)), current.profile, x, y);
    }
    ctx.restore();
    return rect;
  });

  // Sets the samples under the segment a → b (data coordinates) by linear interpolation, so a
  // fast stroke whose pointer events are far apart leaves no gap; the ends stay at zero.
  function paintSegment(a, b) {
    const n = SAMPLES - 1;
    const [p, q] = a.x <= b.x ? [a, b] : [b, a];
    let lo = Math.ceil(p.x * n);
    let hi = Math.floor(q.x * n);
    if (lo > hi) lo = hi = Math.round(b.x * n); // within one grid cell
    for (let j = Math.max(1, lo); j <= Math.min(n - 1, hi); j++) {
      const f = q.x > p.x ? (gridX(j) - p.x) / (q.x - p.x) : 1;
      samples[j] = p.y + f * (q.y - p.y);
    }
  }

  let stroke = null; // {pointerId, last}
  const toData = (event) => {
    const box = canvas.getBoundingClientRect();
    const { x, y } = frame;
    return {
      x: Math.min(1, Math.max(0, x.invert(event.clientX - box.left))),
      y: Math.min(yMax, Math.max(-yMax, y.invert(event.clientY - box.top))),
    };
  };
  canvas.addEventListener('pointerdown', (event) => {
    if (event.button !== 0 || !frame || stroke) return;
    stroke = { pointerId: event.pointerId, last: toData(event) };
    paintSegment(stroke.last, stroke.last);
    try {
      canvas.setPointerCapture(event.pointerId);
    } catch {
      // The pointer is already gone; its moves and its release still reach the canvas.
    }
    view.invalidate();
    event.preventDefault();
  });
  canvas.addEventListener('pointermove', (event) => {
    if (!stroke || event.pointerId !== stroke.pointerId) return;
    const next = toData(event);
    paintSegment(stroke.last, next);
    stroke.last = next;
    view.invalidate();
  });
  const endStroke = (event) => {
    if (!stroke || event.pointerId !== stroke.pointerId) return;
    stroke = null;
    changed();
  };
  canvas.addEventListener('pointerup', endStroke);
  canvas.addEventListener('pointercancel', endStroke);

  const fitRange = () => {
    yMax = Math.max(2 * aIc, 1.15 * Math.max(...samples.map(Math.abs)));
  };
  function scaleBy(factor) {
    for (let j = 0; j < SAMPLES; j++) samples[j] *= factor;
    fitRange();
  }

  return {
    canvas,
    invalidate: view.invalidate,
    setHidden: view.setHidden,
    prompt: t('paint.prompt'),
    shapes: Object.fromEntries(Object.entries(SHAPES).map(([k, s]) => [k, s.label])),
    /** The samples as the scenario's `initial_condition.samples`. */
    samples: () => Array.from(samples),
    any: () => samples.some((v) => v !== 0),
    scaleBy,
    /** Replaces the samples by a preset shape scaled to ‖z₀‖ ≈ a_IC. */
    shape(name) {
      for (let j = 1; j < SAMPLES - 1; j++) samples[j] = SHAPES[name].f(gridX(j));
      scaleBy(aIc / sampleNorm(Array.from(samples)));
    },
    setNorm(norm) {
      if (norm === aIc) return;
      aIc = norm;
      fitRange();
    },
  };
}
