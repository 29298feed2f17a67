// The language catalogues (www/i18n/*.js) against the code that uses them, in Node (no
// browser): every key the page uses is in every catalogue, no catalogue has a key that no code
// uses, each translation keeps its English's placeholders and markup, and the scenario
// format's field texts (the library's schema, read from the built module) are translated for
// exactly the schema's fields.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { ROOT } from './harness.mjs';

const WWW = `${ROOT}www/`;
const LANGUAGES = readdirSync(`${WWW}i18n`).filter((f) => f.endsWith('.js')).map((f) => f.slice(0, -3));
const catalogues = Object.fromEntries(await Promise.all(LANGUAGES.map(async (l) => [l, (await import(`${WWW}i18n/${l}.js`)).default])));

// The string literals in the first argument of each t(…) call of a source text (a key, or the
// keys of a ternary: t(n === 1 ? 'a.one' : 'a.other', …)).
function keysOfCalls(source) {
  const keys = new Set();
  const call = /(?<![\w.$])t\(/g;
  for (let m = call.exec(source); m; m = call.exec(source)) {
    let depth = 0;
    let i = m.index + 2;
    let arg = '';
    for (; i < source.length; i++) {
      const c = source[i];
      if (c === "'" || c === '"' || c === '`') {
        const end = source.indexOf(c, i + 1);
        arg += source.slice(i, end + 1);
        i = end;
      } else if (c === '(' || c === '{' || c === '[') depth++;
      else if (c === ')' || c === '}' || c === ']') {
        if (depth === 0) break;
        depth--;
      } else if (c === ',' && depth === 0) break;
      else arg += c;
    }
    // In a ternary only the branches are keys (the condition may compare with a literal).
    const branches = arg.includes('?') ? arg.slice(arg.indexOf('?')) : arg;
    for (const lit of branches.matchAll(/'([^']*)'|"([^"]*)"/g)) keys.add(lit[1] ?? lit[2]);
    if (/`/.test(arg)) throw new Error(`a t() call with a template key cannot be checked: t(${arg}`);
  }
  return keys;
}

const sources = readdirSync(WWW).filter((f) => f.endsWith('.js'));
const used = new Map(); // key -> where
for (const file of sources) for (const key of keysOfCalls(readFileSync(`${WWW}${file}`, 'utf8'))) used.set(key, file);
const html = readFileSync(`${WWW}index.html`, 'utf8');
const htmlKeys = new Set();
for (const m of html.matchAll(/data-i18n(?:-html|-aria-label|-title|-content|-placeholder)?="([^"]+)"/g)) {
  used.set(m[1], 'index.html');
  if (m[0].startsWith('data-i18n-html')) htmlKeys.add(m[1]);
}

// The field texts the schema asks for: field.<path>.meaning and .detail per field.
const pkg = await import(`${WWW}pkg/diffusion_guidance.js`);
pkg.initSync({ module: readFileSync(`${WWW}pkg/diffusion_guidance_bg.wasm`) });
const schema = pkg.scenarioSchema();
const fieldKeys = new Set();
for (const [group, prefix] of [['top', ''], ['actuator', 'actuators.'], ['initial_condition', 'initial_condition.']]) {
  for (const f of schema[group]) {
    if (f.meaning) fieldKeys.add(`field.${prefix}${f.key}.meaning`);
    if (f.detail) fieldKeys.add(`field.${prefix}${f.key}.detail`);
  }
}
const isField = (key) => key.startsWith('field.');

const placeholders = (text) => [...text.matchAll(/\{(\w+)\}/g)].map((m) => m[1]).sort();
const tags = (text) => [...text.matchAll(/<\/?([a-z]+)/g)].map((m) => m[0]).sort();

test('the page has English and at least three more languages', () => {
  assert.ok(LANGUAGES.includes('en'), LANGUAGES.join(', '));
  assert.ok(LANGUAGES.length >= 4, LANGUAGES.join(', '));
});

test('every key the page uses is in every catalogue', () => {
  assert.ok(used.size > 300, `only ${used.size} keys found in the code`);
  for (const lang of LANGUAGES) {
    const missing = [...used].filter(([key]) => !Object.hasOwn(catalogues[lang], key)).map(([key, where]) => `${key} (${where})`);
    assert.deepEqual(missing, [], `missing from ${lang}.js`);
  }
});

test('no catalogue has a key that no code uses', () => {
  for (const lang of LANGUAGES) {
    const unused = Object.keys(catalogues[lang]).filter((key) => (isField(key) ? !fieldKeys.has(key) : !used.has(key)));
    assert.deepEqual(unused, [], `keys in ${lang}.js that no code uses`);
  }
});

test('the field texts are translated for exactly the fields of the library’s schema (English is the library’s own)', () => {
  assert.ok(fieldKeys.size > 20, `${fieldKeys.size} field texts`);
  assert.deepEqual(Object.keys(catalogues.en).filter(isField), [], 'en.js repeats the library’s field texts');
  for (const lang of LANGUAGES.filter((l) => l !== 'en')) {
    const missing = [...fieldKeys].filter((key) => !Object.hasOwn(catalogues[lang], key));
    assert.deepEqual(missing, [], `field texts missing from ${lang}.js`);
  }
});

test('each translation keeps the placeholders of its English text, and the markup of the HTML ones', () => {
  for (const lang of LANGUAGES.filter((l) => l !== 'en')) {
    for (const [key, text] of Object.entries(catalogues[lang])) {
      assert.equal(typeof text, 'string', `${lang}: ${key}`);
      if (isField(key)) continue;
      assert.deepEqual(placeholders(text), placeholders(catalogues.en[key]), `${lang}: the placeholders of ${key}`);
      if (htmlKeys.has(key)) assert.deepEqual(tags(text), tags(catalogues.en[key]), `${lang}: the markup of ${key}`);
    }
  }
});
