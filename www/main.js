// UI wiring: the editor's edits go to the worker pool (validate, then a warm or cold solve,
// then the closed-loop simulation); what comes back is put in the model and the views that
// show it are redrawn. <body data-state> is one of loading, ready (before the first solve),
// solving, done, cancelled, invalid, error, failed. <body data-pending> marks an edit whose
// solve has not started yet (debounced, or being validated): data-state is still the previous
// solve's until then.

import { fillAbout, openAbout } from './about.js';
import { setupCompare } from './compare.js';
import { createEditor } from './editor.js';
import { setupExports } from './exports.js';
import { duration, sig } from './format.js';
import { attachStartDragging } from './interact.js';
import { createPool } from './pool.js';
import { LinkError, PRESETS, decodeLink, oversize, diffFromDefaults, draftFromScenario, encodeLink, hasEmbedFlag, presetIndex, scenarioFromDraft, sizeMessage, useSchema, withEmbed } from './scenario.js';
import { attachShortcuts } from './shortcuts.js';
import { setupSweep } from './sweep.js';
import { createCostView, createInitialView, createMapView, createNormView, createProfileView } from './views.js';

const DEBOUNCE_MS = 150;
const PLAY_SECONDS = 6; // the whole horizon plays in this long

const $ = (id) => document.getElementById(id);
const ui = {
  status: $('status'),
  banner: $('banner'),
  bannerText: $('banner-text'),
  solve: $('solve'),
  cancel: $('cancel'),
  progress: $('progress'),
  preset: $('preset'),
  presetCaption: $('preset-caption'),
  openFull: $('open-full'),
  about: $('about'),
  json: $('scenario-json'),
  jsonError: $('json-error'),
  useWorst: $('use-worst'),
  play: $('play'),
  time: $('time'),
  timeValue: $('time-value'),
  gapWarning: $('gap-warning'),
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
  iterations: $('iterations'),
  termination: $('termination'),
  solveTime: $('solve-time'),
  parked: $('parked'),
  closedLoop: $('closed-loop'),
};

const requested = Number(new URLSearchParams(location.search).get('workers'));
const WORKERS = Math.max(1, Math.min(4, requested || navigator.hardwareConcurrency || 2));

// What the views draw (see views.js).
const model = {
  result: null,
  live: null,
  starts: [0.5],
  time: 0,
  selected: 0,
  history: new Map(),
  bestCost: null,
};

const views = {
  cost: createCostView($('cost-plot'), model),
  map: createMapView($('map'), model),
  profile: createProfileView($('profile'), model),
  norms: createNormView($('norms'), model),
  initial: createInitialView($('initial'), model),
};
const redraw = (...names) => names.forEach((n) => views[n].invalidate());

function setState(state) {
  document.body.dataset.state = state;
  ui.solve.disabled = state === 'loading' || state === 'failed';
  ui.cancel.disabled = state !== 'solving';
}

// An edit is pending while its debounce timer runs, while a loaded scenario (preset, link,
// JSON box, file) is validated, or while an edit is validated; recomputed from those three.
let validatingLoads = 0;
let validatingEdit = false;
function setPending() {
  document.body.toggleAttribute('data-pending', Boolean(timer) || validatingLoads > 0 || validatingEdit);
}

function setProgress(text, kind = '') {
  ui.progress.textContent = text;
  ui.progress.className = `progress ${kind}`.trim();
}

function showBanner(text) {
  ui.bannerText.textContent = text;
  ui.banner.hidden = false;
}
$('banner-close').addEventListener('click', () => {
  ui.banner.hidden = true;
});

// ---------------------------------------------------------------- the editor

const editor = createEditor($('editor'), {
  onChange(reason) {
    model.starts = editor.starts();
    redraw('map', 'norms');
    if (reason === 'input') debounce();
    else requestSolve(); // a changed m or K makes it a cold multistart by itself
  },
  onSelect(i) {
    model.selected = i;
    redraw('map', 'norms');
  },
});

let timer = 0;
function debounce() {
  clearTimeout(timer);
  timer = setTimeout(() => requestSolve(), DEBOUNCE_MS);
  setPending();
}
// While dragging: at most one re-solve per DEBOUNCE_MS, and one when the drag ends.
function throttle() {
  if (!timer) {
    timer = setTimeout(() => {
      timer = 0;
      requestSolve();
    }, DEBOUNCE_MS);
  }
  setPending();
}

