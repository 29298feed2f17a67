// The scenario as the page edits it: the library's description of the format (its fields,
// defaults, ranges and limits, from `scenarioSchema()` in a worker), presets as plain data,
// and the share link (only what differs from the defaults, compressed). Validation is not
// here: the worker runs the library's own `validateScenario`. No default or limit is written
// in this file: each comes from the schema, which `useSchema` sets once the solver is ready.

import { readDecimal, t } from './i18n.js';

let format = null;

/** Sets the library's scenario format (the worker's `scenarioSchema()`), once, at start-up. */
export function useSchema(schema) {
  format = schema;
}
const need = () => {
  if (!format) throw new Error('the scenario format is not known before the solver is ready');
  return format;
};

/**
 * The scenario's numeric fields, in the editor's order: {key, symbol (as in the paper, `_`
 * subscript, `^` superscript), meaning (the editor's label), detail (the About panel's
 * sentence), unit, default, range {min, max, min_open, whole}, allowed (in words), step}.
 */
export const topFields = () => need().top;
/** An actuator's numeric fields (`actuators[i].<key>`), as topFields. */
export const actuatorFields = () => need().actuator;
/** The ways of giving a known initial condition (`initial_condition.<key>`, for P1). */
export const icFields = () => need().initial_condition;
/** Size limits: {scenario_bytes, link_chars, actuators, samples}. */
export const limits = () => need().limits;
/** The scenario format version this page reads and writes (the library's FORMAT_VERSION). */
export const formatVersion = () => need().version;
/** Figure 1's sweep: {from, to, step, xi0 (range), aic2 (defaults), aic2_range, max_points}. */
export const sweepSpec = () => need().sweep;
/**
 * How finely the page samples what it draws and paints: {field_points, field_points_2d,
 * fewest_points, profile_points, painted_points, painted_side}.
 */
export const sampling = () => need().sampling;

// A bump of unit norm centred at x = 0.3: (1 − ((x − 0.3)/0.15)²)², scaled, on x = 0, 0.025, …, 1.
const BUMP = [
  0, 0, 0, 0, 0, 0, 0, 0.267, 0.884, 1.611, 2.263, 2.707, 2.864, 2.707, 2.263, 1.611, 0.884, 0.267,
  ...Array(23).fill(0),
];

/**
 * Presets, for teaching: `scenario` is what differs from the paper's example (exactly what
 * `diffFromDefaults` gives for it, so a loaded preset is recognised), `knownIc` chooses P1,
 * `caption` says in one line what to look at. Each solves in a few seconds.
 */
export const PRESETS = [
  {
    name: t('preset.paper.name'),
    caption: t('preset.paper.caption'),
    scenario: {},
    knownIc: false,
  },
  {
    name: t('preset.paper10.name'),
    caption: t('preset.paper10.caption'),
    scenario: { ic_norm_squared: 10 },
    knownIc: false,
  },
  {
    name: t('preset.off-centre.name'),
    caption: t('preset.off-centre.caption'),
    scenario: { actuators: [{ start: 0.1 }] },
    knownIc: false,
  },
  {
    name: t('preset.two.name'),
    caption: t('preset.two.caption'),
    scenario: { actuators: [{ start: 0.25 }, { start: 0.75 }] },
    knownIc: false,
  },
  {
    name: t('preset.three.name'),
    caption: t('preset.three.caption'),
    scenario: {
      modes: 10,
      intervals: 50,
      actuators: [
        { start: 0.2, steering: 2, guidance_weight: 0.05 },
        { control_weight: 0.2 },
        { start: 0.8, control_weight: 0.4, steering: 0.5, guidance_weight: 0.2 },
      ],
    },
    knownIc: false,
  },
  {
    name: t('preset.bump.name'),
    caption: t('preset.bump.caption'),
    scenario: { actuators: [{ start: 0.7 }], initial_condition: { samples: BUMP } },
    knownIc: true,
  },
  {
    name: t('preset.stationary.name'),
    caption: t('preset.stationary.caption'),
    scenario: { actuators: [{ start: 0.2 }] },
    knownIc: false,
  },
  // The square [0, 1]² (dimension 2, N = modes²): a footprint of half side 0.05 so that it
  // shows on the map, and few modes and intervals, since a 2D multistart costs far more than
  // a 1D one of the same N and K (the dense sweep, the smoothing continuation): these take
  // 3 to 18 s on two busy workers.
  {
    name: t('preset.2d-still.name'),
    caption: t('preset.2d-still.caption'),
    scenario: { dimension: 2, modes: 3, intervals: 10, actuators: [{ start: [0.3, 0.3], half_width: 0.05 }] },
    knownIc: false,
  },
  {
    name: t('preset.2d-cross.name'),
    caption: t('preset.2d-cross.caption'),
    scenario: {
      dimension: 2,
      modes: 3,
      intervals: 10,
      advection: [0.5, 0],
      actuators: [
        { start: [0.5, 0.25], half_width: 0.05 },
        { start: [0.5, 0.75], half_width: 0.05 },
      ],
    },
    knownIc: false,
  },
  {
    name: t('preset.2d-strong.name'),
    caption: t('preset.2d-strong.caption'),
    scenario: { dimension: 2, modes: 3, intervals: 10, advection: [2, 0], actuators: [{ half_width: 0.05 }] },
    knownIc: false,
  },
];

