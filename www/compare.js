// The paper's comparisons, interactive: three panels under the result.
//
//   1. Known versus unknown z₀: P1 solved at the AP result's worst-case z₀ (as the CLI's
//      `compare`), both closed loops (the paper's Fig. 2) and V(P1) ≤ V(AP) (Proposition 1).
//   2. A z₀ painted by the user: P1 for it, against what AP's precomputed guidance costs on
//      it (Remark 1: the AP guidance is an initial attempt, suboptimal for P1).
//   3. Mobile versus stationary (Remark 3): the best stationary placement and parking at ξ(0).
//
// All numbers come from worker tasks and simulations. The panels' work yields to the main
// solve: a solve starting cancels it, and it is redone for the result shown once the solve
// has ended, so a newer result always replaces a stale comparison.

import { ACTUATOR_COLOURS, SERIES_COLOURS, axes, createCanvasView, extent, legend, message, polyline, scale, ticks, zeroLine } from './chart.js';
import { duration, sig } from './format.js';

// A drag lands a warm result every ~200 ms, and typing re-solves 150 ms after the last key:
// the panels' tasks start once results and edits have stopped coming for this long.
const SETTLE_MS = 300;
const SAMPLES = 101; // the painted z₀ on a uniform grid of [0, 1], ends included
const PROFILE_POINTS = 201;
const GRID_POINTS = 2; // the panels draw no field, only ‖Z(t)‖ and ξ(t)
const PAUSED = 'Paused while the solver runs; redone when it has finished.';

const $ = (id) => document.getElementById(id);
const actuatorColour = (i) => ACTUATOR_COLOURS[i % ACTUATOR_COLOURS.length];
const percent = (x) => `${sig(100 * x, 3)} %`;

function withoutIc(scenario) {
  const copy = { ...scenario };
  delete copy.initial_condition;
  return copy;
}
const sameProblemData = (a, b) => JSON.stringify(withoutIc(a)) === JSON.stringify(withoutIc(b));
const withIc = (scenario, ic) => JSON.stringify({ ...withoutIc(scenario), initial_condition: ic });

function setStatus(section, el, text, state) {
  el.textContent = text;
  el.className = `progress ${{ done: 'done', error: 'error' }[state] ?? ''}`.trim();
  section.dataset.state = state;
}

function tableRow(cells) {
  const tr = document.createElement('tr');
  cells.forEach((text, i) => {
    const cell = document.createElement(i === 0 ? 'th' : 'td');
    if (i === 0) cell.scope = 'row';
    cell.textContent = text;
    tr.append(cell);
  });
  return tr;
}

/** Shows `text` in `el` and keeps `value` (a number) in its data-value, for tests and tools. */
function put(el, text, value) {
  el.textContent = text;
  if (value === undefined) delete el.dataset.value;
  else el.dataset.value = String(value);
}

/**
 * A panel's work for one input at a time. `run(key, work)` starts `work(job)` unless work for
 * `key` is running or finished, cancelling any other; `stop()` cancels unfinished work (the
 * next `run` with its key redoes it) and says whether there was any. `job.task(request,
 * progress)` is pool.task's promise, cancelled with the job; after each await, `job.live()`
 * says whether the job still counts.
 */
function createJobs(app, onError) {
  let job = null;
  const stop = () => {
    if (!job || job.finished || job.stopped) return false;
    job.stopped = true;
    for (const t of job.tasks) t.cancel();
    return true;
  };
  const run = (key, work) => {
    if (job && job.key === key && !job.stopped) return;
    stop();
    const j = { key, stopped: false, finished: false, tasks: new Set() };
    j.live = () => job === j && !j.stopped;
    j.task = (request, progress) => {
      const t = app.pool.task(request, progress);
      j.tasks.add(t);
      return t.promise.finally(() => j.tasks.delete(t));
    };
    job = j;
    work(j).then(
      () => {
        if (j.live()) j.finished = true;
      },
      (e) => {
        if (!j.live() || e.cancelled) return;
        j.finished = true;
        onError(e);
      },
    );
  };
  return { run, stop };
}

// ---------------------------------------------------------------- drawing

// A series is told apart by its dash, so that the colours can stay the actuators'.
function strokeSeries(ctx, dashed, colour, xs, ys, x, y) {
  ctx.strokeStyle = colour;
  ctx.lineWidth = dashed ? 1.75 : 2.25;
  ctx.setLineDash(dashed ? [6, 4] : []);
  polyline(ctx, xs, ys, x, y);
}

/**
 * ‖Z(t)‖ above ξ(t) for closed loops drawn one solid and one dashed (the paper's Fig. 2).
 * `get()` returns {horizon, m, series: [{label, dashed, sim, trajectory}]} or null.
 */
