// Mobile versus stationary (Remark 3): the best stationary placement (the worker's
// 'placement' task) and parking at ξ(0), against the mobile optimum.

import { SERIES_COLOURS } from './chart.js';
import { createBarView } from './compare-charts.js';
import { createPanel, percent } from './compare-panel.js';
import { $, byIds, duration, put, sig } from './format.js';

export function mobileVersusStationary(app) {
  const panel = createPanel(app, 'stationary', 'The stationary placement failed');
  const { section, say, jobs } = panel;
  const ui = byIds('stationary', 'mobile best parked verdict');
  let shown = null; // {r, placement}
  const bars = createBarView($('stationary-plot'), () =>
    shown && [
      { label: 'mobile', value: shown.r.best.cost.total, colour: SERIES_COLOURS[0] },
      { label: 'stationary', value: shown.placement.total, colour: SERIES_COLOURS[1] },
      { label: 'parked at ξ(0)', value: shown.r.parked.total, colour: SERIES_COLOURS[9] },
    ],
  );
  // Positions are m·d values, actuator-major: on the square each actuator's is a point (x, y).
  const at = (positions, d) =>
    d === 2
      ? Array.from({ length: positions.length / 2 }, (_, i) => `(${sig(positions[2 * i], 4)}, ${sig(positions[2 * i + 1], 4)})`).join(', ')
      : positions.map((p) => sig(p, 4)).join(', ');

  function render() {
    const { r, placement } = shown;
    const d = r.scenario.dimension;
    const mobile = r.best.cost.total;
    const fixed = placement.total;
    section.dataset.seq = String(r.seq);
    put(ui.mobile, `${sig(mobile, 8)} (${r.best.problem})`, mobile);
    put(ui.best, `${sig(fixed, 8)} at ξ = ${at(placement.positions, d)}`, fixed);
    ui.best.dataset.positions = JSON.stringify(placement.positions); // for tools and tests
    put(ui.parked, `${sig(r.parked.total, 8)} at ξ = ${at(r.parked.positions, d)}`, r.parked.total);
    ui.verdict.textContent =
      mobile <= fixed
        ? `Moving is better: the mobile optimum costs ${percent((fixed - mobile) / fixed)} less than the best stationary placement, and ${percent((r.parked.total - mobile) / r.parked.total)} less than staying parked at ξ(0).`
        : `The best stationary placement is better, by ${percent((mobile - fixed) / mobile)} of the mobile cost: the actuators would do better starting at ξ = ${at(placement.positions, d)} than moving from ξ(0) = ${at(r.parked.positions, d)}.`;
    bars.invalidate();
  }

  async function place(job, r) {
    say('Finding the best stationary placement…', 'solving');
    const m = r.scenario.actuators.length;
    const square = r.scenario.dimension === 2;
    const progress = (p) => {
      if (!job.live()) return;
      const axis = square ? ` (${'xy'[p.axis]})` : '';
      const where = m > 1 || square ? `, sweep ${p.sweep + 1}, actuator ${p.actuator + 1} of ${m}${axis}` : '';
      say(`Finding the best stationary placement: ${p.evaluations} evaluations${where}, best so far ${sig(p.cost, 6)}…`, 'solving');
    };
    const { placement, seconds } = await job.task({ type: 'placement', scenario: JSON.stringify(r.scenario), knownIc: r.knownIc }, progress);
    if (!job.live()) return;
    shown = { r, placement };
    render();
    say(`Done: the best stationary placement took ${duration(seconds)}.`, 'done');
  }

  return {
    update(r) {
      jobs.run(r.seq, (job) => place(job, r));
    },
    stop: panel.stop,
  };
}
