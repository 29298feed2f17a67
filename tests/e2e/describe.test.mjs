// The charts in words (www/describe.js): each chart canvas has a description, computed from
// the shown result, that the test recomputes from the result itself (the exported JSON); a new
// result is announced once, politely, and a drag's re-solves are not; the descriptions are in
// the page's language.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { openPage, shownSeq, useBrowser, waitForResult, waitForState, waitForWorkers } from './harness.mjs';
import de from '../../www/i18n/de.js';

useBrowser();

const CHARTS = ['map', 'cost-plot', 'profile', 'norms', 'initial', 'known-plot', 'paint', 'paint-square', 'paint-projected', 'paint-plot', 'stationary-plot', 'sweep-costs', 'sweep-gap'];

async function opened(options = {}) {
  const { page, context, problems } = await openPage({ acceptDownloads: true, ...options });
  await waitForWorkers(page);
  await waitForState(page, 'done');
  return { page, context, problems };
}

/** The shown result, as the page exports it (the JSON button). */
async function exported(page) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  return JSON.parse(readFileSync(await download.path(), 'utf8'));
}

/** A canvas's description: the text of the element its aria-describedby names last. */
const description = (page, id) =>
  page.$eval(`#${id}`, (canvas) => {
    const refs = (canvas.getAttribute('aria-describedby') ?? '').split(/\s+/).filter(Boolean);
    return document.getElementById(refs.at(-1))?.textContent ?? null;
  });

const two = (x) => x.toFixed(2);

// The paper's example has two mirror-image optima of equal cost, one going up first and one
// down first (which one a build shows is the tie rule's and rounding's): the turning point of
// the path is its highest point on the first, its lowest on the second.
const turning = (xs) => xs.indexOf(xs[1] > xs[0] ? Math.max(...xs) : Math.min(...xs));

