// What the charts show, in words, for a screen reader: each chart canvas gets a description
// (a visually hidden element its aria-describedby names) computed from the result it shows and
// kept current, and one polite live region announces each new result once — a final one, not
// the re-solves of a drag, which would talk over the hand. The numbers are the page's own
// (decimal point, two decimals), the words the page's language.
//
// The store's views (views.js: map, norms, profile, initial, cost plot) are described here;
// the panels beyond the solve describe their own charts through describeCanvas().

import { $, sig } from './format.js';
import { startLabel, t } from './i18n.js';

const two = (x) => (Number.isFinite(x) ? x.toFixed(2) : '—');
const percent = (x) => `${Math.round(100 * x)} %`;

/**
 * Sets the description of `canvas` (or of several canvases sharing one: `canvas` an array),
 * creating its element (#<first id>-description, visually hidden) and linking it on first use.
 */
export function describeCanvas(canvas, text) {
  const canvases = Array.isArray(canvas) ? canvas : [canvas];
  const id = `${canvases[0].id}-description`;
  let node = document.getElementById(id);
  if (!node) {
    node = Object.assign(document.createElement('p'), { id, className: 'visually-hidden' });
    canvases[0].after(node);
  }
  for (const c of canvases) {
    const refs = (c.getAttribute('aria-describedby') ?? '').split(/\s+/).filter(Boolean);
    if (!refs.includes(id)) c.setAttribute('aria-describedby', [...refs, id].join(' '));
  }
  if (node.textContent !== text) node.textContent = text;
  return node;
}

/**
 * One actuator's path on the interval, from the trajectory (rows at the K + 1 interval
 * boundaries of [0, horizon]): its start, the turning point of its first excursion (`far`,
 * at time `at`; null when it goes straight to its end), and its end.
 */
export function pathOnLine(trajectory, horizon, i) {
  const xs = trajectory.map((row) => row[i]);
  const time = (k) => (horizon * k) / (xs.length - 1);
  const first = xs.findIndex((x) => Math.abs(x - xs[0]) > 0.005);
  let turn = null;
  if (first > 0) {
    const d = Math.sign(xs[first] - xs[0]);
    let peak = first;
    for (let k = first; k < xs.length; k++) {
      if (d * (xs[k] - xs[peak]) > 0) peak = k;
      else if (d * (xs[peak] - xs[k]) > 0.01) {
        turn = peak; // it has come back from its first excursion
        break;
      }
    }
  }
  return { start: xs[0], far: turn === null ? null : xs[turn], at: turn === null ? null : time(turn), end: xs.at(-1), moves: first > 0 };
}

/**
 * One actuator's path on the square (rows of [x₁, y₁, x₂, y₂, …]): its start, its end, and
 * which way it went: 'centre' when it ends nearer the middle of the square by 0.05 or more,
 * 'stays' when it ends within 0.02 of its start, else a compass direction ('right',
 * 'upper-right', 'up', … with y up).
 */
export function pathOnSquare(trajectory, i) {
  const start = trajectory[0].slice(2 * i, 2 * i + 2);
  const end = trajectory.at(-1).slice(2 * i, 2 * i + 2);
  const [dx, dy] = [end[0] - start[0], end[1] - start[1]];
  const fromCentre = (p) => Math.hypot(p[0] - 0.5, p[1] - 0.5);
  let towards;
  if (Math.hypot(dx, dy) < 0.02) towards = 'stays';
  else if (fromCentre(end) <= fromCentre(start) - 0.05) towards = 'centre';
  else {
    const compass = ['right', 'upper-right', 'up', 'upper-left', 'left', 'lower-left', 'down', 'lower-right'];
    towards = compass[(Math.round(Math.atan2(dy, dx) / (Math.PI / 4)) + 8) % 8];
  }
  return { start, end, towards };
}

/** The mode (1-based) holding most of a coefficient vector's squared norm, and its share. */
export function dominantMode(coefficients) {
  const total = coefficients.reduce((s, c) => s + c * c, 0);
  let best = 0;
  coefficients.forEach((c, n) => {
    if (c * c > coefficients[best] ** 2) best = n;
  });
  return { mode: best + 1, share: total > 0 ? coefficients[best] ** 2 / total : 0 };
}

