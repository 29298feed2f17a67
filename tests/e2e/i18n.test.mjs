// The page's languages in the browser: the browser's language picks the catalogue, the switch
// changes it and remembers it, a link's &lang= names it (a bad one is ignored), a decimal
// comma is read in the languages that write one and the page says how, and the library's
// messages keep their field path and range with the words around them translated.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { openPage, shownSeq, useBrowser, waitForResult, waitForState, waitForWorkers } from './harness.mjs';
import de from '../../www/i18n/de.js';
import en from '../../www/i18n/en.js';
import fr from '../../www/i18n/fr.js';

useBrowser();

// Open and solved in whatever language: the pool's readout and the page's state, not the text.
async function solvedAnyLanguage(page) {
  await waitForWorkers(page);
  await waitForState(page, 'done');
}

const shows = (page) =>
  page.evaluate(() => ({
    lang: document.documentElement.lang,
    heading: document.getElementById('editor-heading').textContent,
    solve: document.getElementById('solve').textContent,
    status: document.getElementById('status').textContent,
    mapLabel: document.getElementById('map').getAttribute('aria-label'),
    switch: document.getElementById('language').value,
    hash: location.hash,
    banner: document.getElementById('banner').hidden ? null : document.getElementById('banner-text').textContent,
  }));

