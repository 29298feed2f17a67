// A guided lesson through the paper, as plain data like the presets: each step sets a
// scenario, points at the view to look at, and asks a question the student can check on the
// page (the answer is revealed on request). `shows` is what the answer claims the page shows
// (element id → value, to 4 significant digits); tests/e2e/lessons.test.mjs checks each claim.
// A link opens a step (`#lesson=3`); in the projector mode the arrow keys step through them.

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

const el = (tag, props = {}, ...children) => {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
};

/**
 * Wires the lesson panel: `open(i)` shows step i (0-based), loads its scenario and points at
 * its view; `step(±1)` moves on; `close()`; `step0(i)` is step i's data (or null). `onStep(i | null)` is told the open step (for
 * the link). The panel is keyboard-usable: its buttons, and the answer as a <details>.
 */
export function createLessons(panel, { load, onStep = () => {} }) {
  let index = null;
  const reduced = () => window.matchMedia('(prefers-reduced-motion: reduce)').matches;

  function mark(id) {
    for (const node of document.querySelectorAll('[data-lesson-target]')) node.removeAttribute('data-lesson-target');
    const view = id && document.getElementById(id);
    const box = view?.closest('section') ?? view;
    if (!box) return;
    box.setAttribute('data-lesson-target', '');
    box.scrollIntoView({ block: 'nearest', behavior: reduced() ? 'auto' : 'smooth' });
  }

  function render() {
    const s = LESSON[index];
    const nav = (text, d, label) =>
      el('button', { type: 'button', className: 'secondary small', textContent: text, disabled: !LESSON[index + d], ariaLabel: label, onclick: () => step(d) });
    const answer = el('details', { className: 'lesson-answer' }, el('summary', { textContent: 'Show the answer' }), el('p', { textContent: s.answer }));
    const look = el('button', { type: 'button', className: 'link', textContent: 'Look at it', onclick: () => mark(s.look) });
    panel.replaceChildren(
      el('h2', { id: 'lesson-heading', textContent: `Lesson, step ${index + 1} of ${LESSON.length}: ${s.title}` }),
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
    );
    panel.dataset.step = String(index + 1);
  }

  // Opens step i; `load: false` keeps the scenario shown (a link that carries its own).
  function open(i, { load: loading = true } = {}) {
    if (!LESSON[i]) return false;
    index = i;
    panel.hidden = false;
    render();
    if (loading) load(JSON.stringify(LESSON[i].scenario), LESSON[i].knownIc);
    mark(LESSON[i].look);
    onStep(i);
    return true;
  }

  function step(d) {
    return index !== null && open(index + d);
  }

  function close() {
    index = null;
    panel.hidden = true;
    delete panel.dataset.step;
    mark(null);
    onStep(null);
  }

  return { open, step, close, active: () => index, step0: (i) => LESSON[i] ?? null };
}
