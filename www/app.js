// The one object the page's modules talk through; a new module plugs in here and nowhere else
// (it reads no other module's DOM). main.js builds it and hands it to every setup(app).
//
//   app.on(type, fn) → off()   listen; app.emit(type, ...args) tells every listener, in order:
//     'state'   (state)              body[data-state] changed (solve.js): loading, ready, solving,
//                                    done, cancelled, invalid, error, failed
//     'pending' (on)                 an edit's solve is due or being validated (body[data-pending])
//     'scenario' (complete, knownIc) a valid edit: its complete scenario (links.js follows it)
//     'result'  (result)             a result is shown (model.result, with its closed loop)
//     'estimate' (result)            its error bars have come (result.estimate, or
//                                    result.estimateError): not for a result a drag passed
//   app.pool, app.workers           the worker pool (pool.js) and how many workers it has
//   app.jobs                        the one queue of worker tasks (jobs.js): panels, sweep
//   app.model, app.redraw(...names) what the views draw (views.js) and redrawing them
//   app.editor                      the form (editor.js)
//   app.following                   a start is being dragged (main.js): its edits are not final
//   app.formatKnown                 resolves once the library's format is known (knowFormat())
//   app.scenarioText()              the editor's scenario JSON as it is (may be invalid)
//   app.loadScenario(text, knownIc, {cold, errorAt}), app.requestSolve({cold}),
//   app.cancelSolve(), app.setState(s), app.setProgress(text, kind)   (solve.js)
//   app.player: {toggle(), step(dk), scrub(t)}              (player.js)
//   app.banner: show(text, owner, {reveal}), hide(owner)    the page's one banner; hide(owner)
//                                    hides it only while it shows that owner's text

import { $ } from './format.js';

/**
 * While a start is dragged (app.following), what a result or an edit brings besides the
 * result itself — the link and the JSON box (links.js), the cost's error bars (solve.js) —
 * waits until this long has passed without a newer one: a drag's re-solves come up to 20 a
 * second, and a held pointer still gets them.
 */
export const FOLLOW_QUIET_MS = 300;

export function createApp({ workers }) {
  const listeners = new Map();
  let knowFormat;
  const banner = { el: $('banner'), text: $('banner-text'), owner: null };
  $('banner-close').addEventListener('click', () => app.banner.hide());
  const app = {
    workers,
    following: false,
    formatKnown: new Promise((resolve) => (knowFormat = resolve)),
    knowFormat: () => knowFormat(),
    on(type, fn) {
      if (!listeners.has(type)) listeners.set(type, new Set());
      listeners.get(type).add(fn);
      return () => listeners.get(type).delete(fn);
    },
    emit(type, ...args) {
      for (const fn of listeners.get(type) ?? []) fn(...args);
    },
    banner: {
      show(text, owner = null, { reveal = false } = {}) {
        banner.text.textContent = text;
        banner.owner = owner;
        banner.el.hidden = false;
        if (reveal) banner.el.scrollIntoView({ block: 'nearest' });
      },
      hide(owner) {
        if (owner === undefined || banner.owner === owner) banner.el.hidden = true;
      },
    },
  };
  return app;
}
