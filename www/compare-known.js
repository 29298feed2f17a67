// Known versus unknown z₀: P1 solved at the AP result's worst-case z₀ (as the CLI's `compare`),
// both closed loops (the paper's Fig. 2) and V(P1) ≤ V(AP) (Proposition 1).

import { createPairView, emptyPair } from './compare-charts.js';
import { createPanel, noField, percent, withIc } from './compare-panel.js';
import { certificateOf } from './certificate.js';
import { describeCanvas } from './describe.js';
import { $, byIds, duration, put, row, sig } from './format.js';
import { t } from './i18n.js';

export function knownVersusUnknown(app) {
  const panel = createPanel(app, 'known', t('known.failed'));
  const { section, say, jobs } = panel;
  const ui = byIds('known', 'note body v-ap v-p1 gap solve verdict eigenspace');
  const parts = $('known-parts').tBodies[0];
  let shown = null; // {ap, p1, sim, seconds}
  let working = null; // the AP result being compared
  const labels = [t('known.label.ap'), t('known.label.p1')];
  const plot = createPairView($('known-plot'), labels, t('known.empty'), () =>
    shown
      ? { scenario: shown.ap.scenario, series: [{ sim: shown.ap.sim, trajectory: shown.ap.best.trajectory }, { sim: shown.sim, trajectory: shown.p1.best.trajectory }] }
      : emptyPair(working?.scenario),
  );
  describeCanvas($('known-plot'), t('known.empty'));

  // In 2D and with a flow λ_max is often repeated at the optimum; any unit vector of its
  // eigenspace is then a worst case, and the library says which one P1 was given (the
  // certificate's worst_case; certificate.js also reads a result's older top_eigenspace).
  function eigenspace(ap) {
    const top = certificateOf(ap.best);
    ui.eigenspace.hidden = !top || top.multiplicity < 2;
    if (top) ui.eigenspace.dataset.multiplicity = String(top.multiplicity);
    else delete ui.eigenspace.dataset.multiplicity;
    if (ui.eigenspace.hidden) return;
    ui.eigenspace.textContent = t('known.repeated', { r: top.multiplicity, values: top.values.map((v) => sig(v, 8)).join(', '), worst: top.worst_case });
  }

  function render() {
    const { ap, p1, sim, seconds } = shown;
    const vAp = ap.best.cost.total;
    const vP1 = p1.best.cost.total;
    section.dataset.seq = String(ap.seq);
    put(ui.vAp, sig(vAp, 10), vAp);
    put(ui.vP1, sig(vP1, 10), vP1);
    put(ui.gap, t('known.gap', { gap: sig(vAp - vP1, 4), percent: percent((vAp - vP1) / vAp) }), (vAp - vP1) / vAp);
    parts.replaceChildren(
      ...[
        ['AP', ap.best.cost, ap.sim],
        ['P1', p1.best.cost, sim],
      ].map(([name, cost, s]) => row([name, sig(cost.pde, 6), sig(cost.mobility, 6), sig(s.norms.at(-1), 4)], true)),
    );
    put(ui.solve, t('known.solve', { starts: p1.runs.length, time: duration(seconds) }), seconds);
    const holds = vP1 <= vAp * (1 + 1e-12);
    eigenspace(ap);
    ui.verdict.className = holds ? 'verdict' : 'verdict warning';
    ui.verdict.textContent = holds
      ? t('known.holds', { percent: percent((vAp - vP1) / vAp) })
      : t('known.fails');
    plot.invalidate();
    describeCanvas($('known-plot'), t('describe.known', { ap: sig(ap.sim.norms.at(-1), 3), p1: sig(sim.norms.at(-1), 3), vap: sig(vAp, 6), vp1: sig(vP1, 6) }));
  }

  function clear() {
    shown = null;
    describeCanvas($('known-plot'), t('known.empty'));
    for (const el of [ui.vAp, ui.vP1, ui.gap, ui.solve]) put(el, '—');
    parts.replaceChildren(...['AP', 'P1'].map((name) => row([name, '—', '—', '—'], true)));
    ui.verdict.textContent = '';
    ui.eigenspace.hidden = true;
    delete ui.eigenspace.dataset.multiplicity;
  }

  async function compare(job, ap) {
    say(t('known.solving'), 'solving');
    const scenario = withIc(ap.scenario, { coefficients: ap.best.worst_case_ic });
    const { result: p1, seconds } = await panel.solveP1(job, scenario, ap.best.guidance.flat(), t('known.solving.short'));
    if (!job.live()) return;
    const { simulation } = await app.pool.simulate({
      scenario,
      knownIc: true,
      guidance: p1.best.guidance.flat(),
      worstCaseIc: ap.best.worst_case_ic,
      gridPoints: noField(),
      profilePoints: noField(),
    });
    if (!job.live()) return;
    shown = { ap, p1, sim: simulation, seconds };
    render();
    say(t('known.done', { time: duration(seconds) }), 'done');
  }

  return {
    update(r, ap) {
      const p1Shown = r.best.problem !== 'AP';
      // The result the note and the panel were last brought up to (the tests wait for it).
      section.dataset.shown = String(r.seq);
      ui.body.hidden = !ap;
      ui.note.hidden = !p1Shown;
      if (p1Shown) {
        ui.note.textContent = ap
          ? t('known.note.p1', { v: sig(r.best.cost.total, 8) })
          : t('known.note.no-ap');
      }
      if (!ap) {
        jobs.stop();
        say('', 'unavailable');
        return;
      }
      // A comparison on the other domain is no reference for this one: cleared, not kept.
      if (shown && shown.ap.scenario.dimension !== ap.scenario.dimension) clear();
      working = ap;
      plot.invalidate();
      jobs.run(ap.seq, (job) => compare(job, ap));
    },
    stop: panel.stop,
  };
}
