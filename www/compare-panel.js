// What the three comparison panels share: a status line and a one-at-a-time job each (in the
// app's job queue), and the scenario with another initial condition.

import { $, sig, status } from './format.js';

export const GRID_POINTS = 2; // the panels draw no field, only ‖Z(t)‖ and ξ(t)
const PAUSED = 'Paused while the solver runs; redone when it has finished.';

export const percent = (x) => `${sig(100 * x, 3)} %`;

// ∫ û v̂ for the piecewise-linear interpolants of samples u, v on a uniform grid of [0, 1]:
// Σ h(u_j v_j + (u_j v_{j+1} + u_{j+1} v_j)/2 + u_{j+1} v_{j+1})/3 (for u = v the 1D panel's
// h(a² + ab + b²)/3).
function inner(u, v) {
  let sum = 0;
  for (let j = 0; j + 1 < u.length; j++) sum += (u[j] * v[j] + (u[j] * v[j + 1] + u[j + 1] * v[j]) / 2 + u[j + 1] * v[j + 1]) / 3;
  return sum / (u.length - 1);
}

/**
 * The L² norm of painted samples' interpolant: piecewise linear on a uniform grid of [0, 1]
 * (an array), or bilinear on one of [0, 1]² (rows, first row y = 0): the same rule along y
 * with the rows' inner products in x.
 */
export function sampleNorm(z) {
  if (!Array.isArray(z[0]) && !ArrayBuffer.isView(z[0])) return Math.sqrt(inner(z, z));
  let sum = 0;
  for (let j = 0; j + 1 < z.length; j++) sum += (inner(z[j], z[j]) + inner(z[j], z[j + 1]) + inner(z[j + 1], z[j + 1])) / 3;
  return Math.sqrt(sum / (z.length - 1));
}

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
      if (job.live()) line.textContent = `${what}: ${p.finished}/${p.starts} starts done, best ${sig(p.cost, 6)}…`;
    });
  return { section, say, jobs, stop, solveP1, PAUSED };
}
