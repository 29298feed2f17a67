// Canvas drawing primitives: a device-pixel-ratio-aware canvas that redraws only when asked
// (at most once a frame), scales, ticks, axes, legends, a diverging colour map and its bar;
// and the registry of every chart drawn (`charts`), from which exports.js gives each its PNG
// button.

import { createStore } from './store.js';

export const ACTUATOR_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];
export const SERIES_COLOURS = ['#4e79a7', '#f28e2b', '#e15759', '#76b7b2', '#59a14f', '#edc948', '#b07aa1', '#ff9da7', '#9c755f', '#bab0ac'];

/**
 * The charts on the page, a store (store.js): `views`, every view createCanvasView made, in
 * the order made; `hidden`, a Set of those hidden (a chart for the other dimension). A
 * module that shows or hides a chart calls its view's `setHidden(on)`.
 */
export const charts = createStore({ views: [], hidden: new Set() });

// While the page opens, no chart is drawn: an empty frame (and a solve's progress) drawn then
// took the main thread from the first result, and the workers' cores with it. The frames asked
// for wait until main.js calls drawCharts() (at the first result, when the opening ends
// without one, or after OPENING_MS): those of the charts in the window in the next frame, the
// others in the frame after it.
let waiting = new Set(); // each held chart's `invalidate`; null once drawn

/** Whether the charts are still waiting for drawCharts(). */
export const chartsHeld = () => waiting !== null;

/** Lets the charts draw (see `waiting`). */
export function drawCharts() {
  if (!waiting) return;
  const held = [...waiting];
  waiting = null;
  const later = [];
  for (const invalidate of held) (invalidate.inWindow() ? invalidate() : later.push(invalidate));
  if (later.length) requestAnimationFrame(() => later.forEach((invalidate) => invalidate()));
}

/**
 * Wraps a canvas: `draw(ctx, width, height, theme)` paints it in CSS pixels on a backing
 * store of devicePixelRatio × its CSS size, and returns the plot rectangle it used (or null
 * when it had nothing to show). `invalidate()` schedules one redraw on the next frame;
 * `setHidden(on)` hides or shows the canvas (and tells `charts`). The view is registered in
 * `charts`.
 */
export function createCanvasView(canvas, draw) {
  let frame = 0;
  const view = { canvas, plot: null, invalidate, setHidden };

  function setHidden(on) {
    canvas.hidden = on;
    charts.update(({ hidden }) => {
      if (hidden.has(view) === on) return {};
      const next = new Set(hidden);
      if (on) next.add(view);
      else next.delete(view);
      return { hidden: next };
    });
  }

  function invalidate() {
    if (waiting) waiting.add(invalidate);
    else if (!frame) frame = requestAnimationFrame(render);
  }
  invalidate.inWindow = () => {
    const r = canvas.getBoundingClientRect();
    return r.bottom > 0 && r.top < window.innerHeight && r.width > 0;
  };

  function render() {
    frame = 0;
    const w = canvas.clientWidth;
    const h = canvas.clientHeight;
    if (!w || !h) return; // not laid out (hidden)
    const started = performance.now();
    const dpr = window.devicePixelRatio || 1;
    const bw = Math.round(w * dpr);
    const bh = Math.round(h * dpr);
    if (canvas.width !== bw || canvas.height !== bh) {
      canvas.width = bw;
      canvas.height = bh;
    }
    const ctx = canvas.getContext('2d');
    ctx.setTransform(bw / w, 0, 0, bh / h, 0, 0);
    ctx.clearRect(0, 0, w, h);
    const theme = themeOf(canvas);
    const plot = draw(ctx, w, h, theme);
    view.plot = plot ?? null;
    if (Number.isFinite(theme.smallest)) canvas.dataset.fontMin = String(theme.smallest);
    // For the page tests: where the data is drawn, and how often it was.
    if (plot) {
      canvas.dataset.plot = [plot.x, plot.y, plot.w, plot.h].map((v) => v.toFixed(1)).join(',');
      canvas.dataset.draws = String(Number(canvas.dataset.draws ?? 0) + 1);
    }
    // The script time of all its draws so far (ms), for tools (tests/e2e/bench2d.mjs --drag).
    canvas.dataset.drawMs = (Number(canvas.dataset.drawMs ?? 0) + performance.now() - started).toFixed(3);
  }

  new ResizeObserver(invalidate).observe(canvas);
  watchPixelRatio(invalidate);
  window.matchMedia('(prefers-color-scheme: dark)').addEventListener('change', invalidate);
  invalidate();
  charts.update(({ views, hidden }) => ({ views: [...views, view], hidden: canvas.hidden ? new Set([...hidden, view]) : hidden }));
  return view;
}

