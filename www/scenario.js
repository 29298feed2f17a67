// The scenario as the page edits it: the field list (symbol, meaning, default), presets as
// plain data, and the share link (only what differs from the defaults, compressed).
// Validation is not here: the worker runs the library's own `validateScenario`.

/** Top-level numeric fields, in the order the editor shows them. */
export const TOP_FIELDS = [
  { key: 'modes', symbol: 'N', meaning: 'sine modes (Galerkin)', def: 14, step: 1 },
  { key: 'intervals', symbol: 'K', meaning: 'guidance intervals', def: 100, step: 10 },
  { key: 'diffusivity', symbol: 'a', meaning: 'diffusivity', def: 0.01, step: 0.001 },
  { key: 'horizon', symbol: 't_f', meaning: 'horizon (final time)', def: 1, step: 0.1 },
  { key: 'state_weight', symbol: 'Q', meaning: 'state weight (times I)', def: 1, step: 0.1 },
  { key: 'terminal_weight', symbol: 'Q_f', meaning: 'terminal state weight (times I)', def: 1, step: 0.1 },
  { key: 'ic_norm_squared', symbol: 'a_IC^2', meaning: 'squared norm of the unknown z₀', def: 1, step: 1 },
];

/** Fields of one actuator (its motion ξ' = αξ + βp, footprint and costs). */
export const ACTUATOR_FIELDS = [
  { key: 'start', symbol: 'ξ_0', meaning: 'start position', def: 0.5, step: 0.01 },
  { key: 'half_width', symbol: 'w', meaning: 'footprint half width (height 1/2w)', def: 0.005, step: 0.001 },
  { key: 'gain', symbol: 'b', meaning: 'input gain', def: 1, step: 0.1 },
  { key: 'control_weight', symbol: 'R', meaning: 'control weight', def: 0.1, step: 0.01 },
  { key: 'drift', symbol: 'α', meaning: 'drift in ξ′ = αξ + βp', def: 0, step: 0.1 },
  { key: 'steering', symbol: 'β', meaning: 'steering gain in ξ′ = αξ + βp', def: 1, step: 0.1 },
  { key: 'guidance_weight', symbol: 'γ', meaning: 'guidance weight, ∫γp² dt', def: 0.1, step: 0.01 },
  { key: 'position_weight', symbol: 'q', meaning: 'position weight, ∫qξ² dt', def: 0, step: 0.1 },
  { key: 'terminal_position_weight', symbol: 'q_f', meaning: 'terminal position weight', def: 0, step: 0.1 },
  { key: 'target', symbol: 'ξ_f', meaning: 'terminal target', def: 0.5, step: 0.01 },
];

export const MAX_ACTUATORS = 8;

const ACTUATOR_DEFAULTS = Object.fromEntries(ACTUATOR_FIELDS.map((f) => [f.key, f.def]));

/** Presets: plain scenario objects (what differs from the paper's example) and the problem. */
export const PRESETS = [
  { name: 'Paper example (a_IC² = 1, ξ₀ = 0.5)', scenario: {}, knownIc: false },
  { name: 'Paper example, a_IC² = 10', scenario: { ic_norm_squared: 10 }, knownIc: false },
  { name: 'Start near the wall (ξ₀ = 0.1)', scenario: { actuators: [{ start: 0.1 }] }, knownIc: false },
  {
    name: 'Two actuators (ξ₀ = 0.3, 0.7)',
    scenario: { actuators: [{ start: 0.3 }, { start: 0.7 }] },
    knownIc: false,
  },
  {
    name: 'Known z₀ = √2 sin(πx) (P1)',
    scenario: { initial_condition: { coefficients: [1, ...Array(13).fill(0)] } },
    knownIc: true,
  },
];

/**
 * The scenario object for the editor's text values. An empty text leaves the field out (its
 * default applies); a text that is not a number is passed on as a string so that the
 * library's validation names the field.
 */
export function scenarioFromDraft(draft) {
  const out = {};
  for (const f of TOP_FIELDS) {
    const v = parseValue(draft.top[f.key]);
    if (v !== undefined) out[f.key] = v;
  }
  out.actuators = draft.actuators.map((a) => {
    const o = {};
    for (const f of ACTUATOR_FIELDS) {
      const v = parseValue(a[f.key]);
      if (v !== undefined) o[f.key] = v;
    }
    return o;
  });
  if (draft.ic.kind !== 'none') {
    const values = draft.ic.text
      .split(/[\s,;]+/)
      .filter((t) => t !== '')
      .map((t) => parseValue(t));
    out.initial_condition = { [draft.ic.kind]: values };
  }
  return out;
}

function parseValue(text) {
  const t = String(text ?? '').trim();
  if (t === '') return undefined;
  const x = Number(t);
  return Number.isFinite(x) ? x : t;
}

/** The editor's text values for a complete scenario (as `validateScenario` returns it). */
export function draftFromScenario(s) {
  const text = (x) => (x === undefined ? '' : String(x));
  const top = Object.fromEntries(TOP_FIELDS.map((f) => [f.key, text(s[f.key] ?? f.def)]));
  const actuators = (s.actuators?.length ? s.actuators : [{}]).map((a) =>
    Object.fromEntries(ACTUATOR_FIELDS.map((f) => [f.key, text(a[f.key] ?? f.def)])),
  );
  let ic = { kind: 'none', text: '' };
  const given = s.initial_condition;
  if (given?.coefficients) ic = { kind: 'coefficients', text: given.coefficients.join(', ') };
  else if (given?.samples) ic = { kind: 'samples', text: given.samples.join(', ') };
  return { top, actuators, ic };
}