PRESETS.forEach((preset, i) => ui.preset.append(new Option(preset.name, String(i))));
ui.preset.addEventListener('change', () => {
  const i = Number(ui.preset.value); // the "your own scenario" entry cannot be chosen
  showPreset(i);
  loadScenario(JSON.stringify(PRESETS[i].scenario), PRESETS[i].knownIc, { cold: true });
});

// The select names the preset the shown scenario is (after any edit or link), or none.
function showPreset(index) {
  ui.preset.value = index < 0 ? '' : String(index);
  ui.presetCaption.textContent = index < 0 ? 'Edited: not one of the presets.' : PRESETS[index].caption;
}

// Loads scenario text into the editor (after validating it) and solves it.
async function loadScenario(text, knownIc, { cold = false, errorAt = null } = {}) {
  validatingLoads += 1;
  setPending();
  const v = await pool.validate(text, knownIc).catch(() => null);
  validatingLoads -= 1;
  setPending(); // requestSolve below marks its own validation
  if (!v) return false;
  if (!v.ok) {
    if (errorAt) {
      errorAt.textContent = v.message;
      errorAt.hidden = false;
    } else {
      editor.showError(v.error);
    }
    return false;
  }
  editor.setDraft(draftFromScenario(v.scenario));
  editor.knownIc = knownIc;
  model.starts = editor.starts();
  model.selected = 0;
  redraw('map', 'norms');
  requestSolve({ cold });
  return true;
}

$('load-json').addEventListener('click', () => {
  ui.jsonError.hidden = true;
  const text = ui.json.value.trim() || '{}';
  const size = oversize(text);
  if (size !== null) {
    ui.jsonError.textContent = `The scenario is too large (${sizeMessage(size)}). Nothing was loaded.`;
    ui.jsonError.hidden = false;
    return;
  }
  loadScenario(text, editor.knownIc, { cold: true, errorAt: ui.jsonError });
});
$('copy-link').addEventListener('click', async () => {
  try {
    await navigator.clipboard.writeText(location.href);
    setProgress('Link copied.', 'done');
  } catch {
    setProgress(`Copy this link: ${location.href}`);
  }
});
ui.useWorst.addEventListener('click', () => {
  if (!model.result) return;
  editor.setInitialCondition('coefficients', model.result.best.worst_case_ic);
  editor.knownIc = true;
  requestSolve();
});

// ---------------------------------------------------------------- solving

let editSeq = 0; // the newest edit; older validations are dropped
let solveSeq = 0;
let current = null; // the solve in flight: {seq, key, scenario, text, knownIc, warm, t0}
let linkSeq = 0;

/**
 * Validates the draft and solves it: warm-started from the shown optimum when K, m and the
 * problem (AP or P1) are unchanged (and `cold` is not asked for), else a multistart over the
 * workers. A switch between AP and P1 is cold: AP's optimum is a stationary point of P1 at
 * AP's worst-case z₀ (the two gradients coincide there), so a warm P1 would not move from it.
 */
async function requestSolve({ cold = false } = {}) {
  clearTimeout(timer);
  timer = 0;
  const seq = ++editSeq;
  validatingEdit = true; // until this edit has a state of its own (below, or a newer edit's)
  setPending();
  const text = JSON.stringify(scenarioFromDraft(editor.draft));
  const knownIc = editor.knownIc;
  const t0 = performance.now();
  let v;
  try {
    v = await pool.validate(text, knownIc);
  } catch {
    if (seq === editSeq) {
      validatingEdit = false;
      setPending();
    }
    return; // the worker died; the pool has said so
  }
  if (seq !== editSeq) return;
  // Each branch below sets the state or keeps the one that holds; an edit typed meanwhile
  // is still pending (its debounce timer is running).
  validatingEdit = false;
  setPending();
  if (!v.ok) {
    editor.showError(v.error);
    if (current) {
      pool.cancel();
      current = null;
    }
    model.live = null;
    setState('invalid');
    setProgress(`Not solved: ${v.message}. The result shown is for the last valid scenario.`, 'error');
    redraw('norms');
    return;
  }
  editor.clearErrors();
  const complete = v.scenario;
  const key = JSON.stringify([complete, knownIc]);
  updateLink(complete, knownIc);
  if (!cold && current?.key === key) return; // already being solved
  const shown = model.result;
  if (!cold && !current && shown?.key === key) {
    setState('done');
    return;
  }
  const warm =
    !cold &&
    shown != null &&
    shown.knownIc === knownIc &&
    shown.scenario.intervals === complete.intervals &&
    shown.scenario.actuators.length === complete.actuators.length;
  startSolve({ key, scenario: complete, text, knownIc, warmStart: warm ? shown.best.guidance.flat() : null, t0 });
}

