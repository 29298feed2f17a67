// Guided lessons, as plain data like the presets: each step sets a scenario, points at the
// view to look at, and asks a question the student can check on the page (the answer is
// revealed on request). `shows` is what the answer claims the page shows (element id → value,
// to 4 significant digits); tests/e2e/lessons.test.mjs checks each claim. Two lessons: the
// paper's, on the interval (LESSON), and one on the square (LESSON_2D). A link opens a step
// (`#lesson=3`, `#lesson=2d-2`); in the projector mode the arrow keys step through them.

import { t } from './i18n.js';

export const LESSON = [
  {
    title: t('lesson.1.title'),
    scenario: {},
    knownIc: false,
    look: 'initial',
    text: t('lesson.1.text'),
    question: t('lesson.1.question'),
    answer: t('lesson.1.answer'),
    shows: { 'cost-pde': 0.4426, 'lambda-max': 0.4426 },
  },
  {
    title: t('lesson.2.title'),
    scenario: {},
    knownIc: false,
    look: 'map',
    text: t('lesson.2.text'),
    question: t('lesson.2.question'),
    answer: t('lesson.2.answer'),
    shows: { parked: 1.146, 'cost-total': 0.5872 },
  },
  {
    title: t('lesson.3.title'),
    scenario: { ic_norm_squared: 10 },
    knownIc: false,
    look: 'map',
    text: t('lesson.3.text'),
    question: t('lesson.3.question'),
    answer: t('lesson.3.answer'),
    shows: { 'cost-mobility': 0.5601, 'cost-total': 3.641 },
  },
  {
    title: t('lesson.4.title'),
    scenario: {},
    knownIc: false,
    look: 'compare-known',
    text: t('lesson.4.text'),
    question: t('lesson.4.question'),
    answer: t('lesson.4.answer'),
    shows: { 'known-v-p1': 0.4537, 'known-v-ap': 0.5872 },
  },
  {
    title: t('lesson.5.title'),
    scenario: { actuators: [{ start: 0.2 }] },
    knownIc: false,
    look: 'map',
    text: t('lesson.5.text'),
    question: t('lesson.5.question'),
    answer: t('lesson.5.answer'),
    shows: { 'cost-total': 0.4714 },
  },
  {
    title: t('lesson.6.title'),
    scenario: { actuators: [{ start: 0.2 }] },
    knownIc: false,
    look: 'compare-stationary',
    text: t('lesson.6.text'),
    question: t('lesson.6.question'),
    answer: t('lesson.6.answer'),
    shows: { 'stationary-mobile': 0.4714, 'stationary-best': 1.146 },
  },
  {
    title: t('lesson.7.title'),
    scenario: { actuators: [{ start: 0.25 }, { start: 0.75 }] },
    knownIc: false,
    look: 'initial',
    text: t('lesson.7.text'),
    question: t('lesson.7.question'),
    answer: t('lesson.7.answer'),
    shows: { 'cost-total': 0.3456 },
  },
];

// The square, with 6 sine modes per axis (N = 36) and a footprint of side 0.1: one actuator
// against three flows, the crossing of the top eigenvalues that its optima sit on, and where
// to start. (With 3 modes per axis the costs are 15–25 % off and a gentle flow even seems to
// cost more than still water.)
const SQUARE = { dimension: 2, modes: 6, intervals: 10 };
const ONE = [{ half_width: 0.05 }];

export const LESSON_2D = [
  {
    title: t('lesson2d.1.title'),
    scenario: { ...SQUARE, actuators: ONE },
    knownIc: false,
    look: 'map',
    text: t('lesson2d.1.text'),
    question: t('lesson2d.1.question'),
    answer: t('lesson2d.1.answer'),
    shows: { 'cost-total': 0.8916, 'cost-pde': 0.6796, 'cost-mobility': 0.2120, 'certificate-multiplicity': 1 },
  },
  {
    title: t('lesson2d.2.title'),
    scenario: { ...SQUARE, advection: [0.5, 0], actuators: ONE },
    knownIc: false,
    look: 'map',
    text: t('lesson2d.2.text'),
    question: t('lesson2d.2.question'),
    answer: t('lesson2d.2.answer'),
    shows: { 'cost-total': 0.6965, 'lambda-max': 0.5784, 'cost-mobility': 0.1181 },
  },
  {
    title: t('lesson2d.3.title'),
    scenario: { ...SQUARE, advection: [2, 0], actuators: ONE },
    knownIc: false,
    look: 'map',
    text: t('lesson2d.3.text'),
    question: t('lesson2d.3.question'),
    answer: t('lesson2d.3.answer'),
    shows: { 'cost-total': 0.5171, 'lambda-max': 0.481 },
  },
  {
    title: t('lesson2d.4.title'),
    scenario: { ...SQUARE, advection: [0.5, 0], actuators: ONE },
    knownIc: false,
    look: 'certificate',
    text: t('lesson2d.4.text'),
    question: t('lesson2d.4.question'),
    answer: t('lesson2d.4.answer'),
    shows: { 'certificate-multiplicity': 2, 'lambda-max': 0.5784 },
  },
  {
    title: t('lesson2d.5.title'),
    scenario: { ...SQUARE, actuators: [{ start: [0.3, 0.3], half_width: 0.05 }] },
    knownIc: false,
    look: 'map',
    text: t('lesson2d.5.text'),
    question: t('lesson2d.5.question'),
    answer: t('lesson2d.5.answer'),
    shows: { 'cost-total': 0.8343, 'certificate-multiplicity': 2 },
  },
];