// A change of devicePixelRatio (browser zoom, another screen) changes no CSS size.
function watchPixelRatio(callback) {
  const query = window.matchMedia(`(resolution: ${window.devicePixelRatio || 1}dppx)`);
  query.addEventListener(
    'change',
    () => {
      callback();
      watchPixelRatio(callback);
    },
    { once: true },
  );
}

// The canvas's colours and type. `type(px)` is the font for a size given at the normal scale,
// times --chart-text (larger in the projector mode); the smallest size drawn is kept in
// `smallest`, for the canvas's data-font-min.
function themeOf(canvas) {
  const style = getComputedStyle(canvas);
  const v = (name, fallback) => style.getPropertyValue(name).trim() || fallback;
  const scale = Number(v('--chart-text', '1')) || 1;
  const theme = {
    ink: style.color,
    muted: v('--muted', '#5b6576'),
    grid: v('--line', '#d9dee6'),
    panel: v('--panel', '#ffffff'),
    font: style.fontFamily,
    smallest: Infinity,
    type(px) {
      const size = Math.round(px * scale);
      theme.smallest = Math.min(theme.smallest, size);
      return `${size}px ${style.fontFamily}`;
    },
  };
  return theme;
}

/** A linear map from [d0, d1] to [r0, r1], with `invert`. */
export function scale(d0, d1, r0, r1) {
  const k = d1 === d0 ? 0 : (r1 - r0) / (d1 - d0);
  const f = (x) => r0 + (x - d0) * k;
  f.invert = (y) => (k === 0 ? d0 : d0 + (y - r0) / k);
  f.domain = [d0, d1];
  return f;
}

/** About `count` round tick values covering [lo, hi]. */
export function ticks(lo, hi, count = 5) {
  if (!(hi > lo)) return [lo];
  const raw = (hi - lo) / Math.max(1, count);
  const mag = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * mag).find((s) => s >= raw) ?? 10 * mag;
  const out = [];
  for (let v = Math.ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step) {
    out.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  }
  return out;
}

/** Decade ticks for a log axis over [lo, hi] (both > 0). */
export function logTicks(lo, hi) {
  const out = [];
  for (let e = Math.floor(Math.log10(lo)); e <= Math.ceil(Math.log10(hi)); e++) {
    for (const m of [1, 2, 5]) {
      const v = m * 10 ** e;
      if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) out.push(v);
    }
  }
  return out.length >= 2 ? out : [lo, hi];
}

/** A tick label: short, without float noise. */
export function tickLabel(v) {
  if (v === 0) return '0';
  const a = Math.abs(v);
  // Three significant digits at most, so a tick at 2.5e-4 does not read as 3e-4.
  if (a >= 1e4 || a < 1e-3) return Number(v.toPrecision(3)).toExponential().replace('e+', 'e');
  return String(Number(v.toPrecision(4)));
}

/** A muted line of text in the middle of `rect`: what an empty chart is waiting for. */
export function message(ctx, rect, theme, text) {
  ctx.save();
  ctx.fillStyle = theme.muted;
  ctx.font = theme.type(13);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  // Broken into lines that fit the plot (a long translation on a phone's narrow chart).
  const lines = [];
  for (const word of text.split(' ')) {
    const line = lines.length ? `${lines.at(-1)} ${word}` : word;
    if (lines.length && ctx.measureText(line).width <= rect.w - 16) lines[lines.length - 1] = line;
    else lines.push(word);
  }
  const height = 17;
  lines.forEach((line, i) => ctx.fillText(line, rect.x + rect.w / 2, rect.y + rect.h / 2 + (i - (lines.length - 1) / 2) * height));
  ctx.restore();
}

/** A nice range [lo, hi] around data values (padded, and including 0 when asked). */
export function extent(values, { zero = false, pad = 0.05, symmetric = false } = {}) {
  let lo = Infinity;
  let hi = -Infinity;
  for (const v of values) {
    if (Number.isFinite(v)) {
      if (v < lo) lo = v;
      if (v > hi) hi = v;
    }
  }
  if (lo === Infinity) return [0, 1];
  if (zero) {
    lo = Math.min(lo, 0);
    hi = Math.max(hi, 0);
  }
  if (symmetric) {
    const m = Math.max(Math.abs(lo), Math.abs(hi)) || 1;
    return [-m * (1 + pad), m * (1 + pad)];
  }
  if (hi - lo < 1e-12 * Math.max(1, Math.abs(hi))) {
    const d = Math.abs(hi) * 0.1 || 1;
    return [lo - d, hi + d];
  }
  const d = (hi - lo) * pad;
  return [zero && lo === 0 ? 0 : lo - d, zero && hi === 0 ? 0 : hi + d];
}

