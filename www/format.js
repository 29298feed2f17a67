// Number formatting for the result panel.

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
