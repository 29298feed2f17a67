// A z₀ painted by the user: P1 for it, against what AP's precomputed guidance costs on it
// (Remark 1: the AP guidance is an initial attempt, suboptimal for P1). The painting surface
// follows the AP result's dimension: a curve on the interval (compare-paint-curve.js), a
// heatmap on the square (compare-paint-square.js); the solve and the numbers are the same.

import { createCanvasView, heatmap } from './chart.js';
import { createPairView, emptyPair } from './compare-charts.js';
import { createCurvePainter } from './compare-paint-curve.js';
import { createSquarePainter } from './compare-paint-square.js';
import { createPanel, noField, percent, withIc } from './compare-panel.js';
import { describeCanvas } from './describe.js';
import { $, byIds, duration, put, sig } from './format.js';
import { t } from './i18n.js';
import { stateAt } from './snapshots.js';
import { absMax, profileRows, squareAxes, squareMap, squareRect } from './views2d.js';

export function paintedInitialCondition(app) {
  const panel = createPanel(app, 'paint', t('paint.failed'));
  const { section, say, jobs } = panel;
  const ui = byIds('paint', 'results norm v-p1 ap-cost ap-parts gap bound verdict clear scale to-editor subtract caption caption-2d');
  let version = 0; // of the painting; bumped by each stroke, shape or scaling, and by a change of surface
  let ap = null; // the AP result whose guidance is evaluated
  let aIc = 1;
  let shown = null; // {ap, version, coefficients, profile, apSim, p1, p1Sim}

  const hooks = { state: () => ({ ap, current: shown?.version === version ? shown : null }), changed };
  // The surfaces sample as the library says (its format, known once the solver is ready);
  // until then there is nothing to paint on.
  let painters = null;
  let painter = null;
  app.formatKnown.then(() => {
    painters = { 1: createCurvePainter($('paint'), hooks), 2: createSquarePainter($('paint-square'), hooks) };
    painter = painters[1];
  });
  const shapeButtons = [...section.querySelectorAll('[data-shape]')];

  const labels = [t('paint.label.ap'), t('paint.label.p1')];
  const paths = createPairView($('paint-plot'), labels, t('paint.empty'), () =>
    shown
      ? { scenario: shown.ap.scenario, series: [{ sim: shown.apSim, trajectory: shown.ap.best.trajectory }, { sim: shown.p1Sim, trajectory: shown.p1.best.trajectory }] }
      : emptyPair(ap?.scenario),
  );

  // On the square, the projection the solver saw is drawn beside the numbers.
  const projected = createCanvasView($('paint-projected'), (ctx, w, h, theme) => {
    if (!shown || shown.ap.scenario.dimension !== 2) return null;
    const rect = squareRect(w, h, 30);
    const max = absMax([shown.profile]);
    squareMap(ctx, rect, theme, heatmap(profileRows(shown.profile), max), max, 'z₀');
    squareAxes(ctx, rect, theme, false);
    ctx.fillStyle = theme.ink;
    ctx.font = theme.type(12);
    ctx.textAlign = 'left';
    ctx.textBaseline = 'middle';
    ctx.fillText(t('paint.projected', { n: shown.coefficients.length }), 8, 14);
    return rect;
  });

  // The surface for a dimension; a change of it starts from nothing shown.
  function use(dimension) {
    const next = painters[dimension === 2 ? 2 : 1];
    if (next === painter) return;
    painter = next;
    for (const p of Object.values(painters)) p.setHidden(p !== painter);
    ui.caption.hidden = painter !== painters[1];
    ui.caption2d.hidden = painter !== painters[2];
    ui.subtract.hidden = painter !== painters[2];
    projected.setHidden(painter !== painters[2]);
    for (const b of shapeButtons) b.textContent = painter.shapes[b.dataset.shape];
    version += 1;
    shown = null;
    ui.results.hidden = true;
    ui.scale.disabled = true;
    ui.toEditor.disabled = true;
    painter.invalidate();
    paths.invalidate();
  }

  function changed() {
    version += 1;
    // What is shown belongs to the previous samples until they are solved.
    ui.scale.disabled = true;
    ui.toEditor.disabled = true;
    painter.invalidate();
    evaluate();
  }

  function scaleBy(factor) {
    painter.scaleBy(factor);
    changed();
  }
  for (const button of shapeButtons) {
    button.addEventListener('click', () => {
      if (!painter) return;
      painter.shape(button.dataset.shape);
      changed();
    });
  }
  ui.clear.addEventListener('click', () => painter && scaleBy(0));
  // By the projected norm, which is what the solver sees: afterwards ‖Z₀‖ = a_IC exactly.
  ui.scale.addEventListener('click', () => scaleBy(aIc / Math.hypot(...shown.coefficients)));
  ui.toEditor.addEventListener('click', () => {
    app.loadScenario(withIc(shown.ap.scenario, { coefficients: shown.coefficients }), true);
  });
  ui.subtract.addEventListener('click', () => {
    const on = ui.subtract.getAttribute('aria-pressed') !== 'true';
    ui.subtract.setAttribute('aria-pressed', String(on));
    painters[2].setSubtract(on);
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
    put(ui.gap, t('paint.gap', { gap: sig(apCost - vP1, 4), ratio: sig(apCost / vP1, 5) }), apCost - vP1);
    const inBall = z2 <= aIc * aIc * (1 + 1e-9);
    put(ui.bound, `${sig(bound, 6)}${inBall ? t('paint.bound', { v: sig(a.best.cost.total, 6) }) : ''}`, bound);
    ui.verdict.textContent =
      vP1 <= apCost * (1 + 1e-12)
        ? t('paint.verdict', { percent: percent((apCost - vP1) / vP1) })
        : t('paint.verdict.fails');
    ui.results.hidden = false;
    describe(t('describe.paint', { norm: sig(Math.sqrt(z2), 3), n: coefficients.length, vp1: sig(vP1, 6), ap: sig(apCost, 6) }));
    ui.scale.disabled = z2 === 0;
    ui.toEditor.disabled = false;
    painter.invalidate();
    paths.invalidate();
    projected.invalidate();
  }

  async function solve(job, a, v) {
    say(t('paint.solving'), 'solving');
    const scenario = withIc(a.scenario, { samples: painter.samples() });
    const guidance = a.best.guidance.flat();
    const optimized = panel.solveP1(job, scenario, guidance, t('paint.solving.short'));
    const simulate = (g) =>
      app.pool.simulate({ scenario, knownIc: true, guidance: g, worstCaseIc: a.best.worst_case_ic, gridPoints: noField() });
    // Z(0) of a simulation is the projection; the AP guidance's cost on it is its Z₀ᵀS_N(0)Z₀.
    const [apRun, { result: p1, seconds }] = await Promise.all([simulate(guidance), optimized]);
    if (!job.live()) return;
    const p1Run = await simulate(p1.best.guidance.flat());
    if (!job.live()) return;
    shown = {
      ap: a,
      version: v,
      coefficients: stateAt(apRun.simulation, 0),
      profile: apRun.givenProfile,
      apSim: apRun.simulation,
      p1,
      p1Sim: p1Run.simulation,
    };
    render();
    say(t('paint.done', { time: duration(seconds) }), 'done');
  }

  // The four views of the painting share one description: what was painted and what it costs.
  const describe = (text) => describeCanvas(['paint', 'paint-square', 'paint-projected', 'paint-plot'].map($), text);
  describe(t('describe.paint.empty'));

  function evaluate() {
    if (!painter.any()) {
      jobs.stop();
      describe(t('describe.paint.empty'));
      shown = null;
      ui.results.hidden = true;
      ui.scale.disabled = true;
      ui.toEditor.disabled = true;
      paths.invalidate();
      say(painter.prompt, 'waiting');
      return;
    }
    if (!ap) {
      say(t('paint.waiting-ap'), 'unavailable');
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
      const scenario = (latestAp ?? r).scenario;
      use(scenario.dimension);
      const norm = Math.sqrt(scenario.ic_norm_squared);
      if (norm !== aIc) aIc = norm;
      painter.setNorm(aIc);
      if (latestAp !== ap) {
        ap = latestAp;
        painter.invalidate();
        paths.invalidate();
      }
      evaluate();
    },
    stop: panel.stop,
  };
}