/**
 * Frame, grid, ticks and axis labels of a plot rectangle. `x` and `y` are scales; `xTicks`,
 * `yTicks` their tick values; `xFormat`/`yFormat` optional label functions.
 */
export function axes(
  ctx,
  rect,
  theme,
  { x, y, xTicks, yTicks, xLabel, yLabel, xFormat = tickLabel, yFormat = tickLabel, xTickLabels = true, grid = true, yTickPad = 5, yLabelX = 12 },
) {
  ctx.save();
  ctx.lineWidth = 1;
  ctx.strokeStyle = theme.grid;
  ctx.beginPath();
  for (const t of grid ? xTicks : []) {
    const px = Math.round(x(t)) + 0.5;
    ctx.moveTo(px, rect.y);
    ctx.lineTo(px, rect.y + rect.h);
  }
  for (const t of grid ? yTicks : []) {
    const py = Math.round(y(t)) + 0.5;
    ctx.moveTo(rect.x, py);
    ctx.lineTo(rect.x + rect.w, py);
  }
  ctx.stroke();
  // Tick marks, which the grid would otherwise stand for.
  ctx.strokeStyle = theme.muted;
  ctx.beginPath();
  for (const t of xTicks) {
    const px = Math.round(x(t)) + 0.5;
    ctx.moveTo(px, rect.y + rect.h);
    ctx.lineTo(px, rect.y + rect.h + 3);
  }
  for (const t of yTicks) {
    const py = Math.round(y(t)) + 0.5;
    ctx.moveTo(rect.x, py);
    ctx.lineTo(rect.x - 3, py);
  }
  ctx.stroke();
  ctx.strokeStyle = theme.muted;
  ctx.strokeRect(Math.round(rect.x) + 0.5, Math.round(rect.y) + 0.5, Math.round(rect.w), Math.round(rect.h));
  ctx.fillStyle = theme.ink;
  ctx.font = theme.type(11);
  if (xTickLabels) {
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    for (const t of xTicks) ctx.fillText(xFormat(t), x(t), rect.y + rect.h + 4);
  }
  ctx.textAlign = 'right';
  ctx.textBaseline = 'middle';
  for (const t of yTicks) ctx.fillText(yFormat(t), rect.x - yTickPad, y(t));
  ctx.font = theme.type(12);
  if (xLabel) {
    ctx.textAlign = 'center';
    ctx.textBaseline = 'bottom';
    ctx.fillText(xLabel, rect.x + rect.w / 2, rect.y + rect.h + 36);
  }
  if (yLabel) {
    ctx.translate(yLabelX, rect.y + rect.h / 2);
    ctx.rotate(-Math.PI / 2);
    ctx.textAlign = 'center';
    ctx.textBaseline = 'middle';
    ctx.fillText(yLabel, 0, 0);
  }
  ctx.restore();
}

/** Tick labels and a label on the right-hand side of a plot, for a second y scale. */
export function rightAxis(ctx, rect, theme, y, values, label, colour = theme.ink) {
  ctx.save();
  ctx.fillStyle = colour;
  ctx.font = theme.type(11);
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  for (const t of values) ctx.fillText(tickLabel(t), rect.x + rect.w + 5, y(t));
  ctx.font = theme.type(12);
  ctx.translate(rect.x + rect.w + 44, rect.y + rect.h / 2);
  ctx.rotate(Math.PI / 2);
  ctx.textAlign = 'center';
  ctx.textBaseline = 'middle';
  ctx.fillText(label, 0, 0);
  ctx.restore();
}

/**
 * Lays a legend out in rows no wider than `width`; returns {height, draw(x, y)}.
 * Items: {label, colour, kind: 'line' | 'dash' | 'band' | 'dot' | 'stem'}.
 */
