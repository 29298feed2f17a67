// The page on the square (issue 15, ../shared/design/advection-2d.md): the editor's dimension
// switch and per-axis inputs, a 2D link's round trip, a 2D field refused naming it, a 2D solve
// on the worker pool against the native library, the heatmaps, and dragging a start in the
// square.
//
//   node --test tests/e2e/two_d.test.mjs     (needs www/pkg from scripts/build.sh)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { deflateRawSync } from 'node:zlib';
import { ARTIFACTS, ink, nextFrames, openPage, runCli, shownSeq, solved, total, touchDrag, useBrowser, waitForResult, waitForState } from './harness.mjs';
import { decodeLink, encodeLink, useSchema } from '../../www/scenario.js';

useBrowser();
useSchema(JSON.parse(await runCli(['schema'])));

const TWO_D_TIMEOUT = 240_000; // a 2D multistart on a busy 2-core machine
const shownDiff = async (page) => JSON.parse(await page.inputValue('#scenario-json'));
const zLink = (value) => `#z=${deflateRawSync(Buffer.from(JSON.stringify(value))).toString('base64url')}`;

// A small 2D scenario with a flow (N = 9, the dense path), whose multistart takes about 30 s
// natively on this machine.
const SQUARE = {
  dimension: 2,
  modes: 3,
  intervals: 10,
  advection: [0.4, -0.2],
  actuators: [{ start: [0.3, 0.6], half_width: 0.05 }],
};