function startSolve({ key, scenario, text, knownIc, warmStart, t0 }) {
  const rec = { seq: ++solveSeq, key, scenario, text, knownIc, warm: Boolean(warmStart), t0, count: 0 };
  current = rec;
  model.history = new Map();
  model.bestCost = null;
  model.live = null;
  ui.progress.dataset.count = '0';
  delete ui.progress.dataset.starts;
  setState('solving');
  setProgress(rec.warm ? 'Re-solving from the previous optimum…' : `Multistart on ${WORKERS} worker${WORKERS === 1 ? '' : 's'}…`);
  redraw('cost');
  pool.solve(
    { scenario: text, knownIc, multistart: !rec.warm, warmStart: warmStart ?? undefined, workers: WORKERS },
    {
      progress: (summary, worker, report) => current === rec && onProgress(rec, summary, report),
      result: (merged, seconds) => onResult(rec, merged, seconds),
      cancelled: () => {
        if (current !== rec) return;
        current = null;
        model.live = null;
        setState('cancelled');
        const s = rec.summary;
        setProgress(
          s ? `Cancelled after ${s.finished} of ${s.starts ?? '?'} starts; the result shown is the previous one.` : 'Cancelled.',
          'cancelled',
        );
        redraw('norms');
      },
      error: ({ message, crashed }) => {
        if (current !== rec) return;
        current = null;
        model.live = null;
        setState('error');
        redraw('norms');
        if (crashed) {
          setProgress('The solver stopped unexpectedly; the result shown is the previous one.', 'error');
          showBanner(`The solver worker stopped (${message}). It has been restarted; your scenario and the last result are kept. Press Solve to try again.`);
        } else {
          // The scenario was validated for its problem first, so no field is to blame here.
          setProgress(`Error: ${message}`, 'error');
          showBanner(`The solver failed: ${message}`);
        }
      },
    },
  );
}

function onProgress(rec, summary, report) {
  rec.count += 1;
  rec.summary = summary;
  ui.progress.dataset.count = String(rec.count);
  if (summary.starts != null) ui.progress.dataset.starts = String(summary.starts);
  let added = false;
  for (const [start, label, iteration, cost] of report.history) {
    let series = model.history.get(label);
    if (!series) {
      series = { start, points: [] };
      model.history.set(label, series);
      added = true;
    }
    series.points.push([iteration, cost]);
  }
  // Legend and colours in start order, whichever worker reported first.
  if (added) model.history = new Map([...model.history].sort((a, b) => a[1].start - b[1].start));
  model.bestCost = summary.bestCost;
  if (summary.leader) model.live = { trajectory: summary.leader.trajectory, horizon: rec.scenario.horizon };
  const lead = summary.leader;
  if (rec.warm) {
    setProgress(`Re-solving from the previous optimum · iteration ${lead.iteration} · cost ${sig(lead.cost, 8)}`);
  } else {
    const best = summary.bestCost == null ? '' : ` · best so far ${sig(summary.bestCost, 8)}`;
    const running = summary.running.map((r) => `${r.label}: iteration ${r.iteration}, cost ${sig(r.cost, 6)}`).join('; ');
    setProgress(`Multistart · ${summary.finished}/${summary.starts ?? '…'} starts done${best}${running ? ` · running ${running}` : ''}`);
  }
  redraw('cost', 'norms');
}