export function legend(ctx, theme, items, width) {
  ctx.save();
  ctx.font = theme.type(11);
  const rowH = 16;
  const rows = [[]];
  let used = 0;
  for (const item of items) {
    const w = 22 + ctx.measureText(item.label).width + 14;
    if (used + w > width && rows.at(-1).length > 0) {
      rows.push([]);
      used = 0;
    }
    rows.at(-1).push({ item, x: used, w });
    used += w;
  }
  ctx.restore();
  return {
    height: items.length ? rows.length * rowH : 0,
    draw(x0, y0) {
      ctx.save();
      ctx.font = theme.type(11);
      ctx.textBaseline = 'middle';
      ctx.textAlign = 'left';
      rows.forEach((row, r) => {
        const y = y0 + r * rowH + rowH / 2;
        for (const { item, x } of row) {
          swatch(ctx, item, x0 + x, y);
          ctx.fillStyle = theme.ink;
          ctx.fillText(item.label, x0 + x + 22, y);
        }
      });
      ctx.restore();
    },
  };
}

function swatch(ctx, { colour, kind = 'line' }, x, y) {
  ctx.save();
  ctx.strokeStyle = colour;
  ctx.fillStyle = colour;
  ctx.lineWidth = 2;
  if (kind === 'band') {
    ctx.globalAlpha = 0.35;
    ctx.fillRect(x, y - 6, 18, 12);
  } else if (kind === 'dot') {
    ctx.beginPath();
    ctx.arc(x + 9, y, 4.5, 0, 2 * Math.PI);
    ctx.fill();
  } else if (kind === 'stem') {
    ctx.beginPath();
    ctx.moveTo(x + 9, y + 6);
    ctx.lineTo(x + 9, y - 3);
    ctx.stroke();
    ctx.beginPath();
    ctx.arc(x + 9, y - 3, 3, 0, 2 * Math.PI);
    ctx.fill();
  } else {
    if (kind === 'dash') ctx.setLineDash([4, 3]);
    ctx.beginPath();
    ctx.moveTo(x, y);
    ctx.lineTo(x + 18, y);
    ctx.stroke();
  }
  ctx.restore();
}

// A diverging map (blue below zero, white at zero, red above), after ColorBrewer's RdBu.
const STOPS = [
  [-1, [33, 102, 172]],
  [-0.5, [103, 169, 207]],
  [-0.17, [209, 229, 240]],
  [0, [247, 247, 247]],
  [0.17, [253, 219, 199]],
  [0.5, [239, 138, 98]],
  [1, [178, 24, 43]],
];

/** RGB of the diverging map at s in [-1, 1]. */
export function diverging(s) {
  const v = Math.max(-1, Math.min(1, s));
  for (let i = 1; i < STOPS.length; i++) {
    const [b, cb] = STOPS[i];
    if (v <= b) {
      const [a, ca] = STOPS[i - 1];
      const f = (v - a) / (b - a);
      // (the heatmap calls this for every cell: no closure or array per channel)
      return [Math.round(ca[0] + f * (cb[0] - ca[0])), Math.round(ca[1] + f * (cb[1] - ca[1])), Math.round(ca[2] + f * (cb[2] - ca[2]))];
    }
  }
  return STOPS.at(-1)[1];
}

/** A vertical colour bar for values in [lo, hi] with ticks and a label. */
export function colourBar(ctx, rect, theme, lo, hi, label) {
  // The map is linear in the value between its stops, and the value linear down the bar: one
  // gradient through the bar's ends and the places where the value passes a stop draws it
  // (where a fill per pixel row took a fifth of the page's script time during a drag).
  const m = Math.max(Math.abs(lo), Math.abs(hi));
  const along = [0, 1, ...STOPS.map(([b]) => (hi - b * m) / (hi - lo))].filter((t) => t >= 0 && t <= 1).sort((a, b) => a - b);
  const gradient = ctx.createLinearGradient(0, rect.y, 0, rect.y + rect.h);
  for (const t of along) {
    const [r, g, b] = diverging((hi - t * (hi - lo)) / m);
    gradient.addColorStop(t, `rgb(${r},${g},${b})`);
  }
  ctx.fillStyle = gradient;
  ctx.fillRect(rect.x, rect.y, rect.w, rect.h);
  ctx.strokeStyle = theme.muted;
  ctx.lineWidth = 1;
  ctx.strokeRect(Math.round(rect.x) + 0.5, Math.round(rect.y) + 0.5, Math.round(rect.w), Math.round(rect.h));
  const y = scale(lo, hi, rect.y + rect.h, rect.y);
  ctx.fillStyle = theme.ink;
  ctx.font = theme.type(11);
  ctx.textAlign = 'left';
  ctx.textBaseline = 'middle';
  for (const t of ticks(lo, hi, 4)) ctx.fillText(tickLabel(t), rect.x + rect.w + 4, y(t));
  ctx.textAlign = 'center';
  ctx.textBaseline = 'bottom';
  ctx.font = theme.type(12);
  ctx.fillText(label, rect.x + rect.w / 2, rect.y - 4);
}

