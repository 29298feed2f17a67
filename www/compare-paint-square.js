// The paint panel's surface on the square (compare-paint.js): z₀(x, y) painted as a heatmap on
// SIDE × SIDE points of [0, 1]² (SIDE the library's painted_side). Press and drag adds a smooth ridge of Gaussian bumps (the
// brush); Shift, the right button or the Subtract toggle takes it away. From the keyboard the
// arrows move the brush and Enter or Space paints there (Shift or `-` subtracts).

import { sampleNorm } from './pkg/diffusion_guidance.js'; // initialised by pool.js before the schema is known
import { ACTUATOR_COLOURS, clipTo, createCanvasView, heatmap, legend } from './chart.js';
import { t } from './i18n.js';
import { sampling } from './scenario.js';
import { HANDLE_RADIUS, absMax, canvas2dData, paths, squareAxes, squareMap, squareRect, startRings, sub } from './views2d.js';

const SIGMA = 0.07; // the brush's standard deviation
const KEY_STEP = 0.05; // the brush's move per arrow key (Shift: 0.2)

// Preset shapes of z₀(x, y), before scaling to ‖z₀‖ ≈ a_IC.
const SHAPES = {
  sine: { label: 'sin πx sin πy', f: (x, y) => Math.sin(Math.PI * x) * Math.sin(Math.PI * y) },
  bump: { label: t('shape2d.bump'), f: (x, y) => Math.exp(-(((x - 0.25) / 0.08) ** 2) - ((y - 0.25) / 0.08) ** 2) },
  step: { label: t('shape2d.step'), f: (x, y) => (x >= 0.6 && x <= 0.9 && y >= 0.6 && y <= 0.9 ? 1 : 0) },
};

const clamp = (v) => Math.min(1, Math.max(0, v));

/**
 * The square on `canvas`. `state()` is the panel's {ap, current}; `changed()` is called when a
 * stroke or a key's bump has been painted. Returns the painter the panel drives (see
 * compare-paint.js).
 */