function createPairView(canvas, get, empty) {
  return createCanvasView(canvas, (ctx, w, h, theme) => {
    const data = get();
    const series = data?.series ?? [];
    const m = data?.m ?? 1;
    const items = series.map((s) => ({ label: s.label, colour: theme.ink, kind: s.dashed ? 'dash' : 'line' }));
    for (let i = 0; m > 1 && i < m; i++) items.push({ label: `actuator ${i + 1}`, colour: actuatorColour(i), kind: 'dot' });
    const key = legend(ctx, theme, items, w - 60);
    const left = 56;
    const width = Math.max(10, w - left - 14);
    const top = 16 + key.height;
    const room = Math.max(60, h - top - 54);
    const upper = { x: left, y: top, w: width, h: Math.round(room * 0.45) };
    const lower = { x: left, y: top + upper.h + 14, w: width, h: room - upper.h };
    const horizon = data?.horizon ?? 1;
    const x = scale(0, horizon, left, left + width);
    const [, nMax] = extent(series.flatMap((s) => s.sim.norms), { zero: true });
    const yn = scale(0, nMax, upper.y + upper.h, upper.y);
    const y = scale(0, 1, lower.y + lower.h, lower.y);
    const tTicks = ticks(0, horizon, 5);
    axes(ctx, upper, theme, { x, y: yn, xTicks: tTicks, yTicks: ticks(0, nMax, 3), yLabel: '‖Z(t)‖', xTickLabels: false });
    axes(ctx, lower, theme, { x, y, xTicks: tTicks, yTicks: ticks(0, 1, 4), xLabel: 'time t', yLabel: 'position ξ' });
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

/** Bars of `get()` = [{label, value, colour}] from zero, each with its value on top. */
function createBarView(canvas, get) {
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
      yLabel: 'cost J',
      grid: false,
    });
    if (!bars.length) return null;
    const half = Math.min(36, (x(1) - x(0)) * 0.3);
    ctx.save();
    ctx.font = `11px ${theme.font}`;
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

// ---------------------------------------------------------------- 1. known versus unknown z₀

function knownVersusUnknown(app) {
  const section = $('compare-known');
  const ui = {
    status: $('known-status'),
    note: $('known-note'),
    body: $('known-body'),
    vAp: $('known-v-ap'),
    vP1: $('known-v-p1'),
    gap: $('known-gap'),
    parts: $('known-parts').tBodies[0],
    solve: $('known-solve'),
    verdict: $('known-verdict'),
  };
  let shown = null; // {ap, p1, sim, seconds}
  const plot = createPairView($('known-plot'), () =>
    shown && {
      horizon: shown.ap.scenario.horizon,
      m: shown.ap.scenario.actuators.length,
      series: [
        { label: 'AP: z₀ unknown (its worst case)', dashed: false, sim: shown.ap.sim, trajectory: shown.ap.best.trajectory },
        { label: 'P1: z₀ known', dashed: true, sim: shown.sim, trajectory: shown.p1.best.trajectory },
      ],
    },
    'Both closed loops appear after the first AP solve.',
  );
  const jobs = createJobs(app, (e) => setStatus(section, ui.status, `P1 at the worst case failed: ${e.message}`, 'error'));

  function render() {
    const { ap, p1, sim, seconds } = shown;
    const vAp = ap.best.cost.total;
    const vP1 = p1.best.cost.total;
    section.dataset.seq = String(ap.seq);
    put(ui.vAp, sig(vAp, 10), vAp);
    put(ui.vP1, sig(vP1, 10), vP1);
    put(ui.gap, `${sig(vAp - vP1, 4)} (${percent((vAp - vP1) / vAp)} of V(AP))`, (vAp - vP1) / vAp);
    ui.parts.replaceChildren(
      ...[
        ['AP', ap.best.cost, ap.sim],
        ['P1', p1.best.cost, sim],
      ].map(([name, cost, s]) => tableRow([name, sig(cost.pde, 6), sig(cost.mobility, 6), sig(s.norms.at(-1), 4)])),
    );
    put(ui.solve, `${p1.runs.length} starts, ${duration(seconds)}`, seconds);
    const holds = vP1 <= vAp * (1 + 1e-12);
    ui.verdict.className = holds ? 'verdict' : 'verdict warning';
    ui.verdict.textContent = holds
      ? `V(P1) ≤ V(AP), as Proposition 1 says: knowing z₀ lowers the optimal cost by ${percent((vAp - vP1) / vAp)}. ` +
        "AP's guidance has to serve every z₀ of norm a_IC; P1's serves this one."
      : "V(P1) > V(AP), against Proposition 1: the P1 solve, started among others from AP's guidance, stopped early.";
    plot.invalidate();
  }

  async function compare(job, ap) {
    setStatus(section, ui.status, "Solving P1 at this result's worst-case z₀ (the nine starts and AP's optimum)…", 'solving');
    const scenario = withIc(ap.scenario, { coefficients: ap.best.worst_case_ic });
    const progress = (p) => {
      if (job.live()) ui.status.textContent = `Solving P1 at this result's worst-case z₀: ${p.finished}/${p.starts} starts done, best ${sig(p.cost, 6)}…`;
    };
    const { result: p1, seconds } = await job.task({ type: 'optimize', scenario, knownIc: true, multistart: true, warmStart: ap.best.guidance.flat() }, progress);
    if (!job.live()) return;
    const { simulation } = await app.pool.simulate({
      scenario,
      knownIc: true,
      guidance: p1.best.guidance.flat(),
      worstCaseIc: ap.best.worst_case_ic,
      gridPoints: GRID_POINTS,
      profilePoints: 2,
    });
    if (!job.live()) return;
    shown = { ap, p1, sim: simulation, seconds };
    render();
    setStatus(section, ui.status, `Done: P1 solved at AP's worst-case z₀ in ${duration(seconds)}.`, 'done');
  }

  return {
    update(r, ap) {
      const p1Shown = r.best.problem !== 'AP';
      ui.body.hidden = !ap;
      ui.note.hidden = !p1Shown;
      if (p1Shown) {
        ui.note.textContent = ap
          ? `The shown result is P1 for its given z₀ (V = ${sig(r.best.cost.total, 8)}). Here: the AP solution of the same scenario, against P1 at AP's worst-case z₀.`
          : 'The shown result is P1 for a given z₀, and there is no AP solution of this scenario to compare it with. Untick “Known initial condition” to solve AP; this panel then solves P1 at its worst-case z₀.';
      }
      if (!ap) {
        jobs.stop();
        setStatus(section, ui.status, '', 'unavailable');
        return;
      }
      jobs.run(ap.seq, (job) => compare(job, ap));
    },
    stop() {
      if (jobs.stop()) setStatus(section, ui.status, PAUSED, 'waiting');
    },
  };
}

// ---------------------------------------------------------------- 2. a painted z₀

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

function paintedInitialCondition(app) {
  const section = $('compare-paint');
  const canvas = $('paint');
  const ui = {
    status: $('paint-status'),
    results: $('paint-results'),
    norm: $('paint-norm'),
    vP1: $('paint-v-p1'),
    apCost: $('paint-ap-cost'),
    apParts: $('paint-ap-parts'),
    gap: $('paint-gap'),
    bound: $('paint-bound'),
    verdict: $('paint-verdict'),
    clear: $('paint-clear'),
    scale: $('paint-scale'),
    toEditor: $('paint-to-editor'),
  };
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
    ctx.save();
    ctx.beginPath();
    ctx.rect(rect.x, rect.y, rect.w, rect.h);
    ctx.clip();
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

  const paths = createPairView($('paint-plot'), () =>
    shown && {
      horizon: shown.ap.scenario.horizon,
      m: shown.ap.scenario.actuators.length,
      series: [
        { label: "AP's guidance on this z₀", dashed: false, sim: shown.apSim, trajectory: shown.ap.best.trajectory },
        { label: 'P1 for this z₀', dashed: true, sim: shown.p1Sim, trajectory: shown.p1.best.trajectory },
      ],
    },
    'Paint z₀ above, or pick a shape.',
  );

  const jobs = createJobs(app, (e) => setStatus(section, ui.status, `The painted z₀ could not be solved: ${e.message}`, 'error'));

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
    setStatus(section, ui.status, 'Projecting z₀ on the modes and solving P1 for it…', 'solving');
    const scenario = withIc(a.scenario, { samples: Array.from(samples) });
    const guidance = a.best.guidance.flat();
    const progress = (p) => {
      if (job.live()) ui.status.textContent = `Solving P1 for the painted z₀: ${p.finished}/${p.starts} starts done, best ${sig(p.cost, 6)}…`;
    };
    const optimized = job.task({ type: 'optimize', scenario, knownIc: true, multistart: true, warmStart: guidance }, progress);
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
    setStatus(section, ui.status, `Done: P1 solved for the painted z₀ in ${duration(seconds)}.`, 'done');
  }

  function evaluate() {
    if (!samples.some((v) => v !== 0)) {
      jobs.stop();
      shown = null;
      ui.results.hidden = true;
      ui.scale.disabled = true;
      ui.toEditor.disabled = true;
      paths.invalidate();
      setStatus(section, ui.status, 'Draw z₀(x) above with a mouse, pen or finger, or pick a shape.', 'waiting');
      return;
    }
    if (!ap) {
      setStatus(section, ui.status, 'Waiting for an AP solution of this scenario, whose guidance this z₀ is tried on.', 'unavailable');
      return;
    }
    if (app.pool.busy()) {
      setStatus(section, ui.status, PAUSED, 'waiting');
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
    stop() {
      if (jobs.stop()) setStatus(section, ui.status, PAUSED, 'waiting');
    },
  };
}

// ---------------------------------------------------------------- 3. mobile versus stationary

function mobileVersusStationary(app) {
  const section = $('compare-stationary');
  const ui = {
    status: $('stationary-status'),
    mobile: $('stationary-mobile'),
    best: $('stationary-best'),
    parked: $('stationary-parked'),
    verdict: $('stationary-verdict'),
  };
  let shown = null; // {r, placement}
  const bars = createBarView($('stationary-plot'), () =>
    shown && [
      { label: 'mobile', value: shown.r.best.cost.total, colour: SERIES_COLOURS[0] },
      { label: 'stationary', value: shown.placement.total, colour: SERIES_COLOURS[1] },
      { label: 'parked at ξ(0)', value: shown.r.parked.total, colour: SERIES_COLOURS[9] },
    ],
  );
  const jobs = createJobs(app, (e) => setStatus(section, ui.status, `The stationary placement failed: ${e.message}`, 'error'));
  const at = (positions) => positions.map((p) => sig(p, 4)).join(', ');

  function render() {
    const { r, placement } = shown;
    const mobile = r.best.cost.total;
    const fixed = placement.total;
    section.dataset.seq = String(r.seq);
    put(ui.mobile, `${sig(mobile, 8)} (${r.best.problem})`, mobile);
    put(ui.best, `${sig(fixed, 8)} at ξ = ${at(placement.positions)}`, fixed);
    put(ui.parked, `${sig(r.parked.total, 8)} at ξ = ${at(r.parked.positions)}`, r.parked.total);
    ui.verdict.textContent =
      mobile <= fixed
        ? `Moving is better: the mobile optimum costs ${percent((fixed - mobile) / fixed)} less than the best stationary placement, and ${percent((r.parked.total - mobile) / r.parked.total)} less than staying parked at ξ(0).`
        : `The best stationary placement is better, by ${percent((mobile - fixed) / mobile)} of the mobile cost: the actuators would do better starting at ξ = ${at(placement.positions)} than moving from ξ(0) = ${at(r.parked.positions)}.`;
    bars.invalidate();
  }

  async function place(job, r) {
    setStatus(section, ui.status, 'Finding the best stationary placement…', 'solving');
    const m = r.scenario.actuators.length;
    const progress = (p) => {
      if (!job.live()) return;
      const where = m > 1 ? `, sweep ${p.sweep + 1}, actuator ${p.actuator + 1} of ${m}` : '';
      setStatus(section, ui.status, `Finding the best stationary placement: ${p.evaluations} evaluations${where}, best so far ${sig(p.cost, 6)}…`, 'solving');
    };
    const { placement, seconds } = await job.task({ type: 'placement', scenario: JSON.stringify(r.scenario), knownIc: r.knownIc }, progress);
    if (!job.live()) return;
    shown = { r, placement };
    render();
    setStatus(section, ui.status, `Done: the best stationary placement took ${duration(seconds)}.`, 'done');
  }

  return {
    update(r) {
      jobs.run(r.seq, (job) => place(job, r));
    },
    stop() {
      if (jobs.stop()) setStatus(section, ui.status, PAUSED, 'waiting');
    },
  };
}

// ---------------------------------------------------------------- wiring

/** Builds the three panels and keeps them on the result shown (see main.js's `app`). */
export function setupCompare(app) {
  const panels = [knownVersusUnknown(app), paintedInitialCondition(app), mobileVersusStationary(app)];
  let latest = null; // the shown result
  let ap = null; // the AP result the panels use: the shown one, or the last of the same scenario
  let timer = 0; // pending start of the panels' work

  const update = () => {
    timer = 0;
    if (latest && !app.pool.busy()) for (const p of panels) p.update(latest, ap);
  };
  const later = () => {
    clearTimeout(timer);
    timer = setTimeout(update, SETTLE_MS);
  };
  app.onResult((r) => {
    latest = r;
    if (r.best.problem === 'AP') ap = r;
    else if (ap && !sameProblemData(ap.scenario, r.scenario)) ap = null;
    later();
  });
  // A solve starting stops the panels' work (the tasks share its workers); once it has ended,
  // with a result or without (cancelled, failed), their work for the result shown is redone.
  new MutationObserver(() => {
    if (document.body.dataset.state === 'solving') {
      clearTimeout(timer);
      timer = 0;
      for (const p of panels) p.stop();
    } else {
      later();
    }
  }).observe(document.body, { attributes: true, attributeFilter: ['data-state'] });
  // Typing in the editor means a solve is due (after its debounce): wait for it.
  for (const type of ['input', 'change']) {
    $('editor').addEventListener(type, () => {
      if (timer) later();
    });
  }
}
