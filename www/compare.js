// The paper's comparisons under the result, on the interval and on the square: known versus
// unknown z₀ (compare-known.js), a painted z₀ (compare-paint.js), mobile versus stationary
// (compare-stationary.js). Their work
// (worker tasks in app.jobs, and simulations) yields to the main solve: a solve starting
// cancels it, and it is redone for the result shown once the solve has ended.

import { knownVersusUnknown } from './compare-known.js';
import { paintedInitialCondition } from './compare-paint.js';
import { sameProblemData } from './compare-panel.js';
import { mobileVersusStationary } from './compare-stationary.js';

// A drag lands a warm result as soon as the last one is shown (every 100–200 ms on the paper
// example), and typing re-solves 150 ms after the last key:
// the panels' tasks start once results and edits have stopped coming for this long.
const SETTLE_MS = 300;

/** Builds the three panels and keeps them on the result shown (see app.js). */
export function setupCompare(app) {
  const panels = [knownVersusUnknown(app), paintedInitialCondition(app), mobileVersusStationary(app)];
  let latest = null; // the shown result
  let ap = null; // the AP result the panels use: the shown one, or the last of the same scenario
  let timer = 0; // pending start of the panels' work

  const update = () => {
    timer = 0;
    if (latest && !app.pool.busy() && !app.store.get().pending) for (const p of panels) p.update(latest, ap);
  };
  const later = () => {
    clearTimeout(timer);
    timer = setTimeout(update, SETTLE_MS);
  };
  app.store.watch(['result'], ({ result: r }) => {
    latest = r;
    if (r.best.problem === 'AP') ap = r;
    else if (ap && !sameProblemData(ap.scenario, r.scenario)) ap = null;
    later();
  });
  // A solve starting stops the panels' work (the tasks share its workers); once it has ended,
  // with a result or without (cancelled, failed), their work for the result shown is redone.
  app.store.watch(['state'], ({ state }) => {
    if (state !== 'solving') return later();
    clearTimeout(timer);
    timer = 0;
    for (const p of panels) p.stop();
  });
  // An edit means a solve is due (after its debounce): wait for it; once none is due (the
  // edit solved, refused, or the same scenario as shown), the panels' work is redone.
  app.store.watch(['pending'], ({ pending }) => {
    if (!pending || timer) later();
  });
}
