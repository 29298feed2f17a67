// What the page writes: numbers as text, and text into its elements (textContent only).

export const $ = (id) => document.getElementById(id);
/** {vAp: #PREFIX-v-ap, …}: the elements #PREFIX-NAME for the names listed, camelCased. */
export const byIds = (prefix, names) => Object.fromEntries(names.split(' ').map((n) => [n.replace(/-(\w)/g, (_, c) => c.toUpperCase()), $(`${prefix}-${n}`)]));

/** `x` with `digits` significant digits, or an em dash when it is missing or not finite. */
export function sig(x, digits) {
  if (typeof x !== 'number' || !Number.isFinite(x)) return '—';
  return x.toPrecision(digits);
}

/** Seconds as "2.41 s" (or "850 ms" under one second). */
export function duration(seconds) {
  if (typeof seconds !== 'number' || !Number.isFinite(seconds)) return '—';
  return seconds < 1 ? `${Math.round(seconds * 1000)} ms` : `${seconds.toFixed(2)} s`;
}

/** Shows `text` in `el` and keeps `value` (a number) in its data-value, for tests and tools. */
export function put(el, text, value) {
  // Unchanged text is left alone: a write lays the page out again even when it is the same
  // (a drag shows up to 20 results a second).
  if (el.textContent !== text) el.textContent = text;
  if (value === undefined) delete el.dataset.value;
  else if (el.dataset.value !== String(value)) el.dataset.value = String(value);
}

/** A table row: each cell text, or [text, value] (put); `head`: the first cell heads the row. */
export function row(cells, head = false) {
  const tr = document.createElement('tr');
  cells.forEach((cell, i) => {
    const td = document.createElement(head && i === 0 ? 'th' : 'td');
    if (head && i === 0) td.scope = 'row';
    put(td, ...(Array.isArray(cell) ? cell : [cell]));
    tr.append(td);
  });
  return tr;
}

/** A status line: its text, and its `kind` (done, error, …) as a class beside `base`. */
export function status(el, text, kind = '', base = 'progress') {
  if (el.textContent !== text) el.textContent = text;
  const className = `${base} ${kind ?? ''}`.trim();
  if (el.className !== className) el.className = className;
}
