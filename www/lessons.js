// Guided lessons, as plain data like the presets: each step sets a scenario, points at the
// view to look at, and asks a question the student can check on the page (the answer is
// revealed on request). `shows` is what the answer claims the page shows (element id → value,
// to 4 significant digits); tests/e2e/lessons.test.mjs checks each claim. Two lessons: the
// paper's, on the interval (LESSON), and one on the square (LESSON_2D). A link opens a step
// (`#lesson=3`, `#lesson=2d-2`); in the projector mode the arrow keys step through them.

export const LESSON = [
  {
    title: 'The worst case is an eigenvector',
    scenario: {},
    knownIc: false,
    look: 'initial',
    text: 'AP does not know z₀, only its norm a_IC. The LQ feedback from z₀ costs Z₀ᵀS_N(0)Z₀, and over all z₀ of norm a_IC that is largest at the top eigenvector v of S_N(0): the worst case is z₀ = a_IC·v, drawn here.',
    question: 'In the Result panel, how do the PDE part of the cost and λmax compare, with a_IC² = 1?',
    answer: 'They are equal, 0.4426: the PDE part is a_IC²·λmax, the cost of the worst z₀. Any other z₀ of the same norm costs Z₀ᵀS_N(0)Z₀ ≤ λmax·a_IC².',
    shows: { 'cost-pde': 0.4426, 'lambda-max': 0.4426 },
  },
  {
    title: 'Why the actuator leaves the middle',
    scenario: {},
    knownIc: false,
    look: 'map',
    text: 'The actuator starts at x = 0.5 and moves away before it settles. The worst-case z₀ (in its own panel) looks mostly like one sine period, sin 2πx, with a node at the middle.',
    question: 'Why can an actuator parked at x = 0.5 do nothing about that z₀, and what does moving save?',
    answer: 'Every even mode sin 2nπx is zero at x = 0.5, so a footprint centred there cannot push on it. Parked at ξ(0) the cost is 1.146; moving brings it to 0.5872.',
    shows: { parked: 1.146, 'cost-total': 0.5872 },
  },
  {
    title: 'What a_IC² changes',
    scenario: { ic_norm_squared: 10 },
    knownIc: false,
    look: 'map',
    text: 'a_IC² is the squared norm of the unknown z₀. The PDE part of the cost is a_IC²·λmax, so a larger a_IC² makes the PDE cost weigh more against the cost of moving.',
    question: 'Compared with a_IC² = 1 (mobility part 0.1445), is more spent on moving?',
    answer: 'Yes: the mobility part J_m is 0.5601, almost four times as much; the path now dips to x ≈ 0.08 where before it stayed above 0.25.',
    shows: { 'cost-mobility': 0.5601, 'cost-total': 3.641 },
  },
  {
    title: 'Knowing z₀ helps (Proposition 1)',
    scenario: {},
    knownIc: false,
    look: 'compare-known',
    text: 'P1 knows z₀. Here it is solved at AP’s own worst case, so both problems face the same z₀: AP’s guidance had to be ready for every z₀ of norm a_IC, P1’s only for this one.',
    question: 'Which is lower, V(P1) or V(AP), and by how much?',
    answer: 'V(P1) ≈ 0.4537 is below V(AP) ≈ 0.5872, about 23 % lower. Proposition 1 says V(P1) ≤ V(AP) always.',
    shows: { 'known-v-p1': 0.4537, 'known-v-ap': 0.5872 },
  },
  {
    title: 'Where to start',
    scenario: { actuators: [{ start: 0.2 }] },
    knownIc: false,
    look: 'map',
    text: 'The same problem from ξ₀ = 0.2. The paper’s Figure 1 (the sweep at the bottom of the page) draws V(AP) against the start.',
    question: 'Is the optimal cost lower from ξ₀ = 0.2 than from the middle (0.5872)?',
    answer: 'Yes, 0.4714. V(AP) is highest at the middle, where the actuator must first move off the node of the worst mode, and lowest near ξ₀ = 0.2 and 0.8.',
    shows: { 'cost-total': 0.4714 },
  },
  {
    title: 'Stationary against mobile',
    scenario: { actuators: [{ start: 0.2 }] },
    knownIc: false,
    look: 'compare-stationary',
    text: 'A stationary actuator pays nothing for moving; its position is the only thing to choose. The panel finds the best fixed position for the same worst-case criterion.',
    question: 'Does moving pay, against the best fixed place?',
    answer: 'Yes: the mobile optimum costs 0.4714, less than half of the best stationary placement, 1.146 at x = 0.5.',
    shows: { 'stationary-mobile': 0.4714, 'stationary-best': 1.146 },
  },
  {
    title: 'Two actuators',
    scenario: { actuators: [{ start: 0.25 }, { start: 0.75 }] },
    knownIc: false,
    look: 'initial',
    text: 'Two actuators, started symmetrically about the middle, share the work. The scenario is its own mirror image in x = 0.5.',
    question: 'What symmetry does the worst-case z₀ have now, and what does the second actuator save?',
    answer: 'It is symmetric about x = 0.5 (only odd modes): the mirror symmetry keeps the symmetric and the antisymmetric modes apart in S_N(0), and the worst case is of one kind. J is 0.3456, against 0.5872 for one actuator.',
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
    title: 'On the square, in still water',
    scenario: { ...SQUARE, actuators: ONE },
    knownIc: false,
    look: 'map',
    text: 'The same problem on the unit square: z = 0 on its four edges, 6 × 6 sine modes (N = 36), and one actuator with a square footprint of side 0.1, started in the middle. The worst-case z₀ is again a_IC times the top eigenvector of S_N(0) (its panel below); press Play to watch the actuator work on it.',
    question: 'How is the cost split between the PDE part a_IC²λmax and the moving, and is λmax simple here?',
    answer: 'J = 0.8916: a_IC²λmax = 0.6796 and J_m = 0.2120. λmax is simple (the certificate beside the cost says multiplicity 1), 5 % above the next eigenvalue. The actuator does not stay in the middle: it circles round it.',
    shows: { 'cost-total': 0.8916, 'cost-pde': 0.6796, 'cost-mobility': 0.2120, 'certificate-multiplicity': 1 },
  },
  {
    title: 'A cross flow, v = (0.5, 0)',
    scenario: { ...SQUARE, advection: [0.5, 0], actuators: ONE },
    knownIc: false,
    look: 'map',
    text: 'Now the water flows to the right at speed 0.5, across the square, and carries z with it. z = 0 still holds on the edges, so what the flow brings to the right edge is lost.',
    question: 'Does the flow make the worst case cheaper or dearer to control than still water (J = 0.8916)?',
    answer: 'Cheaper: J = 0.6965, 22 % less, and λmax falls from 0.6796 to 0.5784. The flow sweeps z out through the downstream edge for nothing, so the actuator also moves less: J_m = 0.1181 against 0.2120.',
    shows: { 'cost-total': 0.6965, 'lambda-max': 0.5784, 'cost-mobility': 0.1181 },
  },
  {
    title: 'A strong flow, v = (2, 0)',
    scenario: { ...SQUARE, advection: [2, 0], actuators: ONE },
    knownIc: false,
    look: 'map',
    text: 'Four times the speed: z now crosses the square in half the horizon.',
    question: 'Cheaper again, and by how much against still water?',
    answer: 'Cheaper again: J = 0.5171, 42 % below still water (0.8916), with λmax = 0.4810. The actuator drifts upstream, left of the middle: what it removes there is what the flow would carry across the square.',
    shows: { 'cost-total': 0.5171, 'lambda-max': 0.481 },
  },
  {
    title: 'The crossing: many worst cases',
    scenario: { ...SQUARE, advection: [0.5, 0], actuators: ONE },
    knownIc: false,
    look: 'certificate',
    text: 'Back to the cross flow. At its optimum the two largest eigenvalues of S_N(0) are equal: the certificate says multiplicity 2. That is typical of minimising a largest eigenvalue: pushing the top one down lifts the next one up to meet it, and the optimum lies where they meet. There λmax has no gradient; the certificate checks instead that a weighted sum of the two eigenvalues’ gradients (the weights are its dual matrix Y) balances the gradient of J_m.',
    question: 'With λ₁ = λ₂ and orthonormal eigenvectors v₁, v₂, what does z₀ = a_IC(cos θ·v₁ + sin θ·v₂) cost, and how many worst cases are there?',
    answer: 'Z₀ᵀS_N(0)Z₀ = a_IC²(cos²θ·λ₁ + sin²θ·λ₂) = a_IC²λmax = 0.5784 for every θ: not one worst case but a whole circle of them, every unit combination of v₁ and v₂, and the guidance has to serve all of them at once. The worst-case panel draws the library’s first one, v₁.',
    shows: { 'certificate-multiplicity': 2, 'lambda-max': 0.5784 },
  },
  {
    title: 'Where to start',
    scenario: { ...SQUARE, actuators: [{ start: [0.3, 0.3], half_width: 0.05 }] },
    knownIc: false,
    look: 'map',
    text: 'Still water again, with the actuator started at (0.3, 0.3) instead of the middle. Drag its dot on the map to try other starts: each position is re-solved from the last optimum as you drag.',
    question: 'Is this start cheaper than the middle (J = 0.8916), and is λmax simple at its optimum?',
    answer: 'Cheaper: J = 0.8343, 6 % less. And its optimum sits at a crossing too: the certificate says multiplicity 2, where from the middle λmax was simple.',
    shows: { 'cost-total': 0.8343, 'certificate-multiplicity': 2 },
  },
];

