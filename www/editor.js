// The scenario editor: one text input per field (labelled with its symbol and meaning), the
// actuator list, the known initial condition, and the library's validation message shown
// next to the field it names. It holds the draft (the texts typed); it never validates.

import { ACTUATOR_COLOURS } from './chart.js';
import { libraryMessage, readDecimal, t, tOr } from './i18n.js';
import { actuatorFields, draftDimension, limits, newActuator, topFields } from './scenario.js';

const el = (tag, props = {}, ...children) => {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'dataset') Object.assign(node.dataset, v);
    else if (k in node) node[k] = v;
    else node.setAttribute(k, v);
  }
  node.append(...children);
  return node;
};

// "a_IC^2" -> a<sub>IC</sub><sup>2</sup>, built from nodes (never from markup).
function symbol(spec) {
  const [, base, lower, upper] = /^([^_^]+)(?:_([^^]+))?(?:\^(.+))?$/.exec(spec);
  const span = el('span', { className: 'sym' }, base);
  if (lower) span.append(el('sub', {}, lower));
  if (upper) span.append(el('sup', {}, upper));
  return span;
}

// How soon the start field shows where a drag has moved the start (see setStart).
export const FOLLOW_FIELD_MS = 100;

const idFor = (path) => `f-${path.replace(/[^a-z0-9_]+/gi, '-').replace(/-$/, '')}`;

// A field's label in the page's language, by its key (`field.modes.meaning`,
// `field.actuators.start.meaning`); the library's English where the catalogue has none.
const meaning = (path, f) => tOr(`field.${path.startsWith('actuators[') ? 'actuators.' : ''}${f.key}.meaning`, f.meaning);

/**
 * @param root      the element the editor fills
 * @param onChange  called with (reason) after every edit: 'input' (typing, debounce it),
 *                  'commit' (Enter, a button: solve now) or 'structure' (actuator added or removed)
 */
