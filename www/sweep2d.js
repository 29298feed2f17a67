// Figure 1 on the square (sweep.js, when the editor's scenario is 2D): a point is the start
// (ξ0, η0) on the grid ξ0 × ξ0 typed in the panel, and the charts are heatmaps over the square
// of starts, V(AP) for the first a_IC² (white at its lowest, red at its highest) and the gap
// V(AP) − V(P1) likewise, each cell drawn as its point arrives.

import { axes, diverging, legend, message, scale, ticks } from './chart.js';
import { t } from './i18n.js';

/** A heatmap of `value(row)` over the square of starts for the run's first a_IC². */
export function drawSquareSweep(ctx, w, h, theme, run, value, label) {
  const aic2 = run.aic2[0];
  const lg = legend(ctx, theme, [{ label: t('sweep2d.legend', { label, aic2 }), colour: theme.ink }], w - 60);
  const top = 10 + lg.height + 6;
  const side = Math.max(10, Math.min(w - 60 - 80, h - top - 44));
  const rect = { x: Math.max(60, Math.round((w - side - 80 + 60) / 2)), y: top, w: side, h: side };
  const n = run.xi0.length;
  const cell = n > 1 ? run.xi0[1] - run.xi0[0] : 0.1;
  const [lo0, hi0] = [run.xi0[0] - cell / 2, run.xi0.at(-1) + cell / 2];
  const x = scale(lo0, hi0, rect.x, rect.x + rect.w);
  const y = scale(lo0, hi0, rect.y + rect.h, rect.y);
  const rows = run.rows.filter((r) => r && r.aic2 === aic2);
  const values = rows.map(value);
  const lo = Math.min(...values);
  const hi = Math.max(...values);
  for (const r of rows) {
    const s = hi > lo ? (value(r) - lo) / (hi - lo) : 0.5;
    const [cr, cg, cb] = diverging(s);
    ctx.fillStyle = `rgb(${cr},${cg},${cb})`;
    const px = x(r.xi0 - cell / 2);
    const py = y(r.yi0 + cell / 2);
    ctx.fillRect(px, py, x(r.xi0 + cell / 2) - px + 0.5, y(r.yi0 - cell / 2) - py + 0.5);
  }
  axes(ctx, rect, theme, {
    x,
    y,
    xTicks: ticks(lo0, hi0, 5),
    yTicks: ticks(lo0, hi0, 5),
    xLabel: t('sweep2d.axis.x'),
    yLabel: t('sweep2d.axis.y'),
    grid: rows.length === 0,
    yLabelX: rect.x - 46,
  });
  lg.draw(rect.x, 8);
  if (!rows.length) {
    message(ctx, rect, theme, t('sweep.chart.first'));
    return null;
  }
  // The bar runs from white (the lowest) to red (the highest), as the cells.
  const bar = { x: rect.x + rect.w + 14, y: rect.y + 14, w: 12, h: rect.h - 14 };
  const steps = Math.max(2, Math.round(bar.h));
  for (let i = 0; i < steps; i++) {
    const [cr, cg, cb] = diverging(1 - (i + 0.5) / steps);
    ctx.fillStyle = `rgb(${cr},${cg},${cb})`;
    ctx.fillRect(bar.x, bar.y + (i * bar.h) / steps, bar.w, bar.h / steps + 0.5);
  }
  colourBarLabels(ctx, bar, theme, lo, hi);
  return rect;
}

// Tick labels of the sequential bar (colourBar draws the diverging one).
function colourBarLabels(ctx, bar, theme, lo, hi) {
  ctx.strokeStyle = theme.muted;
  ctx.lineWidth = 1;
  ctx.strokeRect(Math.round(bar.x) + 0.5, Math.round(bar.y) + 0.5, Math.round(bar.w), Math.round(bar.h));
  const y = scale(lo, hi === lo ? lo + 1 : hi, bar.y + bar.h, bar.y);
  ctx.fillStyle = theme.ink;
  ctx.font = theme.type(11);
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  for (const t of hi > lo ? ticks(lo, hi, 4) : [lo]) ctx.fillText(String(Number(t.toPrecision(4))), bar.x + bar.w + 4, y(t));
}
