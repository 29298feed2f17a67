// Start-up: builds the app object and its store (app.js), the pool, the editor and the views
// (each subscribed to the store fields it draws), and hands the app to each module: solve.js
// (the solve state machine), result.js, links.js, player.js, and the panels beyond the solve
// (compare.js, exports.js, sweep.js). Here too: dragging the starts, the editor toggle, the
// About panel and the page's keyboard shortcuts.

import { fillAbout, openAbout } from './about.js';
import { createApp } from './app.js';
import { drawCharts } from './chart.js';
import { setupDescriptions } from './describe.js';
import { createEditor } from './editor.js';
import { $ } from './format.js';
import { followLinkLanguage, setupLanguageSwitch, t, translatePage } from './i18n.js';
import { attachSquareDragging, attachStartDragging } from './interact.js';
import { createJobs } from './jobs.js';
import { setupLede } from './lede.js';
import { createLessons, lessonFor } from './lessons.js';
import { setupLinks } from './links.js';
import { setupPlayer } from './player.js';
import { createPool } from './pool.js';
import { setupResult } from './result.js';
import { PRESETS, draftFromScenario, presetIndex, useSchema } from './scenario.js';
import { attachShortcuts } from './shortcuts.js';
import { setupSolve } from './solve.js';
import { createCostView, createInitialView, createMapView, createNormView, createProfileView } from './views.js';

translatePage(); // the static text of index.html, in the page's language, before anything else writes
setupLanguageSwitch($('language'));

const requested = Number(new URLSearchParams(location.search).get('workers'));
const app = createApp({ workers: Math.max(1, Math.min(4, requested || navigator.hardwareConcurrency || 2)) });
const { store } = app;
const W = app.workers;
const status = $('status');
const about = $('about');

// The views (views.js) draw the store's fields and subscribe to them.
const views = {
  cost: createCostView($('cost-plot'), store),
  map: createMapView($('map'), store),
  profile: createProfileView($('profile'), store),
  norms: createNormView($('norms'), store),
  initial: createInitialView($('initial'), store),
};

app.editor = createEditor($('editor'), {
  onChange(reason) {
    store.set({ starts: app.editor.starts() });
    if (reason === 'input') app.debounce();
    else app.requestSolve(); // a changed m or K makes it a cold multistart by itself
  },
  onSelect(i) {
    store.set({ selected: i });
  },
});

// The pool's state on its status line, for tools and tests: a replacement worker ready, the
// panels' tasks all answered (those waiting in the job queue count too).
const showStatus = () => {
  const { workers, ready, tasks } = app.pool.status();
  Object.assign(status.dataset, { workers: String(workers), ready: String(ready), tasks: String(tasks + app.jobs.waiting()) });
};
app.pool = createPool(
  W,
  (event) => {
    if (event.type === 'failed') {
      app.setState('failed');
      app.banner.show(t('pool.failed', { message: event.message }));
    } else if (!event.interrupted) {
      // An idle worker died (a solve it was running reports that itself).
      app.banner.show(t('pool.restarted', { message: event.message }));
    }
  },
  () => app.jobs && showStatus(),
);
app.jobs = createJobs(app, showStatus);

// The views' headings follow the dimension of the result they show.
store.watch(['result'], ({ result: r }) => {
  const two = r.scenario.dimension === 2;
  $('map-heading').textContent = t(two ? 'page.map-heading.2d' : 'page.map-heading');
  $('map-caption').textContent = t(two ? 'page.map-caption.2d' : 'page.map-caption');
  $('profile-heading-text').textContent = t(two ? 'page.profile-heading-text.2d' : 'page.profile-heading-text');
  $('ic-heading').textContent = t(two ? 'page.ic-heading.2d' : 'page.ic-heading');
  $('map').setAttribute('aria-label', t(two ? 'page.map.aria.2d' : 'page.map.aria'));
});
// The page opens until its first result, or until the opening ends without one, or until
// OPENING_MS from the navigation (a long opening solve, a 2D link, shows its progress then).
// Until then the charts are not drawn (chart.js), and the panels beyond the solve wait (below).
const OPENING_MS = 1500;
let openingEnded;
const opening = new Promise((resolve) => (openingEnded = resolve));
const opened = store.watch(['state'], ({ state }) => {
  if (['loading', 'ready', 'solving'].includes(state)) return;
  opened();
  openingEnded();
});
setTimeout(openingEnded, Math.max(0, OPENING_MS - performance.now()));
opening.then(drawCharts);
setupSolve(app);
setupResult(app);
setupDescriptions(app); // the charts in words, and the announcement of each final result
setupLede(app);
setupPlayer(app);
// The lesson (lessons.js): a step loads its scenario; the link follows the open step.
app.lessons = createLessons($('lesson'), {
  load: (text, knownIc) => app.loadScenario(text, knownIc, { cold: true }),
  onStep: (at) => store.set({ lesson: at }),
});
// The Lesson button: the open step, else the first step of the lesson on the edited model.
$('lesson-open').addEventListener('click', () =>
  app.lessons.open(app.lessons.active() ?? { lesson: lessonFor(JSON.parse(app.scenarioText()).dimension ?? 1), step: 0 }),
);
const links = setupLinks(app);
// The panels beyond the solve (the comparisons, the exports and import, Fig. 1's sweep) are
// not needed for the first result: their modules load during the opening, and they are set up
// as it ends (in the same task, so that nothing sees the page opened without them). A panel
// that watches a store field is told its value then, if it has changed since the start: the
// first result, the state.
const initial = store.get();
const caughtUp = Object.create(app, {
  store: {
    value: {
      ...store,
      watch(keys, fn) {
        const off = store.watch(keys, fn);
        const now = store.get();
        if (keys.some((k) => now[k] !== initial[k])) fn(now, new Set(keys.filter((k) => now[k] !== initial[k])));
        return off;
      },
    },
  },
});
// Their modules are asked for once the workers are ready, so that their fetch and compile
// stay out of the workers' start-up.
const later = app.pool.ready.catch(() => {}).then(() => Promise.all([import('./compare.js'), import('./exports.js'), import('./sweep.js')]));
Promise.all([later, opening]).then(([[compare, exports, sweep]]) => {
  compare.setupCompare(caughtUp);
  exports.setupExports(caughtUp);
  sweep.setupSweep(caughtUp);
});