/** A new actuator's text values: the defaults, started at `start`. */
export function newActuator(start) {
  const a = Object.fromEntries(ACTUATOR_FIELDS.map((f) => [f.key, String(f.def)]));
  a.start = String(start);
  return a;
}

/** What a complete scenario changes from the defaults (the share link's content). */
export function diffFromDefaults(s) {
  const out = {};
  for (const f of TOP_FIELDS) if (s[f.key] !== f.def) out[f.key] = s[f.key];
  const acts = s.actuators.map((a) => {
    const o = {};
    for (const [k, d] of Object.entries(ACTUATOR_DEFAULTS)) if (a[k] !== d) o[k] = a[k];
    return o;
  });
  if (!(acts.length === 1 && Object.keys(acts[0]).length === 0)) out.actuators = acts;
  if (s.initial_condition) out.initial_condition = s.initial_condition;
  return out;
}

// ---------------------------------------------------------------- share link
// #z=<base64url(deflate-raw(JSON))> (or #j=<base64url(JSON)> where CompressionStream is
// missing), then &p1 when the known-initial-condition problem is chosen.

const b64url = (bytes) => {
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replaceAll('+', '-').replaceAll('/', '_').replace(/=+$/, '');
};
/** Caps on what a share link or a pasted scenario may hold (the library's MAX_SCENARIO_BYTES). */
export const MAX_LINK_CHARS = 64 * 1024; // the hash text, before any decoding
export const MAX_SCENARIO_BYTES = 1 << 20; // the scenario JSON, after decompression (UTF-8 bytes)

/** A share link the page refuses; its message says why (it never holds the link's text). */
export class LinkError extends Error {}

const KiB = (n) => `${Math.ceil(n / 1024)} KiB`;

const unb64url = (text) => {
  if (!/^[A-Za-z0-9_-]*$/.test(text) || text.length % 4 === 1) {
    throw new LinkError('its data is not valid base64url (the link may have been cut off or altered)');
  }
  const bin = atob(text.replaceAll('-', '+').replaceAll('_', '/'));
  return Uint8Array.from(bin, (c) => c.charCodeAt(0));
};
const pipe = async (bytes, transform) =>
  new Uint8Array(await new Response(new Blob([bytes]).stream().pipeThrough(transform)).arrayBuffer());

// Inflates raw-deflate bytes, reading the output a chunk at a time and giving up as soon as it
// passes `limit` bytes, so a small zip bomb never gets to allocate its full size.
async function inflateCapped(bytes, limit) {
  const reader = new Blob([bytes]).stream().pipeThrough(new DecompressionStream('deflate-raw')).getReader();
  const chunks = [];
  let size = 0;
  try {
    for (;;) {
      const { done, value } = await reader.read();
      if (done) break;
      size += value.byteLength;
      if (size > limit) {
        reader.cancel().catch(() => {});
        throw new LinkError(`its scenario is larger than ${KiB(limit)} once decompressed (the limit is ${KiB(limit)})`);
      }
      chunks.push(value);
    }
  } catch (e) {
    if (e instanceof LinkError) throw e;
    throw new LinkError('its data is not valid compressed data (the link may have been cut off or altered)');
  }
  const out = new Uint8Array(size);
  let at = 0;
  for (const c of chunks) {
    out.set(c, at);
    at += c.byteLength;
  }
  return out;
}

function utf8(bytes) {
  try {
    return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  } catch {
    throw new LinkError('its scenario is not UTF-8 text');
  }
}

/** The size of a scenario text in UTF-8 bytes, or null when it is within MAX_SCENARIO_BYTES. */
export function oversize(text) {
  // Cheap bounds first: a UTF-16 unit is 1 to 3 UTF-8 bytes.
  if (text.length * 3 <= MAX_SCENARIO_BYTES) return null;
  if (text.length > MAX_SCENARIO_BYTES) return text.length;
  const n = new TextEncoder().encode(text).byteLength;
  return n > MAX_SCENARIO_BYTES ? n : null;
}

/** The URL hash (without '#') for a scenario diff and problem; '' for the paper's example. */
export async function encodeLink(diff, knownIc) {
  const parts = [];
  if (Object.keys(diff).length > 0) {
    const json = new TextEncoder().encode(JSON.stringify(diff));
    parts.push(
      typeof CompressionStream === 'function'
        ? `z=${b64url(await pipe(json, new CompressionStream('deflate-raw')))}`
        : `j=${b64url(json)}`,
    );
  }
  if (knownIc) parts.push('p1');
  return parts.join('&');
}

/**
 * The scenario JSON text and problem in a URL hash, or null when it holds none. Throws a
 * LinkError, before any decoding work, for a hash over MAX_LINK_CHARS, and while inflating
 * as soon as the scenario passes MAX_SCENARIO_BYTES.
 */
export async function decodeLink(hash) {
  const raw = hash.replace(/^#/, '');
  if (raw.length > MAX_LINK_CHARS) {
    throw new LinkError(`it is too long (${KiB(raw.length)} of link data; the limit is ${KiB(MAX_LINK_CHARS)})`);
  }
  const params = new URLSearchParams(raw);
  const knownIc = params.has('p1');
  let text = '{}';
  if (params.has('z')) {
    if (typeof DecompressionStream !== 'function') throw new LinkError('this browser cannot decompress it');
    text = utf8(await inflateCapped(unb64url(params.get('z')), MAX_SCENARIO_BYTES));
  } else if (params.has('j')) {
    const bytes = unb64url(params.get('j'));
    if (bytes.byteLength > MAX_SCENARIO_BYTES) throw new LinkError(`its scenario is larger than ${KiB(MAX_SCENARIO_BYTES)}`);
    text = utf8(bytes);
  } else if (!knownIc) {
    return null;
  }
  return { text, knownIc };
}
