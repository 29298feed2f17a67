// A z₀ painted by the user: P1 for it, against what AP's precomputed guidance costs on it
// (Remark 1: the AP guidance is an initial attempt, suboptimal for P1).

import { SERIES_COLOURS, axes, clipTo, createCanvasView, legend, polyline, scale, ticks, zeroLine } from './chart.js';
import { createPairView } from './compare-charts.js';
import { GRID_POINTS, createPanel, percent, withIc } from './compare-panel.js';
import { $, byIds, duration, put, sig } from './format.js';

const SAMPLES = 101; // the painted z₀ on a uniform grid of [0, 1], ends included
const PROFILE_POINTS = 201;

// Preset shapes of z₀(x), before scaling to ‖z₀‖ ≈ a_IC.
const SHAPES = {
  sine: (x) => Math.sin(Math.PI * x),
  bump: (x) => Math.exp(-(((x - 0.25) / 0.08) ** 2)),
  step: (x) => (x >= 0.6 && x <= 0.9 ? 1 : 0),
};

const gridX = (j) => j / (SAMPLES - 1);

// The L² norm of the samples' piecewise-linear interpolant, ∫ ẑ² = Σ h(a² + ab + b²)/3.
function sampleNorm(z) {
  let sum = 0;
  for (let j = 0; j + 1 < z.length; j++) sum += (z[j] * z[j] + z[j] * z[j + 1] + z[j + 1] * z[j + 1]) / 3;
  return Math.sqrt(sum / (z.length - 1));
}