// The native CLI's result for a scenario.
async function nativeSolve(scenario) {
  const dir = mkdtempSync(join(tmpdir(), 'dg-2d-'));
  try {
    const out = join(dir, 'result.json');
    await runCli(['solve', '-', '--out', out], JSON.stringify(scenario));
    return JSON.parse(readFileSync(out, 'utf8'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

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
  // The JSON box follows the last valid edit (the switch itself was one, with y at its default).
  await page.waitForFunction(() => {
    const diff = JSON.parse(document.querySelector('#scenario-json').value);
    return diff.dimension === 2 && diff.advection?.[1] === 0.2 && diff.actuators?.[0].start?.[1] === 0.7;
  });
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

test('a 2D link opens the same scenario, and the page writes it back', async () => {
  const hash = await encodeLink(SQUARE, false);
  assert.deepEqual(JSON.parse((await decodeLink(`#${hash}`)).text), { version: 1, ...SQUARE });
  const { page, context, problems } = await openPage({ path: `#${hash}` });
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  assert.equal(await page.inputValue('#f-dimension'), '2');
  assert.deepEqual(
    await Promise.all(['#f-actuators-0-start', '#f-actuators-0-start-y', '#f-advection', '#f-advection-y'].map((id) => page.inputValue(id))),
    ['0.3', '0.6', '0.4', '-0.2'],
  );
  assert.deepEqual(await shownDiff(page), SQUARE);
  // The subtitle names the square and its flow (SQUARE has v = (0.4, −0.2)).
  assert.match(await page.locator('#lede-model').textContent(), /^a 2D diffusion–advection process .* on the unit square/);
  const written = await decodeLink(new URL(page.url()).hash);
  assert.deepEqual(JSON.parse(written.text), { version: 1, ...SQUARE });
  assert.deepEqual(problems, []);
  await context.close();
});

test('a 2D scenario solves on the worker pool to the native library\'s cost, and the square views are drawn', async (t) => {
  const native = await nativeSolve(SQUARE);
  const { page, context, problems } = await openPage({ path: zLink(SQUARE), deviceScaleFactor: 2 });
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  const cost = await total(page);
  const rel = Math.abs(cost - native.cost.total) / native.cost.total;
  t.diagnostic(`page J = ${cost}, native J = ${native.cost.total} (relative ${rel.toExponential(2)}); ${await page.textContent('#progress')}`);
  assert.ok(Number.isFinite(cost) && cost > 0);
  assert.ok(rel <= 1e-6, `page ${cost} against native ${native.cost.total}`);
  assert.equal(await page.getAttribute('#solve-time', 'data-mode'), 'cold-2');
  await nextFrames(page);
  // The heatmaps fill their squares; the controls and ‖Z(t)‖ have ink.
  for (const id of ['map', 'initial']) {
    const drawn = await ink(page, id);
    t.diagnostic(`${id}: ${(100 * drawn.fraction).toFixed(1)} % ink, ${drawn.colours} colours`);
    assert.ok(drawn.fraction > 0.9 && drawn.colours > 50, `${id} heatmap: ${JSON.stringify(drawn)}`);
  }
  for (const id of ['profile', 'norms']) assert.ok((await ink(page, id)).fraction > 0.005, id);
  // The player moves the heatmap: another frame, other pixels.
  const frame = () => page.evaluate(() => document.getElementById('map').toDataURL());
  const first = await frame();
  await page.fill('#time', '7');
  await page.dispatchEvent('#time', 'input');
  await nextFrames(page);
  assert.notEqual(await frame(), first, 'scrubbing redraws the field');
  for (const [w, h] of [
    [1280, 800],
    [390, 844],
  ]) {
    await page.setViewportSize({ width: w, height: h });
    await page.evaluate(() => window.scrollTo(0, 0));
    await nextFrames(page);
    await page.screenshot({ path: `${ARTIFACTS}/two-d-${w}x${h}.png`, fullPage: false });
    assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), `nothing is wider than ${w} px`);
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('dragging a start in the square (mouse and touch) re-solves warm', async () => {
  const { page, context, problems } = await openPage({ path: zLink(SQUARE) });
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  // Where the square view draws the point (x, y) (data-square: left, top, side).
  const at = async (x, y) => {
    await page.locator('#map').scrollIntoViewIfNeeded();
    const box = await page.locator('#map').boundingBox();
    const [left, top, side] = (await page.getAttribute('#map', 'data-square')).split(',').map(Number);
    return { x: box.x + left + x * side, y: box.y + top + (1 - y) * side };
  };
  let before = await shownSeq(page);
  let cost = await total(page);
  const from = await at(0.3, 0.6);
  const to = await at(0.6, 0.4);
  await page.mouse.move(from.x, from.y);
  await page.mouse.down();
  for (let k = 1; k <= 10; k++) await page.mouse.move(from.x + ((to.x - from.x) * k) / 10, from.y + ((to.y - from.y) * k) / 10);
  await page.mouse.up();
  assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start')) - 0.6) <= 0.006);
  assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start-y')) - 0.4) <= 0.006);
  await waitForResult(page, before, TWO_D_TIMEOUT);
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  assert.equal(await page.getAttribute('#solve-time', 'data-mode'), 'warm');
  assert.notEqual(await total(page), cost, 'the result is for the dragged start');
  assert.deepEqual((await shownDiff(page)).actuators[0].start, [0.6, 0.4]);

  // A finger.
  before = await shownSeq(page);
  cost = await total(page);
  const a = await at(0.6, 0.4);
  const b = await at(0.2, 0.2);
  await touchDrag(page, 'map', 9, a, b);
  assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start')) - 0.2) <= 0.006);
  assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start-y')) - 0.2) <= 0.006);
  await waitForResult(page, before, TWO_D_TIMEOUT);
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  assert.equal(await page.getAttribute('#solve-time', 'data-mode'), 'warm');
  assert.notEqual(await total(page), cost, 'the result is for the start moved by touch');
  assert.deepEqual(problems, []);
  await context.close();
});

test('a 2D result exported as JSON imports back to the same scenario and cost, and a 2D preset solves', async (t) => {
  const { page, context, problems } = await openPage({ path: zLink(SQUARE), acceptDownloads: true });
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  const exported = JSON.parse(readFileSync(await download.path(), 'utf8'));
  assert.equal(exported.scenario.dimension, 2);
  assert.deepEqual(exported.scenario.actuators[0].start, SQUARE.actuators[0].start);
  assert.equal(exported.cost.total, await total(page));
  // The native CLI reads the page's file: the same scenario solves to the same cost.
  const dir = mkdtempSync(join(tmpdir(), 'dg-2d-'));
  try {
    const file = join(dir, 'page.json');
    writeFileSync(file, JSON.stringify(exported));
    const out = join(dir, 'native.json');
    await runCli(['solve', file, '--out', out]);
    const native = JSON.parse(readFileSync(out, 'utf8'));
    t.diagnostic(`exported J = ${exported.cost.total}, native solve of the file J = ${native.cost.total}`);
    assert.ok(Math.abs(native.cost.total - exported.cost.total) <= 1e-6 * exported.cost.total);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  // Another scenario first, then the file: the page goes back to the file's scenario and cost.
  let before = await shownSeq(page);
  await page.selectOption('#f-dimension', '1');
  await waitForResult(page, before, TWO_D_TIMEOUT);
  before = await shownSeq(page);
  await page.setInputFiles('#import-file', { name: 'square.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(exported)) });
  await waitForResult(page, before, TWO_D_TIMEOUT);
  assert.equal(await page.inputValue('#f-dimension'), '2');
  assert.deepEqual(await shownDiff(page), SQUARE);
  assert.equal(await total(page), exported.cost.total);

  // The 2D presets are recognised after loading, and each solves.
  const names = await page.locator('#preset option').allTextContents();
  for (const name of names.filter((n) => n.startsWith('2D'))) {
    before = await shownSeq(page);
    const t0 = Date.now();
    await page.selectOption('#preset', { label: name });
    await waitForResult(page, before, TWO_D_TIMEOUT);
    await waitForState(page, 'done', TWO_D_TIMEOUT);
    t.diagnostic(`${name}: J = ${await total(page)} in ${((Date.now() - t0) / 1000).toFixed(1)} s`);
    assert.equal(await page.inputValue('#f-dimension'), '2');
    assert.equal(await page.locator('#preset option:checked').textContent(), name);
  }
  assert.deepEqual(problems, []);
  await context.close();
});

test('Figure 1 on the square: V(AP) over a grid of 2D starts in the worker pool, drawn as a heatmap', async (t) => {
  // The reference for one row, V(AP) at the start (0.7, 0.7), solved natively meanwhile.
  const corner = nativeSolve({ ...SQUARE, actuators: [{ ...SQUARE.actuators[0], start: [0.7, 0.7] }] });
  const { page, context, problems } = await openPage({ path: zLink(SQUARE), acceptDownloads: true });
  await waitForState(page, 'done', TWO_D_TIMEOUT);
  await page.fill('#sweep-from', '0.3');
  await page.fill('#sweep-to', '0.7');
  await page.fill('#sweep-step', '0.4');
  await page.fill('#sweep-aic2', '1');
  const t0 = Date.now();
  await page.click('#sweep-run');
  await page.waitForFunction(() => document.getElementById('sweep-progress').dataset.state === 'running');
  await page.waitForFunction(() => ['done', 'error'].includes(document.getElementById('sweep-progress').dataset.state), null, { timeout: 2 * TWO_D_TIMEOUT });
  t.diagnostic(`${await page.textContent('#sweep-progress')} (${((Date.now() - t0) / 1000).toFixed(0)} s)`);
  assert.equal(await page.getAttribute('#sweep-progress', 'data-state'), 'done');
  assert.equal(await page.getAttribute('#sweep-progress', 'data-total'), '4');
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-csv')]);
  const lines = readFileSync(await download.path(), 'utf8').trim().split('\n');
  assert.equal(lines[0], 'xi0,yi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds');
  const rows = lines.slice(1).map((l) => l.split(',').map(Number));
  assert.deepEqual(
    rows.map((r) => [r[0], r[1]]),
    [
      [0.3, 0.3],
      [0.7, 0.3],
      [0.3, 0.7],
      [0.7, 0.7],
    ],
  );
  // (V(P1) ≤ V(AP) holds by construction in each row: P1 is also started at AP's optimum.)
  // Each row's V(AP) is the multistart at that start: the native solve there (1e-6, as the
  // page's solve against the native one above).
  const ref = (await corner).cost.total;
  const rel = Math.abs(rows[3][3] - ref) / ref;
  t.diagnostic(`row (0.7, 0.7): V(AP) ${rows[3][3]}, native solve ${ref} (${rel.toExponential(2)})`);
  assert.ok(rel <= 1e-6, `row (0.7, 0.7): V(AP) ${rows[3][3]} vs native ${ref}`);
  // The flow breaks the mirrors, so the corners' costs differ (a sweep that ignored the start
  // would not).
  assert.ok(Math.abs(rows[0][3] - rows[3][3]) > 1e-3 * ref, `${rows[0][3]} vs ${rows[3][3]}`);
  await page.locator('#sweep-costs').screenshot({ path: `${ARTIFACTS}/two-d-sweep.png` });
  const drawn = await ink(page, 'sweep-costs');
  assert.ok(drawn.fraction > 0.9, `the heatmap fills its square: ${JSON.stringify(drawn)}`);
  assert.deepEqual(problems, []);
  await context.close();
});