// The words for each way a path on the square goes (pathOnSquare's `towards`).
const TOWARDS = {
  centre: () => t('describe.towards.centre'),
  stays: () => t('describe.towards.stays'),
  right: () => t('describe.towards.right'),
  'upper-right': () => t('describe.towards.upper-right'),
  up: () => t('describe.towards.up'),
  'upper-left': () => t('describe.towards.upper-left'),
  left: () => t('describe.towards.left'),
  'lower-left': () => t('describe.towards.lower-left'),
  down: () => t('describe.towards.down'),
  'lower-right': () => t('describe.towards.lower-right'),
};

/** Each actuator's path in words (the map's and the trajectory view's description). */
function paths(r) {
  const { trajectory } = r.best;
  const m = r.scenario.actuators.length;
  const out = [];
  for (let i = 0; i < m; i++) {
    if (r.scenario.dimension === 2) {
      const p = pathOnSquare(trajectory, i);
      const [x0, y0, x1, y1] = [...p.start, ...p.end].map(two);
      out.push(t('describe.path.2d', { n: i + 1, x0, y0, x1, y1, towards: TOWARDS[p.towards]() }));
    } else {
      const p = pathOnLine(trajectory, r.scenario.horizon, i);
      const words = { n: i + 1, start: two(p.start), far: two(p.far), at: two(p.at), end: two(p.end) };
      out.push(t(!p.moves ? 'describe.path.still' : p.far === null ? 'describe.path.1d.direct' : 'describe.path.1d', words));
    }
  }
  return out.join(' ');
}

function worstCase(r) {
  if (r.best.problem !== 'AP') return t('describe.given');
  const { mode, share } = dominantMode(r.best.worst_case_ic);
  return t('describe.worst', { mode, share: percent(share) });
}

/** The sentence that announces a result (the live region). */
const announcement = (r) => t('describe.announce', { cost: sig(r.best.cost.total, 6), paths: paths(r) });

/** Describes the store's views and announces each final result; see the top of the file. */
export function setupDescriptions(app) {
  const { store } = app;
  const live = $('announce');
  let announced = -1;
  const canvas = (id) => $(id);

  function describeResult(r) {
    const sim = r.sim;
    describeCanvas(canvas('map'), `${paths(r)} ${worstCase(r)}`);
    describeCanvas(
      canvas('norms'),
      `${t('describe.norm', { start: two(sim.norms[0]), end: two(sim.norms.at(-1)), tf: two(r.scenario.horizon) })} ${paths(r)}`,
    );
    describeCanvas(canvas('initial'), worstCase(r));
    const all = r.runs.reduce((n, run) => n + run.iterations, 0);
    describeCanvas(
      canvas('cost-plot'),
      t('describe.cost', { starts: r.runs.length, label: startLabel(r.best.start), cost: sig(r.best.cost.total, 6), iterations: r.best.iterations, all }),
    );
  }

  // The profile (1D) or the controls (2D) at the player's time.
  function describeTime(r, k) {
    const frame = Math.min(k, r.best.trajectory.length - 1);
    const time = r.sim.field_times[frame] ?? 0;
    const j = r.sim.times.reduce((b, s, i) => (Math.abs(s - time) < Math.abs(r.sim.times[b] - time) ? i : b), 0);
    const square = r.scenario.dimension === 2;
    const parts = r.scenario.actuators.map((_, i) => {
      const row = r.best.trajectory[frame];
      const at = square ? `(${two(row[2 * i])}, ${two(row[2 * i + 1])})` : two(row[i]);
      return t('describe.actuator-now', { n: i + 1, at, u: two(r.sim.controls[j][i]) });
    });
    describeCanvas(canvas('profile'), t('describe.profile', { t: two(time), actuators: parts.join('; ') }));
  }

  store.watch(['result'], ({ result: r }) => describeResult(r));
  store.watch(['result', 'time'], ({ result: r, time }) => r && describeTime(r, time));
  // Once per result, and only a final one: not while a start is dragged (following) or an
  // edit's solve is due (pending). Checked a task later, so that the edit a drag's end makes
  // has marked itself pending first.
  let check = 0;
  store.watch(['result', 'state', 'pending', 'following'], () => {
    clearTimeout(check);
    check = setTimeout(() => {
      const { result: r, state, pending, following } = store.get();
      if (!r || following || pending || state !== 'done' || r.seq === announced) return;
      announced = r.seq;
      live.textContent = announcement(r);
      live.dataset.seq = String(r.seq); // for tests: which result was told
    }, 0);
  });
}