// JSON with every object's keys sorted, so that equal scenarios compare equal as text.
const canonical = (value) =>
  JSON.stringify(value, (_, v) =>
    v && typeof v === 'object' && !Array.isArray(v) ? Object.fromEntries(Object.entries(v).sort(([a], [b]) => (a < b ? -1 : 1))) : v,
  );

/** The index of the preset a scenario diff and problem are, or -1. */
export function presetIndex(diff, knownIc) {
  const key = canonical(diff);
  return PRESETS.findIndex((p) => p.knownIc === knownIc && canonical(p.scenario) === key);
}

/** The space dimension of a draft (1 unless its text says 2). */
export const draftDimension = (draft) => (String(draft.top.dimension ?? '').trim() === '2' ? 2 : 1);

/**
 * The scenario object for the editor's text values. An empty text leaves the field out (its
 * default applies); a text that is not a number is passed on as a string so that the
 * library's validation names the field. A per-axis field's draft is [x, y] texts: in 1D its x
 * is written as a number, in 2D both as [x, y] (an empty one as the field's default, since the
 * pair must be whole).
 */
export function scenarioFromDraft(draft) {
  const two = draftDimension(draft) === 2;
  const value = (f, text) => {
    if (!f.per_axis) return parseValue(text);
    const [x, y] = text;
    if (!two) return parseValue(x);
    const xs = [parseValue(x), parseValue(y)];
    return xs.every((v) => v === undefined) ? undefined : xs.map((v) => v ?? f.default);
  };
  const out = {};
  for (const f of topFields()) {
    const v = value(f, draft.top[f.key]);
    if (v !== undefined) out[f.key] = v;
  }
  out.actuators = draft.actuators.map((a) => {
    const o = {};
    for (const f of actuatorFields()) {
      const v = value(f, a[f.key]);
      if (v !== undefined) o[f.key] = v;
    }
    return o;
  });
  if (draft.ic.kind !== 'none') {
    const numbers = (line) =>
      line
        .split(/[\s,]+/)
        .filter((t) => t !== '')
        .map((word) => parseValue(word));
    // A 2D grid of samples: one row (y) per line or per ';'.
    const values =
      two && draft.ic.kind === 'samples'
        ? draft.ic.text
            .split(/[;\n]+/)
            .map(numbers)
            .filter((row) => row.length > 0)
        : numbers(draft.ic.text.replaceAll(';', ' '));
    out.initial_condition = { [draft.ic.kind]: values };
  }
  return out;
}

// A number typed in the page's language (a decimal comma where it writes one: readDecimal).
function parseValue(text) {
  const typed = readDecimal(text).text;
  if (typed === '') return undefined;
  const x = Number(typed);
  return Number.isFinite(x) ? x : typed;
}

// A field's draft text(s) from a complete scenario's value: [x, y] for a per-axis field (a
// 1D value's y is the default, so that switching to 2D starts from it).
function draftValue(f, v) {
  const text = (x) => (x === undefined ? '' : String(x));
  if (!f.per_axis) return text(v ?? f.default);
  if (Array.isArray(v)) return [text(v[0] ?? f.default), text(v[1] ?? f.default)];
  return [text(v ?? f.default), text(f.default)];
}

/** The editor's text values for a complete scenario (as `validateScenario` returns it). */
export function draftFromScenario(s) {
  const top = Object.fromEntries(topFields().map((f) => [f.key, draftValue(f, s[f.key])]));
  const actuators = (s.actuators?.length ? s.actuators : [{}]).map((a) =>
    Object.fromEntries(actuatorFields().map((f) => [f.key, draftValue(f, a[f.key])])),
  );
  let ic = { kind: 'none', text: '' };
  const given = s.initial_condition;
  if (given?.coefficients) ic = { kind: 'coefficients', text: given.coefficients.join(', ') };
  else if (given?.samples && Array.isArray(given.samples[0])) ic = { kind: 'samples', text: given.samples.map((row) => row.join(', ')).join(';\n') };
  else if (given?.samples) ic = { kind: 'samples', text: given.samples.join(', ') };
  return { top, actuators, ic };
}

