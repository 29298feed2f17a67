// What the three comparison panels share: a status line and a one-at-a-time job each (in the
// app's job queue), and the scenario with another initial condition.

import { $, sig, status } from './format.js';
import { t } from './i18n.js';
import { sampling } from './scenario.js';

/** The closed loop's points for a panel that draws no field, only ‖Z(t)‖ and ξ(t) (the library's fewest). */
export const noField = () => sampling().fewest_points;

const PAUSED = t('panel.paused');

export const percent = (x) => `${sig(100 * x, 3)} %`;

function withoutIc(scenario) {
  const copy = { ...scenario };
  delete copy.initial_condition;
  return copy;
}
export const sameProblemData = (a, b) => JSON.stringify(withoutIc(a)) === JSON.stringify(withoutIc(b));
export const withIc = (scenario, ic) => JSON.stringify({ ...withoutIc(scenario), initial_condition: ic });

/**
 * The panel #compare-NAME with its status line #NAME-status: `say(text, state)` (its
 * data-state: waiting, solving, done, error, unavailable), `jobs` (jobs.js `single`, whose
 * failure is said as `failure: message`), `stop()`, which pauses unfinished work, and
 * `solveP1(job, scenario, warmStart, what)`: P1 from the default starts and `warmStart`, its
 * progress on the status line as `what: …`.
 */
export function createPanel(app, name, failure) {
  const section = $(`compare-${name}`);
  const line = $(`${name}-status`);
  const say = (text, state) => {
    status(line, text, { done: 'done', error: 'error' }[state]);
    section.dataset.state = state;
  };
  const jobs = app.jobs.single(name, (e) => say(`${failure}: ${e.message}`, 'error'));
  const stop = () => {
    if (jobs.stop()) say(PAUSED, 'waiting');
  };
  const solveP1 = (job, scenario, warmStart, what) =>
    job.task({ type: 'optimize', scenario, knownIc: true, multistart: true, warmStart }, (p) => {
      if (job.live()) line.textContent = t('panel.p1-progress', { what, finished: p.finished, starts: p.starts, cost: sig(p.cost, 6) });
    });
  return { section, say, jobs, stop, solveP1, PAUSED };
}