/** A thin horizontal line at value 0 of the scale y, pixel-aligned, across the plot. */
export function zeroLine(ctx, rect, y, theme) {
  ctx.strokeStyle = theme.muted;
  ctx.lineWidth = 1;
  ctx.beginPath();
  ctx.moveTo(rect.x, Math.round(y(0)) + 0.5);
  ctx.lineTo(rect.x + rect.w, Math.round(y(0)) + 0.5);
  ctx.stroke();
}

/** Strokes a polyline through (xs[i], ys[i]) mapped by the scales. */
/** Saves the context and clips it to `rect`, widened by `margin` on each side (restore after). */
export function clipTo(ctx, rect, margin = 0) {
  ctx.save();
  ctx.beginPath();
  ctx.rect(rect.x - margin, rect.y - margin, rect.w + 2 * margin, rect.h + 2 * margin);
  ctx.clip();
}

/**
 * An actuator's path: the polyline in `colour`, dashed (a live or secondary path) or solid,
 * over a halo in the panel colour when `halo` is set (so it reads over a heatmap).
 */
export function track(ctx, xs, ys, x, y, { colour, dashed = false, halo = false, theme }) {
  if (halo) {
    ctx.strokeStyle = theme.panel;
    ctx.globalAlpha = 0.85;
    ctx.lineWidth = 5;
    ctx.setLineDash([]);
    polyline(ctx, xs, ys, x, y);
    ctx.globalAlpha = 1;
  }
  ctx.strokeStyle = colour;
  ctx.lineWidth = dashed ? 1.5 : 2.25;
  ctx.setLineDash(dashed ? [5, 4] : []);
  polyline(ctx, xs, ys, x, y);
}

/** rows[j][i] → an off-screen image in the diverging map, row j drawn upwards; `max` the colour scale's half range. */
export function heatmap(rows, max) {
  const ny = rows.length;
  const nx = rows[0].length;
  const off = document.createElement('canvas');
  off.width = nx;
  off.height = ny;
  const octx = off.getContext('2d');
  const data = octx.createImageData(nx, ny);
  for (let j = 0; j < ny; j++) {
    for (let i = 0; i < nx; i++) {
      const [r, g, b] = diverging(rows[j][i] / max);
      const o = ((ny - 1 - j) * nx + i) * 4;
      data.data[o] = r;
      data.data[o + 1] = g;
      data.data[o + 2] = b;
      data.data[o + 3] = 255;
    }
  }
  octx.putImageData(data, 0, 0);
  return off;
}

// Per target canvas, the last image drawDetailed scaled for it: {image, w, h, copy}.
const scaledCopies = new WeakMap();

/**
 * Draws `image` (a `heatmap`) stretched over `rect`, smoothed at high quality. The scaling is
 * done once into a copy at the rect's device pixels, kept while the image and the size stay
 * the same: a drag redraws its view every frame over the same field, and the scaled draw
 * took 10 ms of raster a frame (`imageSmoothingQuality = 'high'`, 806 px wide), the
 * copy's 1:1 draw a tenth of it.
 */
export function drawDetailed(ctx, image, rect) {
  const t = ctx.getTransform();
  const w = Math.max(1, Math.round(rect.w * t.a));
  const h = Math.max(1, Math.round(rect.h * t.d));
  let c = scaledCopies.get(ctx.canvas);
  if (!c || c.image !== image || c.w !== w || c.h !== h) {
    const copy = c?.copy ?? document.createElement('canvas');
    copy.width = w;
    copy.height = h;
    const g = copy.getContext('2d');
    g.imageSmoothingEnabled = true;
    g.imageSmoothingQuality = 'high';
    g.drawImage(image, 0, 0, w, h);
    c = { image, w, h, copy };
    scaledCopies.set(ctx.canvas, c);
  }
  ctx.drawImage(c.copy, rect.x, rect.y, rect.w, rect.h);
}

export function polyline(ctx, xs, ys, x, y) {
  ctx.beginPath();
  for (let i = 0; i < xs.length; i++) {
    const px = x(xs[i]);
    const py = y(ys[i]);
    if (i === 0) ctx.moveTo(px, py);
    else ctx.lineTo(px, py);
  }
  ctx.stroke();
}
