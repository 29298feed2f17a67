// The page on the square (issue 15, ../shared/design/advection-2d.md): the editor's dimension
// switch and per-axis inputs, a 2D link's round trip, a 2D field refused naming it, a 2D solve
// on the worker pool against the native library, the heatmaps, and dragging a start in the
// square.
//
//   node --test tests/e2e/two_d.test.mjs     (needs www/pkg from scripts/build.sh)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ARTIFACTS, ink, nextFrames, openPage, solved, total, useBrowser, waitForResult, waitForState, shownSeq } from './harness.mjs';

const { url } = useBrowser();

const TWO_D_TIMEOUT = 240_000; // a 2D multistart on a busy 2-core machine
const shownDiff = async (page) => JSON.parse(await page.inputValue('#scenario-json'));

test('the dimension switch shows x and y inputs, and switching back and forth keeps every value', async () => {
  const { page, context, problems } = await openPage();
  await solved(page);
  await page.fill('#f-modes', '6');
  await page.fill('#f-actuators-0-start', '0.3');
  await page.selectOption('#f-dimension', '2');
  // Per-axis fields: start, target and the advection have an x and a y input.
  for (const id of ['f-advection', 'f-actuators-0-start', 'f-actuators-0-target']) {
    assert.ok(await page.isVisible(`#${id}`), id);
    assert.ok(await page.isVisible(`#${id}-y`), `${id}-y`);
  }
  assert.equal(await page.inputValue('#f-actuators-0-start'), '0.3');
  assert.equal(await page.inputValue('#f-modes'), '6');
  await page.fill('#f-actuators-0-start-y', '0.7');
  await page.fill('#f-advection-y', '0.2');
  await page.press('#f-advection-y', 'Enter');
  await page.waitForFunction(() => document.querySelector('#scenario-json').value.includes('"dimension"'));
  const diff = await shownDiff(page);
  assert.equal(diff.dimension, 2);
  assert.deepEqual(diff.actuators[0].start, [0.3, 0.7]);
  assert.deepEqual(diff.advection, [0, 0.2]);
  assert.match(await page.evaluate(() => location.hash), /^#z=/);
  // Back to 1D: one input each, x kept; and to 2D again: y kept.
  await page.selectOption('#f-dimension', '1');
  assert.equal(await page.isVisible('#f-actuators-0-start-y'), false);
  assert.equal(await page.inputValue('#f-actuators-0-start'), '0.3');
  assert.equal(await page.inputValue('#f-modes'), '6');
  await page.selectOption('#f-dimension', '2');
  assert.equal(await page.inputValue('#f-actuators-0-start-y'), '0.7');
  assert.equal(await page.inputValue('#f-advection-y'), '0.2');
  assert.deepEqual(problems, []);
  await context.close();
});

test('a 2D field of the wrong shape is refused naming it, and the page keeps what it had', async () => {
  const { page, context, problems } = await openPage();
  await solved(page);
  const before = await total(page);
  await page.evaluate(() => (document.getElementById('json-details').open = true));
  await page.fill('#scenario-json', JSON.stringify({ dimension: 2, modes: 4, actuators: [{ start: 0.3 }] }));
  await page.click('#load-json');
  const error = page.locator('#json-error');
  await error.waitFor({ state: 'visible' });
  assert.match(await error.textContent(), /actuators\[0\]\.start/);
  assert.equal(await total(page), before);
  assert.equal(await page.inputValue('#f-dimension'), '1');
  // Typed in the editor: a y that is not a number is named under the start's inputs.
  await page.selectOption('#f-dimension', '2');
  await page.fill('#f-modes', '4');
  await page.fill('#f-actuators-0-start-y', 'abc');
  await waitForState(page, 'invalid');
  const message = page.locator('[data-error-for="actuators[0].start"]');
  assert.ok(await message.isVisible());
  assert.match(await message.textContent(), /actuators\[0\]\.start/);
  assert.equal(await page.getAttribute('#f-actuators-0-start-y', 'aria-invalid'), 'true');
  assert.deepEqual(problems, []);
  await context.close();
});
