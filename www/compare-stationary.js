// Mobile versus stationary (Remark 3): the best stationary placement (the worker's
// 'placement' task) and parking at ξ(0), against the mobile optimum.

import { SERIES_COLOURS } from './chart.js';
import { createBarView } from './compare-charts.js';
import { createPanel, percent } from './compare-panel.js';
import { describeCanvas } from './describe.js';
import { $, byIds, duration, put, sig } from './format.js';
import { t } from './i18n.js';

export function mobileVersusStationary(app) {
  const panel = createPanel(app, 'stationary', t('stationary.failed'));
  const { section, say, jobs } = panel;
  const ui = byIds('stationary', 'mobile best parked verdict');
  let shown = null; // {r, placement}
  const bars = createBarView($('stationary-plot'), () =>
    shown && [
      { label: t('stationary.bar.mobile'), value: shown.r.best.cost.total, colour: SERIES_COLOURS[0] },
      { label: t('stationary.bar.stationary'), value: shown.placement.total, colour: SERIES_COLOURS[1] },
      { label: t('stationary.bar.parked'), value: shown.r.parked.total, colour: SERIES_COLOURS[9] },
    ],
  );
  describeCanvas($('stationary-plot'), t('page.stationary-status'));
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
    put(ui.best, t('stationary.at', { cost: sig(fixed, 8), at: at(placement.positions, d) }), fixed);
    ui.best.dataset.positions = JSON.stringify(placement.positions); // for tools and tests
    put(ui.parked, t('stationary.at', { cost: sig(r.parked.total, 8), at: at(r.parked.positions, d) }), r.parked.total);
    ui.verdict.textContent =
      mobile <= fixed
        ? t('stationary.moving-better', { fixed: percent((fixed - mobile) / fixed), parked: percent((r.parked.total - mobile) / r.parked.total) })
        : t('stationary.fixed-better', { by: percent((mobile - fixed) / mobile), at: at(placement.positions, d), from: at(r.parked.positions, d) });
    bars.invalidate();
    describeCanvas($('stationary-plot'), t('describe.stationary', { mobile: sig(mobile, 6), fixed: sig(fixed, 6), at: at(placement.positions, d), parked: sig(r.parked.total, 6) }));
  }

  async function place(job, r) {
    say(t('stationary.finding'), 'solving');
    const m = r.scenario.actuators.length;
    const square = r.scenario.dimension === 2;
    const progress = (p) => {
      if (!job.live()) return;
      const axis = square ? ` (${'xy'[p.axis]})` : '';
      const where = m > 1 || square ? t('stationary.where', { sweep: p.sweep + 1, actuator: p.actuator + 1, m, axis }) : '';
      say(t('stationary.progress', { evaluations: p.evaluations, where, cost: sig(p.cost, 6) }), 'solving');
    };
    const { placement, seconds } = await job.task({ type: 'placement', scenario: JSON.stringify(r.scenario), knownIc: r.knownIc }, progress);
    if (!job.live()) return;
    shown = { r, placement };
    render();
    say(t('stationary.done', { time: duration(seconds) }), 'done');
  }

  return {
    update(r) {
      jobs.run(r.seq, (job) => place(job, r));
    },
    stop: panel.stop,
  };
}
