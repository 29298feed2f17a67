// The Result panel: the shown result's costs, λmax and eigen-gap, how it was solved, the
// closed-loop check, its optimality certificate (also beside the cost: certificate.js) and
// every start's cost; and the editor's "Use the worst-case z₀" button.

import { certificateOf, describe } from './certificate.js';
import { $, byIds, duration, put, row, sig } from './format.js';
import { startLabel, t, terminationWords } from './i18n.js';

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
      put(error, t('result.not-estimated'));
      error.title = t('result.estimate-failed', { message: estimate.error });
    } else {
      put(error, t('result.error-bars', { modes: e.modes === null ? '?' : sig(e.modes, 2), time: sig(e.time, 2) }), e.modes ?? e.time);
      error.title =
        e.modes === null
          ? t('result.error-bars.max', { n: e.refined_modes })
          : t('result.error-bars.explain', { n: e.refined_modes });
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
      put($('certificate'), t(best.problem === 'AP' ? 'result.no-certificate' : 'result.no-certificate.p1'));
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
    put(error, t('result.estimating'));
    error.title = t('result.estimating.title');
    delete error.dataset.seq;
    $('cost-total').dataset.seq = String(r.seq);
    $('cost-total').dataset.starts = r.scenario.actuators.map((a) => a.start).join(' ');
    put($('cost-pde'), sig(best.cost.pde, 10), best.cost.pde);
    put($('cost-mobility'), sig(best.cost.mobility, 10), best.cost.mobility);
    showCertificate(best);
    put($('lambda-max'), sig(best.lambda_max, 10), best.lambda_max);
    const rel = best.eigen_gap / Math.abs(best.lambda_max);
    put($('eigen-gap'), t('result.eigen-gap', { gap: sig(best.eigen_gap, 4), rel: sig(rel, 3) }), best.eigen_gap);
    put($('problem'), t(best.problem === 'AP' ? 'result.problem.ap' : 'result.problem.p1'));
    put($('best-start'), best.smoothed ? t('result.smoothed', { start: startLabel(best.start) }) : startLabel(best.start));
    const all = r.runs.reduce((n, run) => n + run.iterations, 0);
    put($('iterations'), `${best.iterations} / ${all}`);
    put($('termination'), terminationWords(best.termination));
    const solveTime = $('solve-time');
    const how = r.warm ? t('result.warm') : t(r.workers === 1 ? 'result.multistart.one' : 'result.multistart.other', { n: r.workers });
    put(solveTime, `${duration(r.seconds)} (${how})`, r.seconds);
    solveTime.dataset.mode = r.warm ? 'warm' : `cold-${r.workers}`;
    solveTime.dataset.followed = String(r.followed);
    solveTime.dataset.latency = String(r.latency);
    solveTime.dataset.timing = JSON.stringify(r.timing ?? null); // where its time went (pool.js): for tools
    put($('parked'), `J = ${sig(r.parked.total, 6)}`, r.parked.total);
    const { sim } = r;
    const err = Math.abs(sim.cost - sim.predicted_cost) / Math.max(1e-300, Math.abs(sim.predicted_cost));
    put($('closed-loop'), t('result.closed-loop', { cost: sig(sim.cost, 8), err: sig(err, 2) }), err);
    $('closed-loop').dataset.predicted = String(sim.predicted_cost); // z₀ᵀ S_N(0) z₀ of the guidance simulated: for tests
    gapWarning.hidden = !r.gapSmall; // the library's optimize::GAP_TOLERANCE, as its smoothing
    gapWarning.textContent = r.gapSmall
      ? t('result.gap-small', { rel: sig(rel, 2) })
      : '';
    $('runs').tBodies[0].replaceChildren(
      ...r.runs.map(({ start, cost, iterations, image_of: of }) => {
        // A start a symmetry maps onto an earlier one is not run: its solution is that one's mapped.
        const tr = row([startLabel(start), sig(cost, 10), of === undefined ? String(iterations) : [`${iterations} *`, iterations]]);
        if (of !== undefined) tr.cells[2].title = t('result.image', { of });
        if (start === best.start) tr.className = 'best';
        return tr;
      }),
    );
    const images = r.runs.filter((run) => run.image_of !== undefined);
    $('runs-note').hidden = images.length === 0;
    $('runs-note').textContent = images.length
      ? t('result.images', { n: images.length, runs: r.runs.length, list: images.map((run) => t('result.image-of', { start: run.start, of: run.image_of })).join(', ') })
      : '';
  });
}
