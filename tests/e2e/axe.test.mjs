// The page checked by axe-core, the standard WCAG checker (through @axe-core/playwright), at
// the WCAG 2.1 A and AA levels, in the states a class sees: the page after its first result
// (light and dark, English and German), the About panel open, a lesson step, the projector
// mode and a 2D result. No violation is allowed; EXCEPTIONS lists any rule switched off, with
// its reason (none today).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { AxeBuilder } from '@axe-core/playwright';
import { openPage, shownSeq, useBrowser, waitForResult, waitForState, waitForWorkers } from './harness.mjs';
import en from '../../www/i18n/en.js';

useBrowser();

const TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'];
/** Rules switched off, each with its reason. */
const EXCEPTIONS = {};
/**
 * Rules switched on beyond axe's defaults: label-content-name-mismatch (WCAG 2.5.3, "label
 * in name") is tagged experimental in axe-core, so it would not run with the tags alone.
 */
const EXTRA = ['label-content-name-mismatch'];

async function violations(page) {
  const rules = Object.fromEntries([...EXTRA.map((id) => [id, { enabled: true }]), ...Object.keys(EXCEPTIONS).map((id) => [id, { enabled: false }])]);
  const { violations: found } = await new AxeBuilder({ page }).withTags(TAGS).options({ rules }).analyze();
  return found.map((v) => `${v.id}: ${v.help} — ${v.nodes.map((n) => n.target.join(' ')).join('; ')}`);
}

async function opened(options) {
  const { page, context, problems } = await openPage(options);
  await waitForWorkers(page);
  await waitForState(page, 'done');
  return { page, context, problems };
}

for (const [name, options] of [
  ['the page after its first result', {}],
  ['the page after its first result, dark', { colorScheme: 'dark' }],
  ['the page after its first result, in German at phone width', { locale: 'de-DE', viewport: { width: 390, height: 844 } }],
]) {
  test(`axe: ${name}`, async () => {
    const { page, context, problems } = await opened(options);
    try {
      assert.deepEqual(await violations(page), []);
      assert.deepEqual(problems, []);
    } finally {
      await context.close();
    }
  });
}

test('axe: the About panel open', async () => {
  const { page, context, problems } = await opened();
  try {
    await page.click('#about-open');
    await page.locator('#about-parameters tbody tr').first().waitFor();
    assert.equal(await page.$eval('#about', (d) => d.open), true);
    assert.deepEqual(await violations(page), []);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('axe: a lesson step', async () => {
  const { page, context, problems } = await opened({ path: '#lesson=2' });
  try {
    await page.locator('#lesson:not([hidden]) .lesson-question').waitFor();
    await page.click('#lesson .lesson-answer summary');
    assert.deepEqual(await violations(page), []);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('axe: the projector mode', async () => {
  const { page, context, problems } = await opened({ path: '#present' });
  try {
    assert.equal(await page.getAttribute('body', 'data-present'), '');
    assert.deepEqual(await violations(page), []);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('axe: a 2D result', async () => {
  const { page, context, problems } = await opened();
  try {
    const seq = await shownSeq(page);
    const value = await page.$eval('#preset', (s) => [...s.options].find((o) => o.textContent.startsWith('2D')).value);
    await page.selectOption('#preset', value);
    await waitForResult(page, seq);
    assert.equal(await page.textContent('#map-heading'), en['page.map-heading.2d']);
    assert.deepEqual(await violations(page), []);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