/** A new actuator's text values: the defaults, started at `start` (x; y the default). */
export function newActuator(start) {
  const a = Object.fromEntries(actuatorFields().map((f) => [f.key, draftValue(f, undefined)]));
  a.start[0] = String(start);
  return a;
}

// Whether a complete scenario's value is the field's default (each component of a per-axis one).
const isDefault = (f, v) => (Array.isArray(v) ? v.every((x) => x === f.default) : v === f.default);

/** What a complete scenario changes from the defaults (the share link's content). */
export function diffFromDefaults(s) {
  const out = {};
  for (const f of topFields()) if (s[f.key] !== undefined && !isDefault(f, s[f.key])) out[f.key] = s[f.key];
  const acts = s.actuators.map((a) => {
    const o = {};
    for (const f of actuatorFields()) if (!isDefault(f, a[f.key])) o[f.key] = a[f.key];
    return o;
  });
  if (!(acts.length === 1 && Object.keys(acts[0]).length === 0)) out.actuators = acts;
  if (s.initial_condition) out.initial_condition = s.initial_condition;
  return out;
}

// ---------------------------------------------------------------- share link
// #z=<base64url(deflate-raw(JSON))> (or #j=<base64url(JSON)> where CompressionStream is
// missing), then the flags &p1 (the known-initial-condition problem) and &embed (the embed
// view). The JSON is {"version": FORMAT_VERSION, …what differs from the defaults}; the paper's
// example is the page's plain address. Deflate rather than lz-string: the browser's own
// CompressionStream, no dependency, and its output can be read a chunk at a time under a cap.

const b64url = (bytes) => {
  let bin = '';
  for (const b of bytes) bin += String.fromCharCode(b);
  return btoa(bin).replaceAll('+', '-').replaceAll('/', '_').replace(/=+$/, '');
};
// Caps on what a share link or a pasted scenario may hold: limits().link_chars of hash text
// before any decoding, limits().scenario_bytes of scenario JSON (UTF-8) after decompression.

/** A share link the page refuses; its message says why (it never holds the link's text). */
export class LinkError extends Error {}

const KiB = (n) => `${Math.ceil(n / 1024)} KiB`;

const unb64url = (text) => {
  if (!/^[A-Za-z0-9_-]*$/.test(text) || text.length % 4 === 1) {
    throw new LinkError(t('link.error.base64'));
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
        throw new LinkError(t('link.error.inflated', { limit: KiB(limit) }));
      }
      chunks.push(value);
    }
  } catch (e) {
    if (e instanceof LinkError) throw e;
    throw new LinkError(t('link.error.deflate'));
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
    throw new LinkError(t('link.error.utf8'));
  }
}

/** The size of a scenario text in UTF-8 bytes, or null when it is within the limit. */
export function oversize(text) {
  const max = limits().scenario_bytes;
  // Cheap bounds first: a UTF-16 unit is 1 to 3 UTF-8 bytes.
  if (text.length * 3 <= max) return null;
  if (text.length > max) return text.length;
  const n = new TextEncoder().encode(text).byteLength;
  return n > max ? n : null;
}

/** An oversize text's message: "400 KiB; the limit is 1024 KiB". */
export const sizeMessage = (size) => t('size.limit', { size: KiB(size), limit: KiB(limits().scenario_bytes) });

/** The URL hash (without '#') for a scenario diff and problem; '' for the paper's example. */
export async function encodeLink(diff, knownIc) {
  const parts = [];
  if (Object.keys(diff).length > 0) {
    const json = new TextEncoder().encode(JSON.stringify({ version: formatVersion(), ...diff }));
    parts.push(
      typeof CompressionStream === 'function'
        ? `z=${b64url(await pipe(json, new CompressionStream('deflate-raw')))}`
        : `j=${b64url(json)}`,
    );
  }
  if (knownIc) parts.push('p1');
  return parts.join('&');
}

/** A hash from `encodeLink` with flags added (`embed`, `present`, `lesson=3`, `lesson=2d-1`). */
export const withFlags = (hash, flags) => [hash, ...flags].filter(Boolean).join('&');
/** The embed view's hash for a hash from `encodeLink`. */
export const withEmbed = (hash) => withFlags(hash, ['embed']);