test('every chart canvas has a description, and the map’s is the result’s own numbers', async () => {
  const { page, context, problems } = await opened();
  try {
    for (const id of CHARTS) {
      const text = await description(page, id);
      assert.ok(text && text.length > 10, `#${id} has a description: ${text}`);
    }
    const r = await exported(page);
    const xs = r.trajectory.map((row) => row[0]);
    const K = xs.length - 1;
    const up = xs[1] > xs[0];
    const peak = turning(xs);
    const expected = `Actuator 1 leaves ${two(xs[0])}, reaches ${two(xs[peak])} at t = ${two((r.scenario.horizon * peak) / K)} and settles at ${two(xs[K])}.`;
    assert.equal(
      expected,
      up ? 'Actuator 1 leaves 0.50, reaches 0.75 at t = 0.12 and settles at 0.14.' : 'Actuator 1 leaves 0.50, reaches 0.25 at t = 0.12 and settles at 0.86.',
      'the issue’s example (or its mirror image), recomputed',
    );
    const c2 = r.worst_case_ic.map((c) => c * c);
    const mode = c2.indexOf(Math.max(...c2)) + 1;
    const share = `${Math.round((100 * c2[mode - 1]) / c2.reduce((s, v) => s + v, 0))} %`;
    const worst = `The worst-case initial condition is mostly mode ${mode} (${share} of its squared norm).`;
    assert.equal(await description(page, 'map'), `${expected} ${worst}`);
    assert.equal(await description(page, 'initial'), worst);
    assert.match(await description(page, 'norms'), new RegExp(`^‖Z\\(t\\)‖ goes from 1\\.00 at t = 0 to \\d\\.\\d\\d at t = ${two(r.scenario.horizon).replace('.', '\\.')}\\. `));
    assert.equal(await page.textContent('#announce'), `New result: J = ${r.cost.total.toPrecision(6)}. ${expected}`);
    assert.equal(await page.getAttribute('#announce', 'aria-live'), 'polite');
    assert.equal(await page.$$eval('[aria-live]', (nodes) => nodes.filter((n) => n.textContent.includes('New result')).length), 1, 'one region tells results');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a drag’s re-solves are not announced; its final result is, once', async () => {
  const { page, context, problems } = await opened();
  try {
    // Every text the live region is given, from now on.
    await page.evaluate(() => {
      window.told = [];
      const live = document.getElementById('announce');
      new MutationObserver(() => window.told.push(live.textContent)).observe(live, { childList: true, characterData: true, subtree: true });
    });
    await page.locator('#map').scrollIntoViewIfNeeded();
    const box = await page.locator('#map').boundingBox();
    const [hx, hy, h] = (await page.getAttribute('#map', 'data-handles')).split(',').map(Number);
    const at = (xi) => ({ x: box.x + hx, y: box.y + hy + (1 - xi) * h });
    const first = await shownSeq(page);
    let seq = first;
    await page.mouse.move(at(0.5).x, at(0.5).y);
    await page.mouse.down();
    // Three moves, each held until its re-solve is shown: results during the drag.
    for (const xi of [0.45, 0.4, 0.35]) {
      await page.mouse.move(at(xi).x, at(xi).y, { steps: 3 });
      await page.waitForFunction((after) => Number(document.getElementById('cost-total').dataset.seq) > after, seq);
      seq = await shownSeq(page);
    }
    assert.ok(seq >= first + 3, 'results were shown during the drag');
    assert.deepEqual(await page.evaluate(() => window.told), [], 'nothing is announced while dragging');
    // Let go a little further on: the drag's last edit, whose result is told.
    await page.mouse.move(at(0.3).x, at(0.3).y);
    await page.mouse.up();
    await waitForResult(page, seq);
    await page.waitForFunction(() => document.getElementById('announce').dataset.seq === document.getElementById('cost-total').dataset.seq);
    const told = await page.evaluate(() => window.told);
    assert.equal(told.length, 1, `one announcement for the drag: ${JSON.stringify(told)}`);
    const r = await exported(page);
    assert.ok(told[0].startsWith(`New result: J = ${r.cost.total.toPrecision(6)}. Actuator 1 leaves ${two(r.trajectory[0][0])}`), told[0]);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('on the square the map says where each path goes', async () => {
  const { page, context, problems } = await opened();
  try {
    const seq = await shownSeq(page);
    const value = await page.$eval('#preset', (s) => [...s.options].find((o) => o.textContent.startsWith('2D: one actuator')).value);
    await page.selectOption('#preset', value);
    await waitForResult(page, seq);
    const r = await exported(page);
    const [x0, y0] = r.trajectory[0];
    const [x1, y1] = r.trajectory.at(-1);
    // Which way: towards the centre when it ends 0.05 nearer the middle of the square, else the
    // compass direction of its move (y up) in eighths of a turn.
    const fromCentre = (x, y) => Math.hypot(x - 0.5, y - 0.5);
    const compass = ['to the right', 'up and to the right', 'upwards', 'up and to the left', 'to the left', 'down and to the left', 'downwards', 'down and to the right'];
    const angle = (Math.atan2(y1 - y0, x1 - x0) * 180) / Math.PI;
    const towards = fromCentre(x1, y1) <= fromCentre(x0, y0) - 0.05 ? 'towards the centre' : compass[(Math.round(angle / 45) + 8) % 8];
    assert.ok(Math.hypot(x1 - x0, y1 - y0) > 0.05, 'the actuator moves');
    const expected = `Actuator 1 goes from (${two(x0)}, ${two(y0)}) ${towards}, ending at (${two(x1)}, ${two(y1)}).`;
    assert.equal((await description(page, 'map')).split(' The worst-case')[0], expected);
    assert.match(await description(page, 'profile'), /^At t = 0\.00: actuator 1 at \(0\.30, 0\.30\) with control u = -?\d+\.\d\d\.$/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('the descriptions are in the page’s language', async () => {
  const { page, context, problems } = await opened({ locale: 'de-DE' });
  try {
    const r = await exported(page);
    const xs = r.trajectory.map((row) => row[0]);
    const peak = turning(xs);
    const words = { n: 1, start: two(xs[0]), far: two(xs[peak]), at: two((r.scenario.horizon * peak) / (xs.length - 1)), end: two(xs.at(-1)) };
    const expected = de['describe.path.1d'].replace(/\{(\w+)\}/g, (_, k) => words[k]);
    assert.ok((await description(page, 'map')).startsWith(expected), await description(page, 'map'));
    assert.ok((await page.textContent('#announce')).startsWith('Neues Ergebnis: J = '));
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
