// UI wiring: sends solve/cancel requests to the worker and shows what it reports.
// <body data-state> is one of loading, ready, solving, done, cancelled, error, failed.

import { duration, sig } from './format.js';
import { createPlot } from './plot.js';

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('status'),
  scenario: $('scenario'),
  knownIc: $('known-ic'),
  multistart: $('multistart'),
  warmStart: $('warm-start'),
  solve: $('solve'),
  cancel: $('cancel'),
  progress: $('progress'),
  runs: document.querySelector('#runs tbody'),
};
const fields = {
  total: $('cost-total'),
  pde: $('cost-pde'),
  mobility: $('cost-mobility'),
  lambdaMax: $('lambda-max'),
  eigenGap: $('eigen-gap'),
  problem: $('problem'),
  start: $('best-start'),
  termination: $('termination'),
  iterations: $('iterations'),
  seconds: $('seconds'),
};
const plot = createPlot($('plot'));

let nextId = 1;
let job = null; // the solve whose messages we show: {id, horizon, progressCount, last, cancelling}
let lastGuidance = null; // flat K·m guidance of the last result, for a warm start

function setState(state) {
  document.body.dataset.state = state;
  ui.solve.disabled = state === 'loading' || state === 'failed';
  ui.cancel.disabled = state !== 'solving';
}

function setProgress(text, kind = '') {
  ui.progress.textContent = text;
  ui.progress.className = `progress ${kind}`.trim();
}

function clearResult() {
  for (const el of Object.values(fields)) el.textContent = '—';
  ui.runs.replaceChildren();
}

function showResult({ best, runs }, seconds) {
  fields.total.textContent = sig(best.cost.total, 10);
  fields.pde.textContent = sig(best.cost.pde, 10);
  fields.mobility.textContent = sig(best.cost.mobility, 10);
  fields.lambdaMax.textContent = sig(best.lambda_max, 10);
  fields.eigenGap.textContent = sig(best.eigen_gap, 6);
  fields.problem.textContent = best.smoothed ? `${best.problem} (smoothed λ_max)` : best.problem;
  fields.start.textContent = best.start;
  fields.termination.textContent = best.termination.replaceAll('_', ' ');
  const all = runs.reduce((n, [, , iterations]) => n + iterations, 0);
  fields.iterations.textContent = `${best.iterations} / ${all}`;
  fields.seconds.textContent = duration(seconds);
  ui.runs.replaceChildren(
    ...runs.map(([label, cost, iterations]) => {
      const tr = document.createElement('tr');
      for (const text of [label, sig(cost, 10), String(iterations)]) {
        const td = document.createElement('td');
        td.textContent = text;
        tr.append(td);
      }
      if (label === best.start) tr.className = 'best';
      return tr;
    }),
  );
}

function describeStep(p) {
  const best = p.best_cost == null ? '' : ` · best so far ${sig(p.best_cost, 8)}`;
  return `Start ${p.start + 1}/${p.starts} (${p.label}) · iteration ${p.iteration} · cost ${sig(p.cost, 8)}${best}`;
}

function solve({ scenario, knownIc, multistart, warmStart }) {
  job = { id: nextId++, horizon: 1, progressCount: 0, last: null };
  ui.progress.dataset.count = '0';
  clearResult();
  setState('solving');
  setProgress('Starting…');
  worker.postMessage({ type: 'solve', id: job.id, scenario, knownIc, multistart, warmStart });
}

function solveFromForm() {
  solve({
    scenario: ui.scenario.value.trim() || '{}',
    knownIc: ui.knownIc.checked,
    multistart: ui.multistart.checked,
    warmStart: ui.warmStart.checked && lastGuidance ? lastGuidance : undefined,
  });
}

const handlers = {
  ready({ version }) {
    ui.status.textContent = `Solver ready (v${version})`;
    setState('ready');
    // The paper's example, solved once on load.
    ui.scenario.value = '{}';
    ui.knownIc.checked = false;
    ui.multistart.checked = true;
    solveFromForm();
  },
  started({ scenario }) {
    job.horizon = scenario.horizon;
  },
  progress(p) {
    job.progressCount += 1;
    job.last = p;
    ui.progress.dataset.count = String(job.progressCount);
    if (!job.cancelling) setProgress(describeStep(p));
    plot.show(p.trajectory, job.horizon);
  },
  result({ result, seconds }) {
    showResult(result, seconds);
    plot.show(result.best.trajectory, job.horizon);
    lastGuidance = result.best.guidance.flat();
    ui.warmStart.disabled = false;
    const all = result.runs.reduce((n, [, , iterations]) => n + iterations, 0);
    const starts = result.runs.length;
    setProgress(`Done in ${duration(seconds)}: ${starts} start${starts === 1 ? '' : 's'}, ${all} iterations.`, 'done');
    setState('done');
    job = null;
  },
  cancelled() {
    const p = job.last;
    setProgress(p ? `Cancelled at start ${p.start + 1}/${p.starts}, iteration ${p.iteration}.` : 'Cancelled.', 'cancelled');
    setState('cancelled');
    job = null;
  },
  error({ message }) {
    setProgress(`Error: ${message}`, 'error');
    setState('error');
    job = null;
  },
};

const worker = new Worker('./worker.js', { type: 'module' });
worker.onmessage = ({ data }) => {
  if (data.type === 'ready') return handlers.ready(data);
  if (data.type === 'error' && data.id == null) {
    ui.status.textContent = `The solver failed to load: ${data.message}`;
    setState('failed');
    return;
  }
  // Messages of a solve we replaced or abandoned are stale.
  if (job && data.id === job.id) handlers[data.type]?.(data);
};
worker.onerror = (event) => {
  ui.status.textContent = `The solver failed to load${event.message ? `: ${event.message}` : '.'}`;
  setState('failed');
};

ui.solve.addEventListener('click', solveFromForm);
ui.cancel.addEventListener('click', () => {
  if (!job) return;
  job.cancelling = true;
  worker.postMessage({ type: 'cancel', id: job.id });
  setProgress('Cancelling…');
});