const dragHooks = {
  starts: () => store.get().starts,
  selected: () => store.get().selected,
  select(i) {
    store.set({ selected: i });
  },
  move(i, xi, final) {
    store.set({ following: !final }); // links.js leaves the link and the JSON box until the drag ends
    app.editor.setStart(i, xi, { following: !final });
    store.set({ starts: app.editor.starts() });
    if (final) app.requestSolve();
    else app.throttle();
  },
  scrub: (t) => app.player.scrub(t),
  step: (dk) => app.player.step(dk),
  togglePlay: () => app.player.toggle(),
};
for (const view of [views.map, views.norms]) attachStartDragging(view, dragHooks);
attachSquareDragging(views.map, dragHooks);

// On a narrow screen the editor is shown on request (style.css), so the result comes first.
const editorToggle = $('editor-toggle');
editorToggle.addEventListener('click', () => {
  const open = !store.get().editorOpen;
  store.set({ editorOpen: open });
  editorToggle.setAttribute('aria-expanded', String(open));
  editorToggle.textContent = t(open ? 'page.editor-toggle.hide' : 'page.editor-toggle');
  if (open) $('editor').scrollIntoView({ block: 'start' });
});

// The projector mode (&present, the Present button): the views for a room; the arrow keys step
// through the lesson's steps when one is open, else through the presets.
const presentToggle = $('present-toggle');
presentToggle.addEventListener('click', () => links.setPresent(!store.get().present));
const showPresent = ({ present }) => presentToggle.setAttribute('aria-pressed', String(present));
store.watch(['present'], showPresent);
showPresent(store.get());
function stepShow(d) {
  if (app.lessons.active() !== null) return app.lessons.step(d);
  const at = presetIndex(JSON.parse(app.scenarioText()), app.editor.knownIc);
  const next = PRESETS[(Math.max(0, at) + d + PRESETS.length) % PRESETS.length];
  return app.loadScenario(JSON.stringify(next.scenario), next.knownIc, { cold: true });
}
const presenting = () => store.get().present;

$('about-open').addEventListener('click', () => openAbout(about));
$('about-close').addEventListener('click', () => about.close());
attachShortcuts(document, {
  togglePlay: app.player.toggle,
  back: () => (presenting() ? stepShow(-1) : app.player.step(-1)),
  forward: () => (presenting() ? stepShow(1) : app.player.step(1)),
  solve: () => $('solve').disabled || app.requestSolve({ cold: true }),
  cancel: app.cancelSolve,
  help: () => openAbout(about, 'about-shortcuts-heading'),
});

app.pool.ready.then(
  async (version) => {
    performance.mark('pool-ready');
    // The library's scenario format: the editor, the About panel and the panels are built from it.
    useSchema(app.pool.schema);
    fillAbout(about);
    app.editor.setDraft(draftFromScenario({}));
    store.set({ starts: app.editor.starts() });
    app.knowFormat();
    status.textContent = t(W === 1 ? 'status.ready.one' : 'status.ready.other', { version, n: W });
    app.setState('ready');
    if (!(await links.openLink(t('link.fallback.paper')))) app.requestSolve({ cold: true });
    // A link pasted into the address bar of the open page changes only the hash.
    // A refused one is replaced by the link of what the page shows.
    window.addEventListener('hashchange', async () => {
      if (followLinkLanguage()) return; // the link names another language: the page reloads in it
      if (!(await links.openLink(t('link.fallback.previous')))) app.requestSolve();
    });
  },
  (e) => {
    status.textContent = t('status.failed', { message: e.message });
    app.setState('failed');
  },
);

// The built site (scripts/dist.mjs stamps <html data-build>) opens and solves offline after
// one visit; the development server's www/ has no service worker.
if (document.documentElement.dataset.build && 'serviceWorker' in navigator) {
  navigator.serviceWorker.register('./sw.js').catch((e) => console.warn(`offline use is not available: ${e.message}`));
}