export function paintedInitialCondition(app) {
  const panel = createPanel(app, 'paint', 'The painted z₀ could not be solved');
  const { section, say, jobs } = panel;
  const canvas = $('paint');
  const ui = byIds('paint', 'results norm v-p1 ap-cost ap-parts gap bound verdict clear scale to-editor');
  const samples = new Float64Array(SAMPLES);
  let version = 0; // of the samples; bumped by each stroke, shape or scaling
  let ap = null; // the AP result whose guidance is evaluated
  let aIc = 1;
  let yMax = 2; // the drawing range ±yMax: 2·a_IC, or more for a tall shape (strokes stay inside)
  let shown = null; // {ap, version, coefficients, profile, apSim, p1, p1Sim}
  let frame = null; // the last draw's {rect, x, y}

  const paint = createCanvasView(canvas, (ctx, w, h, theme) => {
    const current = shown?.version === version;
    const items = [{ label: 'painted z₀', colour: theme.muted }];
    if (current) items.push({ label: `projected on ${shown.coefficients.length} modes`, colour: SERIES_COLOURS[1] });
    if (ap) items.push({ label: "AP's worst-case z₀", colour: theme.ink, kind: 'dash' });
    const key = legend(ctx, theme, items, w - 60);
    const rect = { x: 52, y: 16 + key.height, w: Math.max(10, w - 52 - 14), h: 0 };
    rect.h = Math.max(10, h - rect.y - 40);
    const x = scale(0, 1, rect.x, rect.x + rect.w);
    const y = scale(-yMax, yMax, rect.y + rect.h, rect.y);
    frame = { rect, x, y };
    canvas.dataset.yRange = `${-yMax},${yMax}`;
    axes(ctx, rect, theme, { x, y, xTicks: ticks(0, 1, 5), yTicks: ticks(-yMax, yMax, 4), xLabel: 'position x', yLabel: 'z₀(x)' });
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
      polyline(ctx, shown.profile.map((_, j) => j / (shown.profile.length - 1)), shown.profile, x, y);
    }
    ctx.restore();
    return rect;
  });

  const labels = ["AP's guidance on this z₀", 'P1 for this z₀'];
  const paths = createPairView($('paint-plot'), labels, 'Paint z₀ above, or pick a shape.', () =>
    shown && { scenario: shown.ap.scenario, series: [{ sim: shown.apSim, trajectory: shown.ap.best.trajectory }, { sim: shown.p1Sim, trajectory: shown.p1.best.trajectory }] },
  );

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
    paint.invalidate();
    event.preventDefault();
  });
  canvas.addEventListener('pointermove', (event) => {
    if (!stroke || event.pointerId !== stroke.pointerId) return;
    const next = toData(event);
    paintSegment(stroke.last, next);
    stroke.last = next;
    paint.invalidate();
  });
  const endStroke = (event) => {
    if (!stroke || event.pointerId !== stroke.pointerId) return;
    stroke = null;
    changed();
  };
  canvas.addEventListener('pointerup', endStroke);
  canvas.addEventListener('pointercancel', endStroke);

  function changed() {
    version += 1;
    // What is shown belongs to the previous samples until they are solved.
    ui.scale.disabled = true;
    ui.toEditor.disabled = true;
    paint.invalidate();
    evaluate();
  }

  const fitRange = () => {
    yMax = Math.max(2 * aIc, 1.15 * Math.max(...samples.map(Math.abs)));
  };
  function scaleBy(factor) {
    for (let j = 0; j < SAMPLES; j++) samples[j] *= factor;
    fitRange();
    changed();
  }
  for (const button of section.querySelectorAll('[data-shape]')) {
    button.addEventListener('click', () => {
      const shape = SHAPES[button.dataset.shape];
      for (let j = 1; j < SAMPLES - 1; j++) samples[j] = shape(gridX(j));
      scaleBy(aIc / sampleNorm(samples));
    });
  }
  ui.clear.addEventListener('click', () => scaleBy(0));
  // By the projected norm, which is what the solver sees: afterwards ‖Z₀‖ = a_IC exactly.
  ui.scale.addEventListener('click', () => scaleBy(aIc / Math.hypot(...shown.coefficients)));
  ui.toEditor.addEventListener('click', () => {
    app.loadScenario(withIc(shown.ap.scenario, { coefficients: shown.coefficients }), true);
  });

  function render() {
    const { ap: a, coefficients, apSim, p1 } = shown;
    const z2 = coefficients.reduce((s, c) => s + c * c, 0);
    const apCost = apSim.predicted_cost + a.best.cost.mobility;
    const vP1 = p1.best.cost.total;
    const bound = a.best.lambda_max * z2 + a.best.cost.mobility;
    section.dataset.seq = String(a.seq);
    section.dataset.version = String(shown.version); // of the painting solved
    put(ui.norm, `${sig(Math.sqrt(z2), 6)} (a_IC = ${sig(aIc, 6)})`, Math.sqrt(z2));
    put(ui.vP1, sig(vP1, 10), vP1);
    put(ui.apCost, sig(apCost, 10), apCost);
    put(ui.apParts, `= ${sig(apSim.predicted_cost, 6)} + ${sig(a.best.cost.mobility, 6)}`);
    put(ui.gap, `${sig(apCost - vP1, 4)} (ratio ${sig(apCost / vP1, 5)})`, apCost - vP1);
    const inBall = z2 <= aIc * aIc * (1 + 1e-9);
    put(ui.bound, `${sig(bound, 6)}${inBall ? ` ≤ V(AP) = ${sig(a.best.cost.total, 6)}, as ‖Z₀‖ ≤ a_IC` : ''}`, bound);
    ui.verdict.textContent =
      vP1 <= apCost * (1 + 1e-12)
        ? `AP's guidance, computed without knowing z₀, costs ${percent((apCost - vP1) / vP1)} more on this z₀ than the optimum P1 finds knowing it.`
        : "P1 ended above AP's guidance, from which it was also started: its solve stopped early.";
    ui.results.hidden = false;
    ui.scale.disabled = z2 === 0;
    ui.toEditor.disabled = false;
    paint.invalidate();
    paths.invalidate();
  }

  async function solve(job, a, v) {
    say('Projecting z₀ on the modes and solving P1 for it…', 'solving');
    const scenario = withIc(a.scenario, { samples: Array.from(samples) });
    const guidance = a.best.guidance.flat();
    const optimized = panel.solveP1(job, scenario, guidance, 'Solving P1 for the painted z₀');
    const simulate = (g) =>
      app.pool.simulate({ scenario, knownIc: true, guidance: g, worstCaseIc: a.best.worst_case_ic, gridPoints: GRID_POINTS, profilePoints: PROFILE_POINTS });
    // Z(0) of a simulation is the projection; the AP guidance's cost on it is its Z₀ᵀS_N(0)Z₀.
    const [apRun, { result: p1, seconds }] = await Promise.all([simulate(guidance), optimized]);
    if (!job.live()) return;
    const p1Run = await simulate(p1.best.guidance.flat());
    if (!job.live()) return;
    shown = {
      ap: a,
      version: v,
      coefficients: apRun.simulation.states[0],
      profile: apRun.givenProfile,
      apSim: apRun.simulation,
      p1,
      p1Sim: p1Run.simulation,
    };
    render();
    say(`Done: P1 solved for the painted z₀ in ${duration(seconds)}.`, 'done');
  }

  function evaluate() {
    if (!samples.some((v) => v !== 0)) {
      jobs.stop();
      shown = null;
      ui.results.hidden = true;
      ui.scale.disabled = true;
      ui.toEditor.disabled = true;
      paths.invalidate();
      say('Draw z₀(x) above with a mouse, pen or finger, or pick a shape.', 'waiting');
      return;
    }
    if (!ap) {
      say('Waiting for an AP solution of this scenario, whose guidance this z₀ is tried on.', 'unavailable');
      return;
    }
    if (app.pool.busy()) {
      say(panel.PAUSED, 'waiting');
      return;
    }
    const a = ap;
    const v = version;
    jobs.run(`${a.seq}:${v}`, (job) => solve(job, a, v));
  }

  return {
    update(r, latestAp) {
      const norm = Math.sqrt((latestAp ?? r).scenario.ic_norm_squared);
      if (norm !== aIc) {
        aIc = norm;
        fitRange();
      }
      if (latestAp !== ap) {
        ap = latestAp;
        paint.invalidate();
      }
      evaluate();
    },
    stop: panel.stop,
  };
}
