// Known versus unknown z₀: P1 solved at the AP result's worst-case z₀ (as the CLI's `compare`),
// both closed loops (the paper's Fig. 2) and V(P1) ≤ V(AP) (Proposition 1).

import { createPairView, emptyPair } from './compare-charts.js';
import { createPanel, noField, percent, withIc } from './compare-panel.js';
import { certificateOf } from './certificate.js';
import { $, byIds, duration, put, row, sig } from './format.js';

export function knownVersusUnknown(app) {
  const panel = createPanel(app, 'known', 'P1 at the worst case failed');
  const { section, say, jobs } = panel;
  const ui = byIds('known', 'note body v-ap v-p1 gap solve verdict eigenspace');
  const parts = $('known-parts').tBodies[0];
  let shown = null; // {ap, p1, sim, seconds}
  let working = null; // the AP result being compared
  const labels = ['AP: z₀ unknown (its worst case)', 'P1: z₀ known'];
  const plot = createPairView($('known-plot'), labels, 'Both closed loops appear after the first AP solve.', () =>
    shown
      ? { scenario: shown.ap.scenario, series: [{ sim: shown.ap.sim, trajectory: shown.ap.best.trajectory }, { sim: shown.sim, trajectory: shown.p1.best.trajectory }] }
      : emptyPair(working?.scenario),
  );

  // In 2D and with a flow λ_max is often repeated at the optimum; any unit vector of its
  // eigenspace is then a worst case, and the library says which one P1 was given (the
  // certificate's worst_case; certificate.js also reads a result's older top_eigenspace).
  function eigenspace(ap) {
    const top = certificateOf(ap.best);
    ui.eigenspace.hidden = !top || top.multiplicity < 2;
    if (top) ui.eigenspace.dataset.multiplicity = String(top.multiplicity);
    else delete ui.eigenspace.dataset.multiplicity;
    if (ui.eigenspace.hidden) return;
    ui.eigenspace.textContent =
      `λ_max is repeated here: the top ${top.multiplicity} eigenvalues of S_N(0) (${top.values.map((v) => sig(v, 8)).join(', ')}) ` +
      `agree to the library's tolerance. P1 was solved at z₀ = ${top.worst_case}.`;
  }

  function render() {
    const { ap, p1, sim, seconds } = shown;
    const vAp = ap.best.cost.total;
    const vP1 = p1.best.cost.total;
    section.dataset.seq = String(ap.seq);
    put(ui.vAp, sig(vAp, 10), vAp);
    put(ui.vP1, sig(vP1, 10), vP1);
    put(ui.gap, `${sig(vAp - vP1, 4)} (${percent((vAp - vP1) / vAp)} of V(AP))`, (vAp - vP1) / vAp);
    parts.replaceChildren(
      ...[
        ['AP', ap.best.cost, ap.sim],
        ['P1', p1.best.cost, sim],
      ].map(([name, cost, s]) => row([name, sig(cost.pde, 6), sig(cost.mobility, 6), sig(s.norms.at(-1), 4)], true)),
    );
    put(ui.solve, `${p1.runs.length} starts, ${duration(seconds)}`, seconds);
    const holds = vP1 <= vAp * (1 + 1e-12);
    eigenspace(ap);
    ui.verdict.className = holds ? 'verdict' : 'verdict warning';
    ui.verdict.textContent = holds
      ? `V(P1) ≤ V(AP), as Proposition 1 says: knowing z₀ lowers the optimal cost by ${percent((vAp - vP1) / vAp)}. ` +
        "AP's guidance has to serve every z₀ of norm a_IC; P1's serves this one."
      : "V(P1) > V(AP), against Proposition 1: the P1 solve, started among others from AP's guidance, stopped early.";
    plot.invalidate();
  }

  function clear() {
    shown = null;
    for (const el of [ui.vAp, ui.vP1, ui.gap, ui.solve]) put(el, '—');
    parts.replaceChildren(...['AP', 'P1'].map((name) => row([name, '—', '—', '—'], true)));
    ui.verdict.textContent = '';
    ui.eigenspace.hidden = true;
    delete ui.eigenspace.dataset.multiplicity;
  }

  async function compare(job, ap) {
    say("Solving P1 at this result's worst-case z₀ (the default starts and AP's optimum)…", 'solving');
    const scenario = withIc(ap.scenario, { coefficients: ap.best.worst_case_ic });
    const { result: p1, seconds } = await panel.solveP1(job, scenario, ap.best.guidance.flat(), "Solving P1 at this result's worst-case z₀");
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
    say(`Done: P1 solved at AP's worst-case z₀ in ${duration(seconds)}.`, 'done');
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
          ? `The shown result is P1 for its given z₀ (V = ${sig(r.best.cost.total, 8)}). Here: the AP solution of the same scenario, against P1 at AP's worst-case z₀.`
          : 'The shown result is P1 for a given z₀, and there is no AP solution of this scenario to compare it with. Untick “Known initial condition” to solve AP; this panel then solves P1 at its worst-case z₀.';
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