export function createEditor(root, { onChange, onSelect }) {
  let draft = null;
  // Starts set by a drag that their fields do not show yet (selector -> text), written by
  // showStarts: a field rewritten at every move of a drag cost the page a layout and a
  // repaint a frame (about a third of the main thread's time during a drag).
  const unshown = new Map();
  let showTimer = 0;
  function showStarts() {
    clearTimeout(showTimer);
    showTimer = 0;
    for (const [selector, text] of unshown) {
      const node = root.querySelector(selector);
      if (node) node.value = text;
    }
    unshown.clear();
  }
  const topBox = root.querySelector('#top-fields');
  const list = root.querySelector('#actuator-list');
  const addButton = root.querySelector('#add-actuator');
  const icKind = root.querySelector('#ic-kind');
  const icText = root.querySelector('#ic-values');
  const knownIc = root.querySelector('#known-ic');
  const general = root.querySelector('#scenario-error');

  // A text input and its note, which says how a number typed with a decimal comma was read
  // ("0,25": read as 0.25) in a language that writes one.
  function input(id, path, f, value, assign, label) {
    const note = el('p', { id: `${id}-note`, className: 'field-note', hidden: true, 'aria-live': 'polite' });
    const node = el('input', {
      id,
      type: 'text',
      inputMode: f.range.whole ? 'numeric' : 'decimal',
      autocomplete: 'off',
      spellcheck: false,
      placeholder: String(f.default),
      value,
      dataset: { path, step: String(f.step) },
      'aria-describedby': `${id}-error ${id}-note`,
    });
    if (label) node.setAttribute('aria-label', label);
    const showRead = () => {
      const { read } = readDecimal(node.value);
      note.hidden = read === null;
      note.textContent = read === null ? '' : t('input.read-as', { value: String(read) });
    };
    node.addEventListener('input', () => {
      assign(node.value);
      showRead();
      onChange('input');
    });
    node.addEventListener('keydown', (event) => nudge(event, node, f, assign));
    showRead();
    return [node, note];
  }

  // One field: a text input; a per-axis field in 2D: x and y inputs (the error, which names
  // the field, shows under both); `dimension`: a switch between its allowed values. The
  // error follows the input at once; the decimal-comma note comes after it.
  function field(path, f, value, assign) {
    const id = idFor(path);
    const error = el('p', { id: `${id}-error`, className: 'field-error', hidden: true, dataset: { errorFor: path } });
    const label = (forId) => el('label', { htmlFor: forId }, symbol(f.symbol), ' ', el('span', { className: 'meaning' }, meaning(path, f)));
    if (f.key === 'dimension' && f.range.whole) {
      const select = el('select', { id, dataset: { path }, 'aria-describedby': `${id}-error` });
      for (let d = f.range.min; d <= f.range.max; d++) select.append(new Option(`${d}D`, String(d)));
      select.value = String(value).trim() === '' ? String(f.default) : String(value);
      select.addEventListener('change', () => {
        assign(select.value);
        renderTop();
        renderActuators();
        onChange('structure');
      });
      return el('div', { className: 'field', dataset: { path } }, label(id), select, error);
    }
    if (!f.per_axis) {
      const [node, note] = input(id, path, f, value, assign);
      return el('div', { className: 'field', dataset: { path } }, label(id), node, error, note);
    }
    // The draft holds a per-axis field as [x, y] texts; the inputs write into that pair.
    const [vx, vy] = value;
    const setAxis = (axis) => (v) => {
      value[axis] = v;
    };
    if (draftDimension(draft) !== 2) {
      const [node, note] = input(id, path, f, vx, setAxis(0));
      return el('div', { className: 'field', dataset: { path } }, label(id), node, error, note);
    }
    const [x, xNote] = input(id, path, f, vx, setAxis(0), `${meaning(path, f)}, x`);
    const [y, yNote] = input(`${id}-y`, path, f, vy, setAxis(1), `${meaning(path, f)}, y`);
    y.dataset.axis = 'y';
    x.dataset.axis = 'x';
    const pair = el('div', { className: 'axis-pair' }, el('span', { className: 'axis' }, 'x'), x, el('span', { className: 'axis' }, 'y'), y);
    return el('div', { className: 'field per-axis', dataset: { path } }, label(id), pair, error, xNote, yNote);
  }

  // ArrowUp/ArrowDown step a number (Shift: ×10, Alt: ×0.1); Enter solves at once.
  function nudge(event, input, f, assign) {
    if (event.key === 'Enter') {
      event.preventDefault();
      onChange('commit');
      return;
    }
    if (event.key !== 'ArrowUp' && event.key !== 'ArrowDown') return;
    const typed = readDecimal(input.value).text;
    const x = Number(typed === '' ? f.default : typed);
    if (!Number.isFinite(x)) return;
    event.preventDefault();
    const step = f.step * (event.shiftKey ? 10 : event.altKey ? 0.1 : 1) * (event.key === 'ArrowUp' ? 1 : -1);
    input.value = String(Number((x + step).toPrecision(12)));
    assign(input.value);
    onChange('input');
  }

  function renderTop() {
    // The dimension first: it decides which inputs the others have.
    const fields = [...topFields()].sort((a, b) => (b.key === 'dimension') - (a.key === 'dimension'));
    topBox.replaceChildren(
      ...fields.map((f) =>
        field(f.key, f, draft.top[f.key], (v) => {
          draft.top[f.key] = v;
        }),
      ),
    );
  }

  function renderActuators() {
    const m = draft.actuators.length;
    list.replaceChildren(
      ...draft.actuators.map((a, i) => {
        const path = `actuators[${i}]`;
        const remove = el('button', {
          type: 'button',
          className: 'secondary small',
          textContent: t('editor.remove'),
          disabled: m === 1,
          'aria-label': t('editor.remove.aria', { n: i + 1 }),
        });
        remove.addEventListener('click', () => {
          draft.actuators.splice(i, 1);
          renderActuators();
          onChange('structure');
        });
        const swatch = el('span', { className: 'swatch', 'aria-hidden': 'true' });
        swatch.style.setProperty('--swatch', ACTUATOR_COLOURS[i % ACTUATOR_COLOURS.length]);
        const legendEl = el('legend', {}, swatch, t('editor.actuator', { n: i + 1 }));
        const fields = actuatorFields().map((f) =>
          field(`${path}.${f.key}`, f, a[f.key], (v) => {
            a[f.key] = v;
          }),
        );
        const error = el('p', { className: 'field-error', hidden: true, dataset: { errorFor: path } });
        const box = el('fieldset', { className: 'actuator', dataset: { path } }, legendEl, el('div', { className: 'grid' }, ...fields), error, remove);
        box.addEventListener('focusin', () => onSelect?.(i));
        return box;
      }),
    );
    addButton.disabled = m >= limits().actuators;
  }

  function renderIc() {
    icKind.value = draft.ic.kind;
    icText.value = draft.ic.text;
    icText.disabled = draft.ic.kind === 'none';
  }

  addButton.addEventListener('click', () => {
    draft.actuators.push(newActuator(freeSpot(draft.actuators.map((a) => Number(a.start[0])))));
    renderActuators();
    onChange('structure');
  });
  icKind.addEventListener('change', () => {
    draft.ic.kind = icKind.value;
    renderIc();
    onChange('commit');
  });
  icText.addEventListener('input', () => {
    draft.ic.text = icText.value;
    onChange('input');
  });
  knownIc.addEventListener('change', () => onChange('commit'));

  const editor = {
    get draft() {
      return draft;
    },
    get knownIc() {
      return knownIc.checked;
    },
    set knownIc(v) {
      knownIc.checked = Boolean(v);
    },
    /** The space dimension the draft is in (1 or 2). */
    get dimension() {
      return draftDimension(draft);
    },
    /**
     * The actuator starts: numbers in 1D, [x, y] in 2D (NaN where the text is not one; an
     * empty text is the field's default).
     */
    starts() {
      const f = actuatorFields().find((g) => g.key === 'start');
      const num = (text) => {
        const typed = readDecimal(text).text;
        return typed === '' ? f.default : Number(typed);
      };
      const two = draftDimension(draft) === 2;
      return draft.actuators.map((a) => (two ? [num(a.start[0]), num(a.start[1])] : num(a.start[0])));
    },
    setDraft(next) {
      unshown.clear(); // the fields are rendered from the new draft
      draft = structuredClone(next);
      renderTop();
      renderActuators();
      renderIc();
      editor.clearErrors();
    },
    /**
     * Sets actuator i's start (a drag on a canvas, a key press): a number, or [x, y] in 2D.
     * The draft has it at once; with `following` (a drag's move, more to come) its field
     * shows it within FOLLOW_FIELD_MS, otherwise at once.
     */
    setStart(i, value, { following = false } = {}) {
      const round = (v) => String(Number(v.toFixed(3)));
      const texts = Array.isArray(value) ? value.map(round) : [round(value)];
      const id = idFor(`actuators[${i}].start`);
      texts.forEach((text, axis) => {
        draft.actuators[i].start[axis] = text;
        unshown.set(`#${id}${axis === 1 ? '-y' : ''}`, text);
      });
      if (!following) showStarts();
      else if (!showTimer) showTimer = setTimeout(showStarts, FOLLOW_FIELD_MS);
    },
    setInitialCondition(kind, values) {
      draft.ic = { kind, text: values.map((v) => String(v)).join(', ') };
      renderIc();
    },
    /**
     * Shows a library error ({path, message}) next to the field its path names
     * (`actuators[1].half_width`), or above the form when it names none. Returns the element
     * showing it.
     */
    showError({ path, message }) {
      editor.clearErrors();
      const target = errorTarget(path);
      const node = target ?? general;
      node.textContent = libraryMessage(message);
      node.hidden = false;
      if (target?.parentElement?.classList.contains('field')) {
        for (const input of target.parentElement.querySelectorAll('input, select')) input.setAttribute('aria-invalid', 'true');
      }
      if (target?.dataset.errorFor === 'initial_condition') icText.setAttribute('aria-invalid', 'true');
      return node;
    },
    clearErrors() {
      for (const node of root.querySelectorAll('.field-error')) {
        node.hidden = true;
        node.textContent = '';
      }
      for (const node of root.querySelectorAll('[aria-invalid]')) node.removeAttribute('aria-invalid');
    },
  };

  // The error element for the longest prefix of the field path that the form has:
  // actuators[1].half_width, then actuators[1], then actuators.
  function errorTarget(path) {
    if (!path) return null;
    for (;;) {
      const node = [...root.querySelectorAll('.field-error')].find((n) => n.dataset.errorFor === path);
      if (node) return node;
      const shorter = path.replace(/(\[\d+\]|\.[a-z_]+)$/, '');
      if (shorter === path) return null;
      path = shorter;
    }
  }

  return editor;
}

// The middle of the widest gap between the walls and the given positions.
function freeSpot(positions) {
  const xs = [0, ...positions.filter(Number.isFinite).map((x) => Math.min(1, Math.max(0, x))), 1].sort((a, b) => a - b);
  let best = 0.5;
  let width = -1;
  for (let i = 1; i < xs.length; i++) {
    if (xs[i] - xs[i - 1] > width) {
      width = xs[i] - xs[i - 1];
      best = (xs[i] + xs[i - 1]) / 2;
    }
  }
  return Number(best.toFixed(3));
}
