// The About panel (a dialog in index.html, whose equations are MathML there): its parameter
// table is built from the library's scenario format and its shortcut table from the shortcut
// list, so neither can drift from what the solver and the page do.

import { allowedWords, t, tOr } from './i18n.js';
import { actuatorFields, icFields, topFields } from './scenario.js';
import { CANVAS_KEYS, SHORTCUTS } from './shortcuts.js';

const MATHML = 'http://www.w3.org/1998/Math/MathML';

function mathNode(tag, ...children) {
  const node = document.createElementNS(MATHML, tag);
  node.append(...children);
  return node;
}

// A token: numbers as <mn>, the rest as <mi> (one letter italic, longer names upright).
const token = (text) => mathNode(/^[0-9.]+$/.test(text) ? 'mn' : 'mi', text);

// "a_IC^2" -> <math><msubsup><mi>a</mi><mi>IC</mi><mn>2</mn></msubsup></math>, from nodes.
function symbolMath(spec) {
  const [, base, lower, upper] = /^([^_^]+)(?:_([^^]+))?(?:\^(.+))?$/.exec(spec);
  let node = token(base);
  if (lower && upper) node = mathNode('msubsup', node, token(lower), token(upper));
  else if (lower) node = mathNode('msub', node, token(lower));
  else if (upper) node = mathNode('msup', node, token(upper));
  // Its text for a reader that does not read MathML (a table's row header needs one):
  // "a IC²", "t f".
  const math = mathNode('math', node);
  const power = { 2: '²', 3: '³' }[upper] ?? (upper ? `^${upper}` : '');
  math.setAttribute('aria-label', `${base}${lower ? ` ${lower}` : ''}${power}`);
  return math;
}

function row(...cells) {
  const tr = document.createElement('tr');
  for (const [i, content] of cells.entries()) {
    const cell = document.createElement(i === 0 ? 'th' : 'td');
    if (i === 0) cell.scope = 'row';
    cell.append(content);
    tr.append(cell);
  }
  return tr;
}

function code(text) {
  const node = document.createElement('code');
  node.textContent = text;
  return node;
}

function keys(names) {
  const span = document.createElement('span');
  names.forEach((name, i) => {
    const kbd = document.createElement('kbd');
    kbd.textContent = name;
    span.append(...(i > 0 ? [t('about.keys.or'), kbd] : [kbd]));
  });
  return span;
}

// "a number in (0, 1]" -> "(0, 1]"; "a whole number in [1, 64]" -> "whole, [1, 64]".
const allowed = (f) => {
  const whole = /^a whole number in (.+)$/.exec(f.allowed);
  return whole ? t('about.allowed.whole', { range: whole[1] }) : f.allowed.replace(/^a number in /, '');
};
// A field's sentence, translated by its key (the library's English where the catalogue has none).
const detail = (group, f) => tOr(`field.${group}${f.key}.detail`, f.detail);

/** Fills the About dialog's tables (the parameter table once the format is known). */
export function fillAbout(dialog) {
  dialog.querySelector('#about-parameters tbody').replaceChildren(
    ...topFields().map((f) => row(symbolMath(f.symbol), code(f.key), detail('', f), String(f.default), allowed(f))),
    ...actuatorFields().map((f) => row(symbolMath(f.symbol), code(`actuators[i].${f.key}`), detail('actuators.', f), String(f.default), allowed(f))),
    ...icFields().map((f) => row(symbolMath(f.symbol), code(`initial_condition.${f.key}`), detail('initial_condition.', f), t('about.not-given'), '')),
  );
  dialog.querySelector('#about-shortcuts tbody').replaceChildren(
    ...SHORTCUTS.map((s) => row(keys(s.names), s.does)),
    ...CANVAS_KEYS.map((s) => row(keys(s.names), t('about.canvas-key', { does: s.does }))),
  );
}

/** Opens the About dialog, scrolled to the element with id `at` when given. */
export function openAbout(dialog, at) {
  if (!dialog.open) dialog.showModal();
  const target = at ? dialog.querySelector(`#${at}`) : null;
  if (target) {
    target.scrollIntoView({ block: 'start' });
    target.focus({ preventScroll: true });
  } else {
    dialog.scrollTop = 0;
  }
}
