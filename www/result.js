// The Result panel: the shown result's costs, λmax and eigen-gap, how it was solved, the
// closed-loop check, its optimality certificate (also beside the cost: certificate.js) and
// every start's cost; and the editor's "Use the worst-case z₀" button.

import { certificateOf, describe } from './certificate.js';
import { $, byIds, duration, put, row, sig } from './format.js';

export function setupResult(app) {
  const { store } = app;
  const useWorst = $('use-worst');
  const gapWarning = $('gap-warning');
  useWorst.addEventListener('click', () => {
    const { result } = store.get();
    if (!result) return;
    app.editor.setInitialCondition('coefficients', result.best.worst_case_ic);
    app.editor.knownIc = true;
    app.requestSolve();
  });

  // The cost's error bars (src/accuracy.rs): the change at 2N modes and at half the step.
  // data-seq: the result they belong to.
  store.watch(['estimate'], ({ estimate }) => {
    if (!estimate) return; // a new result's, which shows "estimating…"
    const { result: r, value: e } = estimate;
    const error = $('cost-error');
    if (!e) {
      put(error, 'not estimated');
      error.title = `The error bars could not be computed: ${estimate.error}`;
    } else {
      put(error, `modes ±${e.modes === null ? '?' : sig(e.modes, 2)}, time ±${sig(e.time, 2)}`, e.modes ?? e.time);
      error.title =
        e.modes === null
          ? `N = ${e.refined_modes} is the most modes: the mode error is not estimated. Time: the change when the step is halved.`
          : `Modes: the change of this guidance's cost at ${e.refined_modes} modes (a lower bound on the error against the PDE). Time: the change when the step is halved.`;
    }
    error.dataset.seq = String(r.seq);
  });

  // The certificate beside the cost (its verdict, multiplicity and stationarity, each part's
  // number in its data-value; the explanation as the tooltip) and in the Result panel. Absent
  // for P1 and for a result that carries none.
  const cert = byIds('certificate', 'verdict multiplicity stationarity measure');
  function showCertificate(best) {
    const c = certificateOf(best);
    const line = $('cost-certificate');
    line.hidden = !c;
    if (!c) {
      delete line.dataset.verdict;
      delete line.dataset.source;
      put($('certificate'), best.problem === 'AP' ? '— (this result carries no certificate)' : '— (P1: only an AP result carries one)');
      put($('certificate-explain'), '');
      return;
    }
    const d = describe(c);
    line.dataset.verdict = d.verdict;
    line.dataset.source = c.legacy ? 'top_eigenspace' : 'certificate';
    put(cert.verdict, d.lead ? `${d.lead}: ` : '');
    put(cert.multiplicity, String(d.multiplicity), d.multiplicity);
    put(cert.stationarity, d.stationarityText, d.stationarity);
    put(cert.measure, d.measure);
    line.title = d.explain;
    put($('certificate'), d.line, d.stationarity);
    put($('certificate-explain'), d.explain);
  }

  store.watch(['result'], ({ result: r }) => {
    const { best } = r;
    useWorst.disabled = false;
    put($('cost-total'), sig(best.cost.total, 10), best.cost.total);
    const error = $('cost-error');
    put(error, 'estimating…');
    error.title = 'The error bars of this cost come once it is shown (not while a drag goes on).';
    delete error.dataset.seq;
    $('cost-total').dataset.seq = String(r.seq);
    $('cost-total').dataset.starts = r.scenario.actuators.map((a) => a.start).join(' ');
    put($('cost-pde'), sig(best.cost.pde, 10), best.cost.pde);
    put($('cost-mobility'), sig(best.cost.mobility, 10), best.cost.mobility);
    showCertificate(best);
    put($('lambda-max'), sig(best.lambda_max, 10), best.lambda_max);
    const rel = best.eigen_gap / Math.abs(best.lambda_max);
    put($('eigen-gap'), `${sig(best.eigen_gap, 4)} (${sig(rel, 3)} of λmax)`, best.eigen_gap);
    put($('problem'), best.problem === 'AP' ? 'AP (worst-case z₀)' : 'P1 (given z₀)');
    put($('best-start'), best.smoothed ? `${best.start} (smoothed λmax)` : best.start);
    const all = r.runs.reduce((n, run) => n + run.iterations, 0);
    put($('iterations'), `${best.iterations} / ${all}`);
    put($('termination'), best.termination.replaceAll('_', ' '));
    const solveTime = $('solve-time');
    put(solveTime, `${duration(r.seconds)} (${r.warm ? 'warm start' : `multistart, ${r.workers} worker${r.workers === 1 ? '' : 's'}`})`, r.seconds);
    solveTime.dataset.mode = r.warm ? 'warm' : `cold-${r.workers}`;
    solveTime.dataset.followed = String(r.followed);
    solveTime.dataset.latency = String(r.latency);
    solveTime.dataset.timing = JSON.stringify(r.timing ?? null); // where its time went (pool.js): for tools
    put($('parked'), `J = ${sig(r.parked.total, 6)}`, r.parked.total);
    const { sim } = r;
    const err = Math.abs(sim.cost - sim.predicted_cost) / Math.max(1e-300, Math.abs(sim.predicted_cost));
    put($('closed-loop'), `${sig(sim.cost, 8)} (${sig(err, 2)} relative)`, err);
    $('closed-loop').dataset.predicted = String(sim.predicted_cost); // z₀ᵀ S_N(0) z₀ of the guidance simulated: for tests
    gapWarning.hidden = !r.gapSmall; // the library's optimize::GAP_TOLERANCE, as its smoothing
    gapWarning.textContent = r.gapSmall
      ? `The eigen-gap is small (${sig(rel, 2)} of λmax): the two largest eigenvalues of S_N(0) nearly cross, so λmax is barely differentiable here and the worst-case z₀ may switch between two shapes under a small edit.`
      : '';
    $('runs').tBodies[0].replaceChildren(
      ...r.runs.map(({ start, cost, iterations, image_of: of }) => {
        // A start a symmetry maps onto an earlier one is not run: its solution is that one's mapped.
        const tr = row([start, sig(cost, 10), of === undefined ? String(iterations) : [`${iterations} *`, iterations]]);
        if (of !== undefined) tr.cells[2].title = `The image of "${of}" under a symmetry of the scenario: its solution is that start's, mapped, not run again.`;
        if (start === best.start) tr.className = 'best';
        return tr;
      }),
    );
    const images = r.runs.filter((run) => run.image_of !== undefined);
    $('runs-note').hidden = images.length === 0;
    $('runs-note').textContent = images.length
      ? `* ${images.length} of the ${r.runs.length} starts are images of earlier ones under a symmetry of the scenario (${images.map((run) => `${run.start} of ${run.image_of}`).join(', ')}): their solutions are those starts' mapped, not run again.`
      : '';
  });
}