function onResult(rec, merged, seconds) {
  const latency = (performance.now() - rec.t0) / 1000;
  const { best, runs, minima, workers, gapSmall, sim, worstProfile, givenProfile, parked } = merged;
  model.result = { seq: rec.seq, key: rec.key, scenario: rec.scenario, knownIc: rec.knownIc, best, runs, minima, workers, gapSmall, warm: rec.warm, seconds, latency, sim, worstProfile, givenProfile, parked };
  const K = rec.scenario.intervals;
  model.time = Math.min(model.time, K);
  ui.time.max = String(K);
  ui.time.value = String(model.time);
  ui.time.disabled = false;
  ui.play.disabled = false;
  ui.useWorst.disabled = false;
  showTime();
  showResult(model.result);
  for (const listener of resultListeners) listener(model.result);
  redraw('map', 'profile', 'norms', 'initial', 'cost');
  if (current === rec) {
    current = null;
    model.live = null;
    setState('done');
    const all = merged.runs.reduce((n, run) => n + run.iterations, 0);
    const how = rec.warm ? 'warm start from the previous optimum' : `${merged.runs.length} starts on ${merged.workers} worker${merged.workers === 1 ? '' : 's'}`;
    setProgress(`Done in ${duration(seconds)} (${how}, ${all} iterations).`, 'done');
  }
}

