// The page's languages: one catalogue per language (www/i18n/<code>.js, a flat object of
// key → text with {name} placeholders), the language this page load shows, and what depends
// on it: the static text of index.html (data-i18n attributes), the library's messages and
// field texts, and numbers typed with a decimal comma. Numbers the page writes keep the
// decimal point and scientific notation in every language, like the maths around them.
//
// The language is chosen once per page load: a link's `&lang=xx` (links.js writes it), else
// the one chosen before with the switch (localStorage), else the browser's
// (navigator.languages), else English. The switch saves the choice and reloads the page, so
// that every module draws in one language from the start.

import de from './i18n/de.js';
import en from './i18n/en.js';
import es from './i18n/es.js';
import fr from './i18n/fr.js';

/** The catalogues, by language code; `name` is the language's name in itself. */
export const LANGUAGES = {
  en: { name: 'English', strings: en },
  de: { name: 'Deutsch', strings: de },
  es: { name: 'Español', strings: es },
  fr: { name: 'Français', strings: fr },
};
const STORAGE_KEY = 'diffusion-guidance-language';
// The languages that write 0,25 for 0.25 (their speakers type it in the inputs).
const DECIMAL_COMMA = new Set(['de', 'es', 'fr']);

const known = (code) => typeof code === 'string' && Object.hasOwn(LANGUAGES, code);

