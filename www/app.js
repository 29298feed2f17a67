// The one object the page's modules talk through; a new module plugs in here and nowhere else
// (it reads and writes no other module's DOM). main.js builds it and hands it to every setup(app).
//
// What the page shows is in one store (store.js), app.store: a module that changes it calls
// app.store.set(patch); a view or module that shows it subscribes (app.store.watch(keys, fn))
// and redraws itself when a field it draws has changed. Nothing else carries state between
// modules: the <body> data attributes below are readouts of the store for tests and styling,
// written here and only here, and read by no module.
//
//   app.store.get() fields           set by                  what
//     state      loading, ready,     solve.js                the solve's state (body[data-state])
//                solving, done, cancelled, invalid, error, failed
//     pending    boolean             solve.js                an edit's solve is due or being
//                                                            validated (body[data-pending])
//     edit       {seq, key, complete, solve.js               the last validated edit (each one,
//                knownIc}                                    the same scenario again too): its
//                                                            complete scenario (links.js follows it)
//     result     {seq, scenario, knownIc, best, sim, …}      the shown result with its closed
//                                    solve.js                loop (views.js, result.js, …)
//     estimate   {result, value,     solve.js                the shown result's error bars
//                error}                                      (value, or error: their message)
//     live       {trajectory, horizon, dimension} | null     the leading start while a solve
//                                    solve.js                runs
//     history    Map label → {start, points}  solve.js       each start's cost per iteration
//     bestCost   number | null       solve.js                the best cost so far
//     starts     ξᵢ(0) (x, or [x, y]) main.js, solve.js      the editor's starts (drag handles)
//     selected   index               main.js, solve.js       the actuator the keys move
//     time       index               player.js               the player's index into field_times
//     following  boolean             main.js                 a start is being dragged: its
//                                                            edits are not final
//     lesson     {lesson, step}      main.js (lessons.js)    the open lesson step (0-based)
//                | null
//     present, embed                 links.js                the projector mode, the embed view
//                                                            (body[data-present], [data-embed])
//     editorOpen boolean             main.js                 the narrow screen's editor is shown
//                                                            (body[data-editor-open])
//     dropping   boolean             exports.js              a file is dragged over the page
//                                                            (body[data-dropping])
//
//   app.pool, app.workers           the worker pool (pool.js) and how many workers it has
//   app.jobs                        the one queue of worker tasks (jobs.js): panels, sweep
//   app.editor                      the form (editor.js)
//   app.formatKnown                 resolves once the library's format is known (knowFormat())
//   app.scenarioText()              the editor's scenario JSON as it is (may be invalid)
//   app.loadScenario(text, knownIc, {cold, errorAt}), app.requestSolve({cold}),
//   app.cancelSolve(), app.setState(s), app.setProgress(text, kind)   (solve.js)
//   app.player: {toggle(), step(dk), scrub(t)}              (player.js)
//   app.banner: show(text, owner, {reveal}), hide(owner)    the page's one banner; hide(owner)
//                                    hides it only while it shows that owner's text

import { $ } from './format.js';
import { createStore } from './store.js';

/**
 * While a start is dragged (`following`), what a result or an edit brings besides the
 * result itself — the link and the JSON box (links.js), the cost's error bars (solve.js) —
 * waits until this long has passed without a newer one: a drag's re-solves come up to 20 a
 * second, and a held pointer still gets them.
 */
export const FOLLOW_QUIET_MS = 300;

/** What the page shows before anything is loaded (see the table above). */
const INITIAL = {
  state: 'loading',
  pending: false,
  edit: null,
  result: null,
  estimate: null,
  live: null,
  history: new Map(),
  bestCost: null,
  starts: [0.5],
  selected: 0,
  time: 0,
  following: false,
  lesson: null,
  present: false,
  embed: false,
  editorOpen: false,
  dropping: false,
};

// The store's fields that <body> shows, as data attributes: a string value, or present/absent.
const READOUTS = { state: 'data-state', pending: 'data-pending', present: 'data-present', embed: 'data-embed', editorOpen: 'data-editor-open', dropping: 'data-dropping' };

function showReadouts(state, changed = Object.keys(READOUTS)) {
  for (const key of changed) {
    const name = READOUTS[key];
    if (!name) continue;
    const v = state[key];
    if (typeof v === 'string') document.body.setAttribute(name, v);
    else document.body.toggleAttribute(name, Boolean(v));
  }
}

export function createApp({ workers }) {
  let knowFormat;
  const banner = { el: $('banner'), text: $('banner-text'), owner: null };
  $('banner-close').addEventListener('click', () => app.banner.hide());
  const store = createStore(INITIAL);
  showReadouts(store.get());
  store.subscribe((state, changed) => showReadouts(state, changed));
  const app = {
    workers,
    store,
    formatKnown: new Promise((resolve) => (knowFormat = resolve)),
    knowFormat: () => knowFormat(),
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