test('the browser’s language picks the catalogue: German text, labels and lang attribute', async () => {
  const { page, context, problems } = await openPage({ locale: 'de-DE' });
  try {
    await solvedAnyLanguage(page);
    const now = await shows(page);
    assert.equal(now.lang, 'de');
    assert.equal(now.heading, de['page.editor-heading']);
    assert.equal(now.solve, de['page.solve']);
    assert.equal(now.mapLabel, de['page.map.aria']);
    assert.equal(now.switch, 'de');
    assert.match(now.status, /^Löser bereit \(v\d+\.\d+\.\d+, \d+ Worker\)$/);
    assert.equal(now.hash, '', 'a language the browser chose is not written into the link');
    // The field labels come from the catalogue by field key, not the library's English.
    assert.equal(await page.textContent('label[for="f-modes"] .meaning'), de['field.modes.meaning']);
    // No text or attribute shows a key instead of its text (t() shows an unknown key as itself).
    const keys = new RegExp(`(?<![\\w-])(${[...new Set(Object.keys(de).map((k) => k.split('.')[0]))].join('|')})\\.[\\w-]+\\.?[\\w-]*`);
    const shown = await page.evaluate(() => [document.body.innerText, ...[...document.querySelectorAll('[aria-label], [title]')].map((n) => `${n.getAttribute('aria-label') ?? ''} ${n.title}`)].join('\n'));
    assert.equal(keys.exec(shown)?.[0] ?? null, null);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('the switch changes the language, the link names it, and the choice is remembered', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solvedAnyLanguage(page);
    assert.equal((await shows(page)).lang, 'en');
    await Promise.all([page.waitForEvent('load'), page.selectOption('#language', 'fr')]);
    await solvedAnyLanguage(page);
    let now = await shows(page);
    assert.equal(now.lang, 'fr');
    assert.equal(now.solve, fr['page.solve']);
    assert.match(now.hash, /(^#|&)lang=fr(&|$)/);
    // A new page of the same browser, with no link: still French.
    const again = await context.newPage();
    await again.goto(page.url().replace(/#.*$/, ''));
    await solvedAnyLanguage(again);
    now = await shows(again);
    assert.equal(now.lang, 'fr');
    assert.match(now.hash, /(^#|&)lang=fr(&|$)/, 'a chosen language is written into the link');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a link’s &lang= names the language; a bad one is ignored and the browser’s is used', async () => {
  const { page, context, problems } = await openPage({ path: '#lang=es' });
  try {
    await solvedAnyLanguage(page);
    assert.equal((await shows(page)).lang, 'es');
    // A link pasted into the open page (only the hash changes) reloads it in its language.
    await Promise.all([page.waitForEvent('load'), page.evaluate(() => (location.hash = 'lang=fr'))]);
    await solvedAnyLanguage(page);
    assert.equal((await shows(page)).lang, 'fr');
    for (const bad of ['lang=xx', 'lang=', 'lang=%3Cscript%3E', 'lang=DE-DE-%00', `lang=${'e'.repeat(5000)}`, 'lang=__proto__', 'lang=constructor', 'lang=toString']) {
      const other = await context.newPage();
      await other.goto(`${page.url().replace(/#.*$/, '')}#present&${bad}`);
      await solvedAnyLanguage(other);
      const now = await shows(other);
      // The context remembers no choice (a link's language is not saved), so the browser's: English.
      assert.equal(now.lang, 'en', bad.slice(0, 40));
      assert.equal(now.solve, en['page.solve']);
      assert.equal(now.banner, null, `${bad.slice(0, 40)}: a bad language is ignored, not reported as an unknown part`);
      assert.equal(await other.getAttribute('body', 'data-present'), '', 'the rest of the link is read');
      await other.close();
    }
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('in German "0,25" is read as 0.25, the page says so, and the solve uses it', async () => {
  const { page, context, problems } = await openPage({ locale: 'de-DE' });
  try {
    await solvedAnyLanguage(page);
    const seq = await shownSeq(page);
    await page.fill('#f-actuators-0-start', '0,25');
    const note = page.locator('#f-actuators-0-start-note');
    await note.waitFor({ state: 'visible' });
    assert.equal(await note.textContent(), de['input.read-as'].replace('{value}', '0.25'));
    assert.match(await page.getAttribute('#f-actuators-0-start', 'aria-describedby'), /f-actuators-0-start-note/);
    await waitForResult(page, seq);
    assert.equal(await page.getAttribute('#cost-total', 'data-starts'), '0.25');
    // A number typed with a point needs no note.
    await page.fill('#f-actuators-0-start', '0.3');
    await note.waitFor({ state: 'hidden' });
    // The sweep's grid too.
    await page.fill('#sweep-step', '0,1');
    assert.equal(await page.textContent('#sweep-step-note'), de['input.read-as'].replace('{value}', '0.1'));
    assert.equal(await page.isVisible('#sweep-step-note'), true);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('in English a comma is not a decimal separator: "0,25" goes to the library, which names the field', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solvedAnyLanguage(page);
    await page.fill('#f-actuators-0-start', '0,25');
    const error = page.locator('#f-actuators-0-start-error');
    await error.waitFor({ state: 'visible' });
    assert.match(await error.textContent(), /^actuators\[0\]\.start: got the string "0,25"; allowed: a number in \[-1, 2\]/);
    assert.equal(await page.isHidden('#f-actuators-0-start-note'), true);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a library message keeps its field path and range, with the words around them translated', async () => {
  const { page, context, problems } = await openPage({ locale: 'de-DE' });
  try {
    await solvedAnyLanguage(page);
    const cases = [
      ['#f-modes', '0', 'modes: erhalten 0; erlaubt: eine ganze Zahl in [1, 64]'],
      ['#f-actuators-0-half_width', '0', 'actuators[0].half_width: erhalten 0; erlaubt: eine Zahl in [0.0001, 0.5]'],
      ['#f-diffusivity', 'abc', 'diffusivity: erhalten die Zeichenkette "abc"; erlaubt: eine Zahl in (0, 1]'],
    ];
    for (const [input, value, message] of cases) {
      const original = await page.inputValue(input);
      await page.fill(input, value);
      const error = page.locator(`${input}-error`);
      await error.waitFor({ state: 'visible' });
      assert.equal(await error.textContent(), message);
      assert.match(await page.textContent('#progress'), new RegExp(`^Nicht gelöst: ${message.replace(/[[\]().*+?^$]/g, '\\$&')}\\.`));
      await page.fill(input, original);
      await error.waitFor({ state: 'hidden' });
      await waitForState(page, 'done');
    }
    // A message of a shape the page does not know stays English, whole.
    const unknown = await page.evaluate(async () => (await import('./i18n.js')).libraryMessage('node 3 is not filled'));
    assert.equal(unknown, 'node 3 is not filled');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