export function createSquarePainter(canvas, { state, changed }) {
  const SIDE = sampling().painted_side; // points per axis of the painted grid, edges included (rows from y = 0)
  const at = (i) => i / (SIDE - 1);
  const grid = Array.from({ length: SIDE }, () => new Float64Array(SIDE)); // grid[j][i] at (x_i, y_j)
  let aIc = 1;
  let subtract = false; // the Subtract toggle
  let stroke = null; // {pointerId, sign, layer, last}: the ridge so far, added when it ends
  let brush = null; // where the brush is drawn ({x, y}), while the pointer is over the square or a key moved it
  let frame = null; // the last draw's {rect, x, y}
  let image = null; // the heatmap of the values shown, rebuilt when they change

  // One bump of the brush has ‖·‖ ≈ a_IC: ∫ H² exp(−r²/σ²) = H²πσ².
  const height = () => aIc / (SIGMA * Math.sqrt(Math.PI));
  const value = (i, j) => grid[j][i] + (stroke ? stroke.sign * stroke.layer[j * SIDE + i] : 0);
  const values = () => grid.map((row, j) => Array.from(row, (_, i) => value(i, j)));

  // The ridge is the largest bump over its points, so it is as high however fast it is drawn;
  // the edges stay at zero (z = 0 on the boundary).
  function dab(layer, cx, cy) {
    const h = height();
    for (let j = 1; j < SIDE - 1; j++) {
      for (let i = 1; i < SIDE - 1; i++) {
        const r2 = (at(i) - cx) ** 2 + (at(j) - cy) ** 2;
        const k = j * SIDE + i;
        layer[k] = Math.max(layer[k], h * Math.exp(-r2 / (2 * SIGMA * SIGMA)));
      }
    }
  }
  function segment(layer, a, b) {
    const steps = Math.max(1, Math.ceil(Math.hypot(b.x - a.x, b.y - a.y) / (SIGMA / 4)));
    for (let s = 1; s <= steps; s++) dab(layer, a.x + ((b.x - a.x) * s) / steps, a.y + ((b.y - a.y) * s) / steps);
  }
  function commit() {
    for (let j = 0; j < SIDE; j++) for (let i = 0; i < SIDE; i++) grid[j][i] = value(i, j);
    stroke = null;
  }
  const redraw = () => {
    image = null;
    view.invalidate();
  };

  const view = createCanvasView(canvas, (ctx, w, h, theme) => {
    const { ap } = state();
    const m = ap?.scenario.actuators.length ?? 0;
    const items = [];
    for (let i = 0; i < m; i++) items.push({ label: t('legend.ap-path', { xi: `ξ${sub(i + 1)}(t)` }), colour: ACTUATOR_COLOURS[i % ACTUATOR_COLOURS.length], kind: 'dash' });
    const key = legend(ctx, theme, items, w - 60);
    const rect = squareRect(w, h, 10 + key.height + 6);
    if (!image) {
      const shown = values();
      // The colour scale is the painting's, or one bump's height before the first.
      const max = shown.some((row) => row.some((v) => v !== 0)) ? absMax(shown) : height();
      image = { max, canvas: heatmap(shown, max) };
    }
    squareMap(ctx, rect, theme, image.canvas, image.max, 'z₀');
    const { x, y } = squareAxes(ctx, rect, theme, false);
    frame = { rect, x, y };
    canvas2dData(canvas, rect);
    canvas.dataset.subtract = String(subtract);
    key.draw(rect.x, 8);
    clipTo(ctx, rect, HANDLE_RADIUS);
    if (ap) {
      paths(ctx, ap.best.trajectory, x, y, theme, { dashed: true });
      startRings(ctx, ap.scenario, x, y);
    }
    if (brush) {
      // The brush: its 1σ circle, with a minus inside when it subtracts.
      ctx.strokeStyle = theme.ink;
      ctx.lineWidth = 1.25;
      ctx.setLineDash([3, 3]);
      ctx.beginPath();
      ctx.arc(x(brush.x), y(brush.y), x(SIGMA) - x(0), 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
      if (subtract) {
        ctx.beginPath();
        ctx.moveTo(x(brush.x) - 5, y(brush.y));
        ctx.lineTo(x(brush.x) + 5, y(brush.y));
        ctx.stroke();
      }
    }
    ctx.restore();
    return rect;
  });

  const toData = (event) => {
    const box = canvas.getBoundingClientRect();
    return { x: clamp(frame.x.invert(event.clientX - box.left)), y: clamp(frame.y.invert(event.clientY - box.top)) };
  };
  const inside = (event) => {
    const box = canvas.getBoundingClientRect();
    const { rect } = frame;
    const px = event.clientX - box.left;
    const py = event.clientY - box.top;
    return px >= rect.x && px <= rect.x + rect.w && py >= rect.y && py <= rect.y + rect.h;
  };
  canvas.addEventListener('contextmenu', (event) => event.preventDefault());
  canvas.addEventListener('pointerdown', (event) => {
    if ((event.button !== 0 && event.button !== 2) || !frame || stroke || !inside(event)) return;
    const sign = subtract !== (event.shiftKey || event.button === 2) ? -1 : 1;
    const p = toData(event);
    stroke = { pointerId: event.pointerId, sign, layer: new Float64Array(SIDE * SIDE), last: p };
    dab(stroke.layer, p.x, p.y);
    brush = p;
    try {
      canvas.setPointerCapture(event.pointerId);
    } catch {
      // The pointer is already gone; its moves and its release still reach the canvas.
    }
    redraw();
    event.preventDefault();
  });
  canvas.addEventListener('pointermove', (event) => {
    if (!frame) return;
    if (!stroke) {
      brush = event.pointerType === 'mouse' && inside(event) ? toData(event) : null;
      view.invalidate();
      return;
    }
    if (event.pointerId !== stroke.pointerId) return;
    const next = toData(event);
    segment(stroke.layer, stroke.last, next);
    stroke.last = next;
    brush = next;
    redraw();
  });
  canvas.addEventListener('pointerleave', () => {
    if (stroke) return;
    brush = null;
    view.invalidate();
  });
  const endStroke = (event) => {
    if (!stroke || event.pointerId !== stroke.pointerId) return;
    commit();
    if (event.pointerType !== 'mouse') brush = null;
    redraw();
    changed();
  };
  canvas.addEventListener('pointerup', endStroke);
  canvas.addEventListener('pointercancel', endStroke);

  canvas.addEventListener('keydown', (event) => {
    const arrows = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (stroke) return;
    if (arrows[event.key]) {
      const [dx, dy] = arrows[event.key];
      const step = event.shiftKey ? 4 * KEY_STEP : KEY_STEP;
      const b = brush ?? { x: 0.5, y: 0.5 };
      brush = { x: clamp(b.x + dx * step), y: clamp(b.y + dy * step) };
      view.invalidate();
    } else if (event.key === 'Enter' || event.key === ' ' || event.key === '-' || event.key === '+') {
      const b = brush ?? { x: 0.5, y: 0.5 };
      brush = b;
      const away = event.key === '-' || (event.key !== '+' && event.shiftKey);
      stroke = { sign: subtract !== away ? -1 : 1, layer: new Float64Array(SIDE * SIDE) };
      dab(stroke.layer, b.x, b.y);
      commit();
      redraw();
      changed();
    } else {
      return;
    }
    event.preventDefault();
  });
  canvas.addEventListener('blur', () => {
    if (stroke) return;
    brush = null;
    view.invalidate();
  });

  function scaleBy(factor) {
    for (const row of grid) for (let i = 0; i < SIDE; i++) row[i] *= factor;
    redraw();
  }

  return {
    canvas,
    invalidate: view.invalidate,
    setHidden: view.setHidden,
    prompt: t('paint.prompt.2d'),
    shapes: Object.fromEntries(Object.entries(SHAPES).map(([k, s]) => [k, s.label])),
    /** The grid as the scenario's 2D `initial_condition.samples` (rows from y = 0). */
    samples: () => grid.map((row) => Array.from(row)),
    any: () => grid.some((row) => row.some((v) => v !== 0)),
    scaleBy,
    /** Replaces the painting by a preset shape scaled to ‖z₀‖ ≈ a_IC. */
    shape(name) {
      for (let j = 0; j < SIDE; j++) for (let i = 0; i < SIDE; i++) grid[j][i] = j % (SIDE - 1) && i % (SIDE - 1) ? SHAPES[name].f(at(i), at(j)) : 0;
      scaleBy(aIc / sampleNorm(grid.map((row) => Array.from(row))));
    },
    setNorm(norm) {
      if (norm === aIc) return;
      aIc = norm;
      redraw();
    },
    /** The Subtract toggle: whether a plain stroke takes away. */
    setSubtract(on) {
      subtract = on;
      view.invalidate();
    },
  };
}