/** The `lang=xx` a URL hash names, when it is one of the page's languages; else null. */
export function linkLanguage(hash) {
  for (const part of String(hash).replace(/^#/, '').split('&')) {
    if (part.startsWith('lang=')) {
      const code = part.slice(5).toLowerCase();
      return known(code) ? code : null;
    }
  }
  return null;
}

function remembered() {
  try {
    const code = localStorage.getItem(STORAGE_KEY);
    return known(code) ? code : null;
  } catch {
    return null; // storage refused (a sandboxed frame, a privacy mode)
  }
}

function browserLanguage() {
  for (const tag of navigator.languages ?? [navigator.language]) {
    const code = String(tag ?? '').toLowerCase().split('-')[0];
    if (known(code)) return code;
  }
  return 'en';
}

const fromLink = typeof location === 'undefined' ? null : linkLanguage(location.hash);
const chosen = fromLink ?? (typeof localStorage === 'undefined' ? null : remembered());
const current = chosen ?? (typeof navigator === 'undefined' ? 'en' : browserLanguage());

/** The language this page load shows ('en', 'de', …). */
export const language = () => current;
/** Whether the language was chosen (a link, the switch) rather than the browser's own: a share link then names it. */
export const languageChosen = () => chosen !== null;

/** Whether the page's language writes a decimal comma. */
export const decimalComma = () => DECIMAL_COMMA.has(current);

/**
 * The text for `key` in the page's language (English when the catalogue lacks it), with each
 * {name} replaced by params[name]. An unknown key shows as itself (the catalogue test finds it).
 */
export function t(key, params = {}) {
  const text = LANGUAGES[current].strings[key] ?? en[key] ?? key;
  return text.replace(/\{(\w+)\}/g, (whole, name) => (Object.hasOwn(params, name) ? String(params[name]) : whole));
}

/** `key` when the catalogue has it, else `fallback` (the library's English text). */
export function tOr(key, fallback) {
  return LANGUAGES[current].strings[key] ?? fallback;
}

/** Saves `code` as the page's language and reloads the page in it (the link names it). */
export function setLanguage(code) {
  if (!known(code) || code === current) return;
  try {
    localStorage.setItem(STORAGE_KEY, code);
  } catch {
    // not remembered; the link below still carries it
  }
  const parts = location.hash.replace(/^#/, '').split('&').filter((p) => p !== '' && !p.startsWith('lang='));
  parts.push(`lang=${code}`);
  history.replaceState(null, '', `${location.pathname}${location.search}#${parts.join('&')}`);
  location.reload();
}

/**
 * Reloads the page when its hash now names another of the page's languages (a link pasted into
 * the open page changes only the hash); returns whether it does.
 */
export function followLinkLanguage() {
  const code = linkLanguage(location.hash);
  if (code === null || code === current) return false;
  location.reload();
  return true;
}

/** The language switch: a <select> of the languages, each named in itself; a choice reloads the page in it. */
export function setupLanguageSwitch(select) {
  select.replaceChildren(
    ...Object.entries(LANGUAGES).map(([code, { name }]) => {
      const option = new Option(name, code, false, code === current);
      option.lang = code;
      return option;
    }),
  );
  select.addEventListener('change', () => setLanguage(select.value));
}

/**
 * Fills the static text of `root` from the catalogue: data-i18n (text), data-i18n-html
 * (the catalogue's own markup: sub- and superscripts, code), and data-i18n-<attribute>
 * (aria-label, title, content). Sets <html lang>.
 */
export function translatePage(root = document) {
  document.documentElement.lang = current;
  for (const node of root.querySelectorAll('[data-i18n]')) node.textContent = t(node.dataset.i18n);
  for (const node of root.querySelectorAll('[data-i18n-html]')) node.innerHTML = t(node.dataset.i18nHtml);
  for (const attr of ['aria-label', 'title', 'content', 'placeholder']) {
    const data = `data-i18n-${attr}`;
    for (const node of root.querySelectorAll(`[${data}]`)) node.setAttribute(attr, t(node.getAttribute(data)));
  }
}

/**
 * A number as typed: `{text, read}`, `text` what the library is given (a decimal comma made
 * a point, in a language that writes one: "0,25" → "0.25") and `read` the number when the
 * comma was read so (for the page to say how it read it), else null.
 */
export function readDecimal(typed) {
  const text = String(typed ?? '').trim();
  if (!decimalComma() || !/^[+-]?(\d+,\d*|,\d+)([eE][+-]?\d+)?$/.test(text)) return { text, read: null };
  const dotted = text.replace(',', '.');
  return { text: dotted, read: Number(dotted) };
}

// The words of the library's start labels ("parked", "sine 2 −", "x constant +", "warm start").
const START_WORDS = { parked: () => t('start.parked'), constant: () => t('start.constant'), sine: () => t('start.sine'), 'warm start': () => t('start.warm') };
/** A start's label from the library with its words translated (its numbers and signs kept). */
export const startLabel = (label) => String(label).replace(/\b(warm start|parked|constant|sine)\b/g, (word) => START_WORDS[word]());

// The library's reasons an optimiser run stopped (optimize::Termination).
const TERMINATIONS = { cost_change: () => t('termination.cost_change'), gradient: () => t('termination.gradient'), max_iterations: () => t('termination.max_iterations'), line_search: () => t('termination.line_search'), crossing: () => t('termination.crossing') };
/** Why a run stopped, in words ("cost_change" → "cost change"); an unknown reason as the library writes it. */
export const terminationWords = (name) => (Object.hasOwn(TERMINATIONS, name) ? TERMINATIONS[name]() : String(name).replaceAll('_', ' '));

/** "a number in (0, 1]", "a whole number in [1, 64]": the library's range in words, translated. */
export function allowedWords(text) {
  const s = String(text ?? '');
  let m = /^a whole number in (.+)$/.exec(s);
  if (m) return t('lib.allowed.whole', { range: m[1] });
  m = /^a number in (.+)$/.exec(s);
  if (m) return t('lib.allowed.number', { range: m[1] });
  return s;
}

// What the library was given, in words: "the string "abc"" translated around the quoted text.
function gotWords(text) {
  const m = /^the string (".*")$/.exec(text);
  return m ? t('lib.got.string', { text: m[1] }) : text;
}

/**
 * A library error message in the page's language: its known shapes (a field's value out of
 * range, an unknown field, a list of the wrong length) are translated around the field
 * path, the value and the range, which stay as they are; any other shape stays English.
 */
export function libraryMessage(message) {
  const s = String(message ?? '');
  if (current === 'en') return s;
  let m = /^(\S+): unknown field(?: \(did you mean (\S+)\?\))?; allowed fields here: (.+)$/.exec(s);
  if (m) {
    const [, path, suggestion, fields] = m;
    return suggestion ? t('lib.unknown.suggest', { path, suggestion, fields }) : t('lib.unknown', { path, fields });
  }
  m = /^(\S+): got (.+); allowed: (.+)$/.exec(s);
  if (m) return t('lib.invalid', { path: m[1], got: gotWords(m[2]), allowed: allowedWords(m[3]) });
  m = /^(\S+): (.+); allowed: (.+)$/.exec(s);
  if (m) return t('lib.invalid.other', { path: m[1], problem: m[2], allowed: allowedWords(m[3]) });
  m = /^scenario is not valid JSON: (.+)$/.exec(s);
  if (m) return t('lib.json', { detail: m[1] });
  return s;
}