function showResult(r) {
  const { best } = r;
  const put = (el, text, value) => {
    el.textContent = text;
    if (value !== undefined) el.dataset.value = String(value);
  };
  put(fields.total, sig(best.cost.total, 10), best.cost.total);
  fields.total.dataset.seq = String(r.seq);
  put(fields.pde, sig(best.cost.pde, 10), best.cost.pde);
  put(fields.mobility, sig(best.cost.mobility, 10), best.cost.mobility);
  put(fields.lambdaMax, sig(best.lambda_max, 10), best.lambda_max);
  const rel = best.eigen_gap / Math.abs(best.lambda_max);
  put(fields.eigenGap, `${sig(best.eigen_gap, 4)} (${sig(rel, 3)} of λmax)`, best.eigen_gap);
  put(fields.problem, best.problem === 'AP' ? 'AP (worst-case z₀)' : 'P1 (given z₀)');
  put(fields.start, best.smoothed ? `${best.start} (smoothed λmax)` : best.start);
  const all = r.runs.reduce((n, run) => n + run.iterations, 0);
  put(fields.iterations, `${best.iterations} / ${all}`);
  put(fields.termination, best.termination.replaceAll('_', ' '));
  put(fields.solveTime, `${duration(r.seconds)} (${r.warm ? 'warm start' : `multistart, ${r.workers} worker${r.workers === 1 ? '' : 's'}`})`, r.seconds);
  fields.solveTime.dataset.mode = r.warm ? 'warm' : `cold-${r.workers}`;
  fields.solveTime.dataset.latency = String(r.latency);
  put(fields.parked, `J = ${sig(r.parked.total, 6)}`, r.parked.total);
  const sim = r.sim;
  const err = Math.abs(sim.cost - sim.predicted_cost) / Math.max(1e-300, Math.abs(sim.predicted_cost));
  put(fields.closedLoop, `${sig(sim.cost, 8)} (${sig(err, 2)} relative)`, err);
  ui.gapWarning.hidden = !r.gapSmall; // the library's optimize::GAP_TOLERANCE, as its smoothing
  ui.gapWarning.textContent = r.gapSmall
    ? `The eigen-gap is small (${sig(rel, 2)} of λmax): the two largest eigenvalues of S_N(0) nearly cross, so λmax is barely differentiable here and the worst-case z₀ may switch between two shapes under a small edit.`
    : '';
  ui.runs.replaceChildren(
    ...r.runs.map(({ start: label, cost, iterations }) => {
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

// The share link, the full explorer's link (in the embed view) and the JSON box follow every
// valid edit; so does the preset select.
async function updateLink(complete, knownIc) {
  const seq = ++linkSeq;
  const diff = diffFromDefaults(complete);
  if (document.activeElement !== ui.json) ui.json.value = JSON.stringify(diff, null, 1);
  showPreset(presetIndex(diff, knownIc));
  const hash = await encodeLink(diff, knownIc);
  if (seq !== linkSeq) return;
  const base = `${location.pathname}${location.search}`;
  ui.openFull.href = `${base}${hash ? `#${hash}` : ''}`;
  const shown = embed ? withEmbed(hash) : hash;
  const url = `${base}${shown ? `#${shown}` : ''}`;
  if (url !== `${base}${location.hash}`) history.replaceState(null, '', url);
}

// The embed view (a link's &embed flag): the views without the editor, for an iframe.
let embed = false;
function setEmbed(on) {
  embed = on;
  document.body.toggleAttribute('data-embed', on);
  ui.openFull.hidden = !on;
}

function cancelSolve() {
  if (!current) return;
  pool.cancel();
  setProgress('Cancelling…');
}
ui.solve.addEventListener('click', () => requestSolve({ cold: true }));
ui.cancel.addEventListener('click', cancelSolve);

// ---------------------------------------------------------------- about and shortcuts

// On a narrow screen the editor is shown on request (style.css), so the result comes first.
const editorToggle = $('editor-toggle');
editorToggle.addEventListener('click', () => {
  const open = !document.body.hasAttribute('data-editor-open');
  document.body.toggleAttribute('data-editor-open', open);
  editorToggle.setAttribute('aria-expanded', String(open));
  editorToggle.textContent = open ? 'Hide the editor' : 'Edit the scenario';
  if (open) $('editor').scrollIntoView({ block: 'start' });
});

$('about-open').addEventListener('click', () => openAbout(ui.about));
$('about-close').addEventListener('click', () => ui.about.close());
attachShortcuts(document, {
  togglePlay: () => setPlaying(!playing),
  back: () => stepTime(-1),
  forward: () => stepTime(1),
  solve: () => {
    if (!ui.solve.disabled) requestSolve({ cold: true });
  },
  cancel: cancelSolve,
  help: () => openAbout(ui.about, 'about-shortcuts-heading'),
});

// ---------------------------------------------------------------- time player

let playing = false;
let lastFrame = 0;
let position = 0; // fractional index while playing
let frames = 0;

function showTime() {
  const sim = model.result?.sim;
  const t = sim?.field_times[model.time] ?? 0;
  ui.timeValue.textContent = `t = ${sig(t, 3)}`;
  ui.time.setAttribute('aria-valuetext', `t = ${sig(t, 3)}`);
}

function setTime(k) {
  const K = model.result?.scenario.intervals ?? 0;
  const next = Math.max(0, Math.min(K, Math.round(k)));
  if (next === model.time) return;
  model.time = next;
  ui.time.value = String(next);
  showTime();
  redraw('map', 'profile', 'norms');
}

function setPlaying(on) {
  playing = on && Boolean(model.result);
  ui.play.textContent = playing ? 'Pause' : 'Play';
  ui.play.setAttribute('aria-pressed', String(playing));
  if (playing) {
    const K = model.result.scenario.intervals;
    if (model.time >= K) setTime(0);
    position = model.time;
    lastFrame = performance.now();
    requestAnimationFrame(tick);
  }
}

function tick(now) {
  if (!playing || !model.result) return;
  ui.play.dataset.frames = String(++frames); // so a stopped player can be told from a slow one
  const K = model.result.scenario.intervals;
  position += ((now - lastFrame) / 1000 / PLAY_SECONDS) * K;
  lastFrame = now;
  setTime(Math.min(K, position));
  if (position >= K) setPlaying(false);
  else requestAnimationFrame(tick);
}

function stepTime(dk) {
  setPlaying(false);
  setTime(model.time + dk);
}

ui.play.addEventListener('click', () => setPlaying(!playing));
ui.time.addEventListener('input', () => {
  setPlaying(false);
  setTime(Number(ui.time.value));
});

// ---------------------------------------------------------------- dragging the starts

for (const view of [views.map, views.norms]) {
  attachStartDragging(view, {
    starts: () => model.starts,
    selected: () => model.selected,
    select(i) {
      model.selected = i;
      redraw('map', 'norms');
    },
    move(i, xi, final) {
      editor.setStart(i, xi);
      model.starts = editor.starts();
      redraw('map', 'norms');
      if (final) requestSolve();
      else throttle();
    },
    scrub(t) {
      const r = model.result;
      if (!r) return;
      setPlaying(false);
      setTime((t / r.scenario.horizon) * r.scenario.intervals);
    },
    step: stepTime,
    togglePlay: () => setPlaying(!playing),
  });
}

// ---------------------------------------------------------------- share links

/**
 * Loads the scenario in the address bar's hash. Returns true when it was loaded; otherwise
 * (no scenario in the hash, or a refused one, whose reason the banner gives) the page keeps
 * `fallback` (what it shows, or the paper example on start-up).
 */
async function openLink(fallback) {
  const hash = location.hash;
  setEmbed(hasEmbedFlag(hash));
  let link;
  try {
    link = await decodeLink(hash);
  } catch (e) {
    const why = e instanceof LinkError ? e.message : 'its data could not be decoded';
    showBanner(`The link was not loaded: ${why}. Showing ${fallback}.`);
    return false;
  }
  if (!link) return false;
  const unknown = link.unknown.length ? `this page does not know ${link.unknown.length === 1 ? 'this part' : 'these parts'} of it: ${quoted(link.unknown)}` : '';
  if (link.text === null) {
    if (unknown) showBanner(`The link holds no scenario (it has no z= or j= part; ${unknown}). Showing ${fallback}.`);
    return false;
  }
  const v = await pool.validate(link.text, link.knownIc).catch(() => ({ ok: false, message: 'the solver stopped' }));
  if (!v.ok) {
    showBanner(`The scenario in the link is not valid (${v.message}). Showing ${fallback}.`);
    return false;
  }
  if (unknown) showBanner(`The link's scenario is loaded, but ${unknown} (ignored; a newer release may use ${link.unknown.length === 1 ? 'it' : 'them'}).`);
  else ui.banner.hidden = true;
  return loadScenario(link.text, link.knownIc, { cold: true });
}

// '"a"', '"a", "b"', '"a", "b" and 3 more': names from a link, for a message (shown as text).
function quoted(names) {
  const shown = names.slice(0, 2).map((n) => `"${n}"`).join(', ');
  return names.length > 2 ? `${shown} and ${names.length - 2} more` : shown;
}

// ---------------------------------------------------------------- panels
// The panels beyond the solve (each in its own module) see the page through `app`:
// the pool, the model, the editor, and each shown result (model.result, after its simulation).

const resultListeners = new Set();
let resolveFormat;
const app = {
  /** Resolves once the library's scenario format is known (scenario.js can be used). */
  formatKnown: new Promise((resolve) => {
    resolveFormat = resolve;
  }),
  get pool() {
    return pool;
  },
  model,
  editor,
  workers: WORKERS,
  /** Calls `listener(result)` with every result shown from now on. */
  onResult: (listener) => resultListeners.add(listener),
  /** The scenario JSON text of the editor as it is (may be invalid). */
  scenarioText: () => JSON.stringify(scenarioFromDraft(editor.draft)),
  loadScenario,
  requestSolve,
  showBanner,
  setProgress,
};
setupCompare(app);
setupExports(app);
setupSweep(app);

// ---------------------------------------------------------------- start-up

const pool = createPool(
  WORKERS,
  (event) => {
    if (event.type === 'failed') {
      setState('failed');
      showBanner(`The solver worker keeps failing to start (${event.message}). Reload the page.`);
    } else if (!event.interrupted) {
      // An idle worker died (a solve it was running reports that itself).
      showBanner(`A solver worker stopped (${event.message}) and has been restarted; your scenario and the last result are kept.`);
    }
  },
  // The pool's state on its status line, for tools and tests: a replacement worker ready,
  // the panels' tasks all answered.
  ({ workers, ready, tasks }) => {
    Object.assign(ui.status.dataset, { workers: String(workers), ready: String(ready), tasks: String(tasks) });
  },
);

setEmbed(hasEmbedFlag(location.hash)); // at once, so an iframe never shows the editor

pool.ready.then(
  async (version) => {
    // The library's scenario format: the editor, the About panel and the panels are built from it.
    useSchema(pool.schema);
    fillAbout(ui.about);
    editor.setDraft(draftFromScenario({}));
    model.starts = editor.starts();
    showPreset(presetIndex({}, false));
    resolveFormat();
    ui.status.textContent = `Solver ready (v${version}, ${WORKERS} worker${WORKERS === 1 ? '' : 's'})`;
    setState('ready');
    if (!(await openLink('the paper example'))) requestSolve({ cold: true });
    // A link pasted into the address bar of the open page changes only the hash.
    // A refused one is replaced by the link of what the page shows.
    window.addEventListener('hashchange', async () => {
      if (!(await openLink('the previous scenario'))) requestSolve();
    });
  },
  (e) => {
    ui.status.textContent = `The solver failed to load: ${e.message}`;
    setState('failed');
  },
);

// The built site (scripts/dist.mjs stamps <html data-build>) opens and solves offline after
// one visit; the development server's www/ has no service worker.
if (document.documentElement.dataset.build && 'serviceWorker' in navigator) {
  navigator.serviceWorker.register('./sw.js').catch((e) => console.warn(`offline use is not available: ${e.message}`));
}
