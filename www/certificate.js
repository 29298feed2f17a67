// The optimality certificate of an AP result, as the page shows it beside the cost. The
// library writes it (src/optimize/eigenspace.rs) in each Solution as `certificate`:
// {multiplicity r, values (the r top eigenvalues of S_N(0)), spread, dual (Y, r×r, ⪰ 0,
// trace 1), stationarity (the smallest ‖∇J_m + a_IC² Σ Y_ij ∇(u_iᵀS_N(0)u_j)‖), scale,
// relative, converged, gradient_norm_first_vector, worst_case}, and `crossing` when the
// crossing step produced the point. A result written before that has `top_eigenspace`
// instead ({multiplicity, values, optimality: the same stationarity, absolute,
// gradient_norm_first_vector, worst_case}: no scale, no verdict); it is read as such. The
// verdict is the library's `converged`: the page applies no tolerance of its own. No DOM here
// (tests/e2e/certificate.test.mjs runs it in Node).

import { sig } from './format.js';
import { t } from './i18n.js';

/**
 * A solution's certificate in one shape: the library's fields, `crossing`, and `legacy`
 * (true when read from `top_eigenspace`: then relative, scale, converged, spread and dual are
 * null); null when the solution has neither (P1, or a result that carries none).
 */
export function certificateOf(solution) {
  const c = solution?.certificate;
  if (c) return { ...c, crossing: Boolean(solution.crossing), legacy: false };
  const top = solution?.top_eigenspace;
  if (!top) return null;
  return {
    multiplicity: top.multiplicity,
    values: top.values,
    spread: null,
    dual: null,
    stationarity: top.optimality ?? top.stationarity,
    scale: null,
    relative: null,
    converged: null,
    gradient_norm_first_vector: top.gradient_norm_first_vector,
    worst_case: top.worst_case,
    crossing: false,
    legacy: true,
  };
}

/** 'certified', 'not converged', or 'unjudged' (a legacy certificate carries no verdict). */
export const verdictOf = (c) => (c.converged === null ? 'unjudged' : c.converged ? 'certified' : 'not converged');

// Two significant digits, in exponent form below 1e-3 (a stationarity is 1e-9 to 1e-2).
const num = (x) => (typeof x === 'number' && x !== 0 && Math.abs(x) < 1e-3 ? x.toExponential(1) : sig(x, 2));
const matrix = (rows) => `[${rows.map((row) => row.map((v) => sig(v, 2)).join(' ')).join('; ')}]`;

/**
 * What the page says of a certificate: `verdict` (verdictOf), the parts of the headline's
 * line — `lead` ("optimum certified", "not converged", or null), `multiplicity` and
 * `stationarity` (the number shown: the relative one, or the absolute one of a legacy
 * certificate; `stationarityText` as shown) and `measure` ('relative' or 'absolute') — `line` (the whole headline text),
 * and `explain`: what the numbers mean, in sentences (the tooltip and the Result panel).
 */
export function describe(c) {
  const verdict = verdictOf(c);
  const lead = { certified: t('cert.certified'), 'not converged': t('cert.not-converged'), unjudged: null }[verdict];
  const measure = t(c.legacy ? 'cert.absolute' : 'cert.relative');
  const stationarity = c.legacy ? c.stationarity : c.relative;
  const line = `${lead ? `${lead}: ` : ''}${t('cert.line', { multiplicity: c.multiplicity, stationarity: num(stationarity), measure })}`;
  const r = c.multiplicity;
  const values = c.values.map((v) => sig(v, 10)).join(', ');
  const top =
    r === 1
      ? t('cert.simple', { values })
      : t('cert.repeated', { r, values: `${values}${c.spread === null ? '' : t('cert.spread', { spread: num(c.spread) })}` });
  const sum = r === 1 ? '‖∇J_m + a_IC² ∇λmax‖' : '‖∇J_m + a_IC² Σ Y_ij ∇(u_iᵀS_N(0)u_j)‖';
  const dual = c.dual && r > 1 ? t('cert.dual', { matrix: matrix(c.dual) }) : '';
  const measured = c.legacy
    ? t('cert.legacy', { sum, dual, value: num(c.stationarity), first: num(c.gradient_norm_first_vector) })
    : t(c.converged ? 'cert.measured.converged' : 'cert.measured.short', { sum, dual, value: num(c.stationarity), relative: num(c.relative), scale: num(c.scale) });
  const how = c.crossing ? t('cert.crossing') : '';
  return { verdict, lead, multiplicity: r, stationarity, stationarityText: num(stationarity), measure, line, explain: `${top} ${measured}${how}` };
}