// The parts of a hash: the scenario parts (z= or j=), the flags, and the names of the parts
// this page does not know (decoded for display where they are percent-encoded).
function parseHash(raw) {
  const out = { payloads: [], knownIc: false, embed: false, present: false, lesson: null, unknown: [] };
  for (const part of raw.split('&')) {
    const eq = part.indexOf('=');
    const name = eq < 0 ? part : part.slice(0, eq);
    if (name === 'z' || name === 'j') out.payloads.push({ name, data: eq < 0 ? '' : part.slice(eq + 1) });
    else if (part === 'p1') out.knownIc = true;
    else if (part === 'embed') out.embed = true;
    else if (part === 'present') out.present = true;
    else if (name === 'lang') continue; // the page's language (i18n.js reads it; a bad one is ignored)
    else if (/^lesson=(?:[a-z0-9]+-)?[1-9]\d{0,2}$/.test(part)) out.lesson = part.slice(7);
    else if (part !== '') out.unknown.push(readable(part));
  }
  return out;
}

function readable(part) {
  let text = part;
  try {
    text = decodeURIComponent(part);
  } catch {
    // Not valid percent-encoding: shown as it is.
  }
  return text.length > 40 ? `${text.slice(0, 40)}…` : text;
}

/**
 * Whether a hash asks for the embed view (also for a link whose scenario is refused). It
 * needs no schema, so the page can hide the editor before the solver is ready.
 */
export const hasEmbedFlag = (hash) => hash.replace(/^#/, '').split('&').includes('embed');
/** Whether a hash asks for the projector mode (as hasEmbedFlag). */
export const hasPresentFlag = (hash) => hash.replace(/^#/, '').split('&').includes('present');

// A link made by a newer release would be read with this release's meaning of its fields, so
// it is refused by its version before any field is read. A text that is not JSON is left to
// the library's validation, which says where it breaks.
function checkVersion(text) {
  const FORMAT_VERSION = formatVersion();
  let value;
  try {
    value = JSON.parse(text);
  } catch {
    return;
  }
  if (value === null || typeof value !== 'object' || Array.isArray(value) || !Object.hasOwn(value, 'version')) return;
  const v = value.version;
  if (v === FORMAT_VERSION) return;
  if (Number.isInteger(v) && v > FORMAT_VERSION) {
    throw new LinkError(t('link.error.newer', { v, version: FORMAT_VERSION }));
  }
  const what =
    typeof v === 'string' ? t('link.error.version.string', { text: JSON.stringify(readable(v)) }) : typeof v === 'number' ? String(v) : v === null ? 'null' : Array.isArray(v) ? t('link.error.version.list') : typeof v === 'object' ? t('link.error.version.object') : String(v);
  throw new LinkError(t('link.error.version', { what, version: FORMAT_VERSION }));
}

/**
 * What a URL hash holds: `{text, knownIc, embed, present, lesson, unknown}`, `text` the
 * scenario JSON (null when the hash has no scenario part; '{}' for P1 on the defaults),
 * `lesson` the lesson step's name ('3', '2d-1': lessons.js stepNamed) or null, `unknown`
 * the names of the parts the page ignores; null for an empty hash. Throws a LinkError,
 * before any decoding work, for a hash over limits().link_chars, while inflating as soon as
 * the scenario passes limits().scenario_bytes, and for a version other than the format's.
 */
export async function decodeLink(hash) {
  const raw = hash.replace(/^#/, '');
  const { link_chars: MAX_LINK_CHARS, scenario_bytes: MAX_SCENARIO_BYTES } = limits();
  if (raw.length > MAX_LINK_CHARS) {
    throw new LinkError(t('link.error.long', { size: KiB(raw.length), limit: KiB(MAX_LINK_CHARS) }));
  }
  if (raw === '') return null;
  const { payloads, knownIc, embed, present, lesson, unknown } = parseHash(raw);
  if (payloads.length > 1) {
    throw new LinkError(t('link.error.parts', { n: payloads.length, parts: payloads.map((p) => `${p.name}=`).join(', ') }));
  }
  let text = payloads.length === 0 && knownIc ? '{}' : null;
  const [payload] = payloads;
  if (payload?.name === 'z') {
    if (typeof DecompressionStream !== 'function') throw new LinkError(t('link.error.browser'));
    text = utf8(await inflateCapped(unb64url(payload.data), MAX_SCENARIO_BYTES));
  } else if (payload?.name === 'j') {
    const bytes = unb64url(payload.data);
    if (bytes.byteLength > MAX_SCENARIO_BYTES) throw new LinkError(t('link.error.large', { limit: KiB(MAX_SCENARIO_BYTES) }));
    text = utf8(bytes);
  }
  if (text !== null) checkVersion(text);
  return { text, knownIc, embed, present, lesson, unknown };
}