/**
 * The lessons: `key` names a lesson's steps in a link ('' for the interval's, #lesson=3; '2d'
 * for the square's, #lesson=2d-3), `dimension` the scenarios it is about, `title` its heading.
 */
export const LESSONS = [
  { key: '', dimension: 1, title: 'Lesson', other: 'The lesson on the interval', steps: LESSON },
  { key: '2d', dimension: 2, title: 'Lesson on the square', other: 'The lesson on the square (2D)', steps: LESSON_2D },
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
    const nav = (text, d, label) =>
      el('button', { type: 'button', className: 'secondary small', textContent: text, disabled: !lesson.steps[at.step + d], ariaLabel: label, onclick: () => step(d) });
    const answer = el('details', { className: 'lesson-answer' }, el('summary', { textContent: 'Show the answer' }), el('p', { textContent: s.answer }));
    const look = el('button', { type: 'button', className: 'link', textContent: 'Look at it', onclick: () => mark(s.look) });
    // The other lessons, from their first step.
    const others = LESSONS.map((l, i) => [l, i])
      .filter(([, i]) => i !== at.lesson)
      .flatMap(([l, i]) => [' ', el('button', { type: 'button', className: 'link', textContent: l.other, onclick: () => open({ lesson: i, step: 0 }) })]);
    panel.replaceChildren(
      el('h2', { id: 'lesson-heading', textContent: `${lesson.title}, step ${at.step + 1} of ${lesson.steps.length}: ${s.title}` }),
      el('p', { className: 'lesson-text' }, s.text, ' ', look),
      el('p', { className: 'lesson-question' }, el('strong', { textContent: 'Question. ' }), s.question),
      answer,
      el(
        'div',
        { className: 'actions' },
        nav('Previous step', -1, 'Previous lesson step'),
        nav('Next step', 1, 'Next lesson step'),
        el('button', { type: 'button', className: 'secondary small', textContent: 'Close the lesson', onclick: () => close() }),
      ),
      el('p', { className: 'lesson-others' }, 'Also:', ...others),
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