/**
 * The lessons: `key` names a lesson's steps in a link ('' for the interval's, #lesson=3; '2d'
 * for the square's, #lesson=2d-3), `dimension` the scenarios it is about, `title` its heading.
 */
export const LESSONS = [
  { key: '', dimension: 1, title: t('lesson.heading'), other: t('lesson.other'), steps: LESSON },
  { key: '2d', dimension: 2, title: t('lesson2d.heading'), other: t('lesson2d.other'), steps: LESSON_2D },
];

/** A step's name in a link ({lesson, step}, both 0-based): '3', '2d-3'. */
export const stepName = ({ lesson, step }) => `${LESSONS[lesson].key ? `${LESSONS[lesson].key}-` : ''}${step + 1}`;

/** The step {lesson, step} a link names ('3', '2d-3'), or null when there is none such. */
export function stepNamed(name) {
  const m = /^(?:([a-z0-9]+)-)?([1-9]\d{0,2})$/.exec(String(name));
  if (!m) return null;
  const lesson = LESSONS.findIndex((l) => l.key === (m[1] ?? ''));
  const step = Number(m[2]) - 1;
  return lesson >= 0 && LESSONS[lesson].steps[step] ? { lesson, step } : null;
}

/** The lesson about scenarios of `dimension` (the first lesson for any other). */
export const lessonFor = (dimension) => Math.max(0, LESSONS.findIndex((l) => l.dimension === dimension));

const el = (tag, props = {}, ...children) => {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
};

/**
 * Wires the lesson panel: `open(at)` shows step at = {lesson, step} (0-based), loads its
 * scenario and points at its view; `step(±1)` moves on within the lesson; `close()`;
 * `stepAt(at)` is that step's data (or null). `onStep(at | null)` is told the open step (for
 * the link). The panel is keyboard-usable: its buttons, and the answer as a <details>.
 */
export function createLessons(panel, { load, onStep = () => {} }) {
  let at = null; // the open step {lesson, step}
  const reduced = () => window.matchMedia('(prefers-reduced-motion: reduce)').matches;
  const stepAt = (a) => LESSONS[a?.lesson]?.steps[a.step] ?? null;

  function mark(id) {
    for (const node of document.querySelectorAll('[data-lesson-target]')) node.removeAttribute('data-lesson-target');
    const view = id && document.getElementById(id);
    const box = view?.closest('section') ?? view;
    if (!box) return;
    box.setAttribute('data-lesson-target', '');
    box.scrollIntoView({ block: 'nearest', behavior: reduced() ? 'auto' : 'smooth' });
  }

  function render() {
    const lesson = LESSONS[at.lesson];
    const s = stepAt(at);
    const nav = (text, d) => el('button', { type: 'button', className: 'secondary small', textContent: text, disabled: !lesson.steps[at.step + d], onclick: () => step(d) });
    const answer = el('details', { className: 'lesson-answer' }, el('summary', { textContent: t('lesson.show-answer') }), el('p', { textContent: s.answer }));
    const look = el('button', { type: 'button', className: 'link', textContent: t('lesson.look'), onclick: () => mark(s.look) });
    // The other lessons, from their first step.
    const others = LESSONS.map((l, i) => [l, i])
      .filter(([, i]) => i !== at.lesson)
      .flatMap(([l, i]) => [' ', el('button', { type: 'button', className: 'link', textContent: l.other, onclick: () => open({ lesson: i, step: 0 }) })]);
    panel.replaceChildren(
      el('h2', { id: 'lesson-heading', textContent: t('lesson.step-heading', { lesson: lesson.title, step: at.step + 1, steps: lesson.steps.length, title: s.title }) }),
      el('p', { className: 'lesson-text' }, s.text, ' ', look),
      el('p', { className: 'lesson-question' }, el('strong', { textContent: t('lesson.question') }), s.question),
      answer,
      el(
        'div',
        { className: 'actions' },
        nav(t('lesson.previous'), -1),
        nav(t('lesson.next'), 1),
        el('button', { type: 'button', className: 'secondary small', textContent: t('lesson.close'), onclick: () => close() }),
      ),
      el('p', { className: 'lesson-others' }, t('lesson.also'), ...others),
    );
    panel.dataset.step = String(at.step + 1);
    panel.dataset.lesson = lesson.key;
  }

  // Opens a step; `load: false` keeps the scenario shown (a link that carries its own).
  function open(a, { load: loading = true } = {}) {
    const s = stepAt(a);
    if (!s) return false;
    at = { lesson: a.lesson, step: a.step };
    panel.hidden = false;
    render();
    if (loading) load(JSON.stringify(s.scenario), s.knownIc);
    mark(s.look);
    onStep(at);
    return true;
  }

  function step(d) {
    return at !== null && open({ lesson: at.lesson, step: at.step + d });
  }

  function close() {
    at = null;
    panel.hidden = true;
    delete panel.dataset.step;
    delete panel.dataset.lesson;
    mark(null);
    onStep(null);
  }

  return { open, step, close, active: () => at, stepAt };
}
