// The explorer in headless Chromium: it solves the paper's example to the native library's
// cost, reports progress and cancels, draws every view, re-solves on an edit (warm) or a
// changed shape (cold), shows a validation message next to its field, follows a drag, and
// survives a worker that dies. Every test fails on a console error, an uncaught exception,
// a failed request or an HTTP error.
//
//   node --test tests/e2e/        (needs www/pkg from scripts/build.sh; the first test runs
//                                  the native CLI through cargo for the reference cost)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { ARTIFACTS, SOLVE_TIMEOUT, ink, nextFrames, openPage, runCli, shownSeq, solved, state, total, touchDrag, useBrowser, waitForResult, waitForState, waitForWorkers } from './harness.mjs';

const { url } = useBrowser();

// The native CLI's result for `{}` (the paper's example).
async function nativeResult() {
  const dir = mkdtempSync(join(tmpdir(), 'dg-native-'));
  const out = join(dir, 'result.json');
  try {
    await runCli(['solve', '-', '--out', out], '{}');
    return JSON.parse(readFileSync(out, 'utf8'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

// Significant digits of a decimal or exponent string: "0.5871611270" has 10.
const significantDigits = (text) =>
  text
    .replace(/e.*$/i, '')
    .replace(/[-+.]/g, '')
    .replace(/^0+/, '').length;

test('the default page solves the paper example to the native cost within 1e-9 relative', async (t) => {
  const native = await nativeResult();
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const wasm = await total(page);
    const rel = Math.abs(wasm - native.cost.total) / Math.abs(native.cost.total);
    t.diagnostic(`wasm ${wasm} (start ${await page.textContent('#best-start')}), native ${native.cost.total} (start ${native.start}), relative difference ${rel.toExponential(2)}`);
    assert.ok(rel <= 1e-9, `wasm ${wasm} vs native ${native.cost.total}: relative difference ${rel}`);

    const text = await page.textContent('#cost-total');
    assert.equal(significantDigits(text), 10, `#cost-total ${text} has ten significant digits`);
    // The error bars (they follow the result) are the CLI's error_estimate of the same optimum.
    const bars = await page.textContent('#cost-error');
    const [, modes, time] = bars.match(/^modes ±([\d.e+-]+), time ±([\d.e+-]+)$/) ?? [];
    const want = native.error_estimate;
    t.diagnostic(`error bars "${bars}"; the CLI's modes ${want.modes}, time ${want.time}`);
    assert.ok(Math.abs(Number(modes) - want.modes) <= 0.05 * want.modes, `modes ${bars} vs ${want.modes}`);
    assert.ok(Math.abs(Number(time) - want.time) <= 0.05 * want.time, `time ${bars} vs ${want.time}`);
    assert.equal(await page.getAttribute('#cost-error', 'data-seq'), String(await shownSeq(page)));
    const pde = Number(await page.getAttribute('#cost-pde', 'data-value'));
    const mobility = Number(await page.getAttribute('#cost-mobility', 'data-value'));
    assert.ok(Math.abs(pde + mobility - wasm) <= 1e-12 * wasm, `pde ${pde} + mobility ${mobility} != total ${wasm}`);
    assert.match(await page.textContent('#progress'), /^Done in .*9 starts on \d workers?/);
    assert.equal(await page.locator('#runs tbody tr').count(), 9);
    // ξ0 = 0.5 is its own mirror image: each "−" start is the image of its "+" twin, not run.
    const rows = await page.$$eval('#runs tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
    for (const [start, cost, iterations] of rows.filter(([start]) => start.endsWith('−'))) {
      const twin = rows.find(([s]) => s === start.replace('−', '+'));
      assert.equal(iterations, '0 *', start);
      assert.equal(cost, twin[1], `${start} has ${twin[0]}'s cost`);
    }
    assert.match(await page.textContent('#runs-note'), /^\* 4 of the 9 starts are images of earlier ones .*constant − of constant \+/);

    await nextFrames(page);
    await page.screenshot({ path: `${ARTIFACTS}/page-1280x800.png`, fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    await nextFrames(page);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `the page is ${overflow} px wider than a 390 px screen`);
    for (const id of ['cost-plot', 'map', 'profile', 'norms', 'initial']) {
      const c = await ink(page, id);
      assert.ok(c.cssWidth <= 390 && c.fraction > 0.002, `#${id} at 390 px: ${JSON.stringify(c)}`);
    }
    await page.screenshot({ path: `${ARTIFACTS}/page-390x844.png`, fullPage: true });
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

// Where an element is on the first screen: its box in CSS px from the top of the page.
const box = (page, selector) => page.locator(selector).evaluate((el) => {
  const r = el.getBoundingClientRect();
  return { top: r.top + scrollY, bottom: r.bottom + scrollY, height: r.height, visible: r.height > 0 && getComputedStyle(el).display !== 'none' };
});

test('the picture first: the field map with the trajectories and the total cost fill the first screen; on a phone the editor is one tap away', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    await nextFrames(page);
    for (const id of ['#map', '#cost-total']) {
      const b = await box(page, id);
      assert.ok(b.visible && b.bottom <= 800, `${id} at 1280×800: ${JSON.stringify(b)}`);
    }
    assert.ok((await box(page, '#f-modes')).visible, 'the editor is beside the views');
    await page.screenshot({ path: `${ARTIFACTS}/first-screen-1280x800.png` });

    await page.setViewportSize({ width: 390, height: 844 });
    await nextFrames(page);
    const map = await box(page, '#map');
    const cost = await box(page, '#cost-total');
    assert.ok(map.visible && map.top < 844 && map.top + map.height / 2 <= 844, `#map at 390×844: ${JSON.stringify(map)}`);
    assert.ok(cost.visible && cost.bottom <= 844, `#cost-total at 390×844: ${JSON.stringify(cost)}`);
    assert.equal((await box(page, '#f-modes')).visible, false, 'the editor is folded away');
    const toggle = await box(page, '#editor-toggle');
    assert.ok(toggle.visible && toggle.bottom <= 844, `the editor's button: ${JSON.stringify(toggle)}`);
    await page.screenshot({ path: `${ARTIFACTS}/first-screen-390x844.png` });
    await page.click('#editor-toggle');
    assert.equal(await page.getAttribute('#editor-toggle', 'aria-expanded'), 'true');
    assert.ok((await box(page, '#f-modes')).visible, 'one tap shows the editor');
    await page.screenshot({ path: `${ARTIFACTS}/editor-open-390x844.png` });
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

// A multistart that lasts minutes on any machine (N = 64, K = 200: about 0.25 s a cost and
// gradient natively, 9 starts of about 100 iterations), so the tests that act in the middle of
// one cannot lose a race with a fast solve. Loaded from the JSON box: one cold multistart.
async function loadJson(page, scenario) {
  await page.evaluate(() => (document.getElementById('json-details').open = true));
  await page.fill('#scenario-json', JSON.stringify(scenario));
  await page.click('#load-json');
}
const startLongMultistart = (page) => loadJson(page, LONG);
const LONG = { modes: 64, intervals: 200 };

test('a cold solve reports progress, and Cancel stops it keeping the previous result', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const shown = await page.textContent('#cost-total');
    const drawsBefore = (await ink(page, 'cost-plot')).draws;
    await startLongMultistart(page);
    // Progress from every worker (the number of starts is known once each has reported) shown
    // on the progress line (redrawn at most every 100 ms), or the end of the solve; read in
    // one go.
    const running = await (
      await page.waitForFunction(
        (drawsBefore) => {
          const p = document.getElementById('progress');
          const pending = document.body.hasAttribute('data-pending'); // the JSON being validated
          const solving = document.body.dataset.state === 'solving';
          const drawn = Number(document.getElementById('cost-plot').dataset.draws ?? 0) > drawsBefore;
          const counted = /^Multistart · \d+\/\d+ starts done/.test(p.textContent); // the line shows the number of starts
          const ready = p.dataset.starts !== undefined && Number(p.dataset.count) >= 3 && counted && drawn;
          return !pending && (!solving || ready) && { state: document.body.dataset.state, text: p.textContent, starts: p.dataset.starts, cancel: !document.getElementById('cancel').disabled };
        },
        drawsBefore,
        { timeout: SOLVE_TIMEOUT },
      )
    ).jsonValue();
    assert.equal(running.state, 'solving', `the solve finished before it could be cancelled: ${running.text}`);
    assert.equal(running.starts, '9');
    assert.match(running.text, /^Multistart · \d\/9 starts done.* · running .*iteration \d+, cost /);
    assert.equal(running.cancel, true, 'Cancel is enabled while solving');
    assert.ok((await ink(page, 'cost-plot')).draws > drawsBefore, 'the cost plot grows while solving');
    assert.equal(await page.textContent('#cost-total'), shown, 'the previous result stays on screen');

    // The progress count at the moment of the click, read in the same task as the click.
    const count = await page.evaluate(() => {
      document.getElementById('cancel').click();
      return document.getElementById('progress').dataset.count;
    });
    // Cancelled once every worker has acknowledged the cancel: nothing can arrive after that.
    const cancelled = await waitForState(page, 'cancelled');
    assert.match(cancelled.progress, /^Cancelled after \d of 9 starts/);
    assert.equal(await page.locator('#progress').getAttribute('data-count'), count, 'progress after the cancel');
    assert.equal(await page.textContent('#cost-total'), shown, 'no result replaced the cancelled solve');
    assert.equal(await page.isEnabled('#cancel'), false);
    assert.equal(await page.isEnabled('#solve'), true);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('every view is drawn on a backing store of devicePixelRatio times its size, and the player moves the profile', async (t) => {
  const { page, context, problems } = await openPage({ deviceScaleFactor: 2 });
  try {
    await solved(page);
    await nextFrames(page);
    // About half of what the paper example draws; an empty frame draws nothing here.
    const minimum = { 'cost-plot': 0.01, map: 0.95, profile: 0.01, norms: 0.006, initial: 0.005 };
    for (const [id, least] of Object.entries(minimum)) {
      const c = await ink(page, id);
      t.diagnostic(`#${id}: ${(c.fraction * 100).toFixed(2)} % of the plot drawn, ${c.colours} colours, ${c.width}×${c.height} device px`);
      assert.equal(c.dpr, 2);
      assert.equal(c.width, Math.round(c.cssWidth * 2), `#${id} backing width: ${JSON.stringify(c)}`);
      assert.equal(c.height, Math.round(c.cssHeight * 2), `#${id} backing height: ${JSON.stringify(c)}`);
      assert.ok(c.fraction >= least, `#${id}: ${(c.fraction * 100).toFixed(2)} % of the plot is drawn, want ${least * 100} %`);
    }
    assert.ok((await ink(page, 'map')).colours > 200, 'the map is a colour field, not a flat fill');

    const before = await page.evaluate(() => document.getElementById('profile').toDataURL());
    await page.locator('#time').fill('50');
    await page.waitForFunction(() => document.getElementById('time-value').textContent === 't = 0.500');
    await nextFrames(page);
    const afterScrub = await page.evaluate(() => document.getElementById('profile').toDataURL());
    assert.notEqual(afterScrub, before, 'scrubbing to t = 0.5 redraws the profile');

    await page.click('#play');
    await page.waitForFunction(() => Number(document.getElementById('time').value) > 55, null, { timeout: 30_000 });
    await page.click('#play'); // pause
    const paused = await page.evaluate(() => [document.getElementById('time').value, document.getElementById('play').dataset.frames]);
    assert.ok(Number(paused[1]) > 0, 'the player counts the frames it plays');
    // A running player advances on every animation frame: two frames later it would have.
    await nextFrames(page);
    const later = await page.evaluate(() => [document.getElementById('time').value, document.getElementById('play').dataset.frames]);
    assert.deepEqual(later, paused, 'Pause stops the player');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('editing a field re-solves from the previous optimum, and the link restores the edit', async () => {
  const { page, context, problems } = await openPage();
  let link;
  try {
    await solved(page);
    let seq = await shownSeq(page);
    await page.fill('#f-actuators-0-start', '0.51');
    await waitForResult(page, seq);
    assert.equal(await page.getAttribute('#solve-time', 'data-mode'), 'warm');
    assert.deepEqual(await page.locator('#runs tbody td:first-child').allTextContents(), ['warm start']);
    assert.equal(await page.getAttribute('#cost-total', 'data-starts'), '0.51', 'the result is for the edited start');
    assert.match(await page.textContent('#progress'), /^Done in .*warm start from the previous optimum/);
    link = page.url();
    assert.match(link, /#z=[\w-]+$/, 'the edit is in the URL');

    // A new K changes the guidance's shape: a cold multistart.
    seq = await shownSeq(page);
    await page.fill('#f-intervals', '50');
    await waitForResult(page, seq);
    // The result is for K = 50: the native multistart of that scenario gives its cost (1e-8:
    // the nine starts' ends agree to 2e-10, which ranks first may differ between the builds).
    const dir = mkdtempSync(join(tmpdir(), 'dg-page-'));
    const out = join(dir, 'k50.json');
    await runCli(['solve', '-', '--out', out], JSON.stringify({ intervals: 50, actuators: [{ start: 0.51 }] }));
    const k50 = JSON.parse(readFileSync(out, 'utf8')).cost.total;
    rmSync(dir, { recursive: true, force: true });
    assert.ok(Math.abs((await total(page)) - k50) <= 1e-8 * k50, `K = 50: page ${await total(page)} vs native ${k50}`);
    assert.match(await page.getAttribute('#solve-time', 'data-mode'), /^cold-\d$/);
    assert.equal(await page.locator('#runs tbody tr').count(), 9);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }

  const second = await openPage({ path: link.slice(url().length) });
  try {
    await solved(second.page);
    assert.equal(await second.page.inputValue('#f-actuators-0-start'), '0.51');
    assert.equal(await second.page.inputValue('#f-intervals'), '100');
    assert.deepEqual(second.problems, []);
  } finally {
    await second.context.close();
  }
});

test('an invalid value shows its message next to the field and keeps the previous result', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const shown = await page.textContent('#cost-total');
    const cases = [
      ['#f-actuators-0-half_width', '0', 'actuators[0].half_width: got 0; allowed: a number in [0.0001, 0.5]'],
      ['#f-diffusivity', 'abc', 'diffusivity: got the string "abc"; allowed: a number in (0, 1]'],
      ['#f-modes', '0', 'modes: got 0; allowed: a whole number in [1, 64]'],
    ];
    for (const [input, value, message] of cases) {
      const original = await page.inputValue(input);
      await page.fill(input, value);
      const error = page.locator(`${input}-error`);
      await error.waitFor({ state: 'visible', timeout: 30_000 });
      assert.equal(await error.textContent(), message);
      assert.equal(await state(page), 'invalid');
      assert.equal(await page.getAttribute(input, 'aria-invalid'), 'true');
      // Next to the field: the message is the input's next sibling, just below it.
      assert.equal(await page.$eval(input, (el) => el.nextElementSibling.id), `${input.slice(1)}-error`);
      const [a, b] = [await page.locator(input).boundingBox(), await error.boundingBox()];
      assert.ok(b.y >= a.y + a.height - 1 && b.y - (a.y + a.height) < 12, `message ${JSON.stringify(b)} below input ${JSON.stringify(a)}`);
      assert.equal(await page.textContent('#cost-total'), shown, 'the last good result stays');
      assert.match(await page.textContent('#progress'), /^Not solved: /);

      const seq = await shownSeq(page);
      await page.fill(input, original);
      await error.waitFor({ state: 'hidden', timeout: 30_000 });
      await waitForState(page, 'done');
      assert.equal(await shownSeq(page), seq, 'back to the solved scenario, nothing to re-solve');
      assert.equal(await page.textContent('#cost-total'), shown);
    }
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('adding an actuator re-solves with a cold multistart, and removing it brings the form back', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const before = await total(page);
    let seq = await shownSeq(page);
    await page.click('#add-actuator');
    assert.equal(await page.locator('#actuator-list fieldset').count(), 2);
    assert.equal(await page.inputValue('#f-actuators-1-start'), '0.25');
    await waitForResult(page, seq);
    assert.match(await page.getAttribute('#solve-time', 'data-mode'), /^cold-\d$/);
    const two = await total(page);
    assert.ok(two < before, `two actuators (${two}) do better than one (${before})`);
    const map = await ink(page, 'map');
    assert.ok(map.fraction > 0.95, JSON.stringify(map));

    seq = await shownSeq(page);
    await page.click('[aria-label="Remove actuator 2"]');
    assert.equal(await page.locator('#actuator-list fieldset').count(), 1);
    assert.equal(await page.isDisabled('[aria-label="Remove actuator 1"]'), true, 'the last actuator cannot be removed');
    await waitForResult(page, seq);
    assert.match(await page.getAttribute('#solve-time', 'data-mode'), /^cold-\d$/);
    assert.ok(Math.abs((await total(page)) - before) <= 1e-9 * before, `one actuator again: ${await total(page)} vs ${before}`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('dragging a start on the map (mouse or touch) and the arrow keys move it and re-solve', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    // Where a view draws the dot of position xi at t = 0 (data-handles: x, y of ξ = 1, height).
    const at = async (id, xi) => {
      await page.locator(`#${id}`).scrollIntoViewIfNeeded();
      const box = await page.locator(`#${id}`).boundingBox();
      const [x, y, h] = (await page.getAttribute(`#${id}`, 'data-handles')).split(',').map(Number);
      return { x: box.x + x, y: box.y + y + (1 - xi) * h };
    };
    let before = await shownSeq(page);
    const from = await at('map', 0.5);
    const to = await at('map', 0.3);
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    for (let k = 1; k <= 10; k++) await page.mouse.move(from.x, from.y + ((to.y - from.y) * k) / 10);
    await page.mouse.up();
    assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start')) - 0.3) <= 0.006);
    await waitForResult(page, before);
    assert.equal(await page.getAttribute('#solve-time', 'data-mode'), 'warm');
    assert.equal(Number(await page.getAttribute('#cost-total', 'data-starts')), Number(await page.inputValue('#f-actuators-0-start')), 'the result is for the dragged start');

    // A finger on the other view that shows the starts.
    before = await shownSeq(page);
    const start = await at('norms', Number(await page.inputValue('#f-actuators-0-start')));
    const end = await at('norms', 0.7);
    await touchDrag(page, 'norms', 7, start, end);
    assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start')) - 0.7) <= 0.006);
    await waitForResult(page, before);
    assert.equal(Number(await page.getAttribute('#cost-total', 'data-starts')), Number(await page.inputValue('#f-actuators-0-start')), 'the result is for the start moved by touch');

    // A touch the browser cancels half-way ends the drag where it had got to: that edit is
    // final, so its result (with error bars) and the JSON box follow it.
    before = await shownSeq(page);
    const half = await at('norms', 0.6);
    await touchDrag(page, 'norms', 8, end, half, 'pointercancel');
    const cancelledAt = Number(await page.inputValue('#f-actuators-0-start'));
    assert.ok(Math.abs(cancelledAt - 0.6) <= 0.006, `start ${cancelledAt}`);
    await waitForResult(page, before);
    assert.ok(Math.abs(Number(await page.getAttribute('#cost-total', 'data-starts')) - cancelledAt) < 1e-9, 'the result is for where the drag stopped');
    assert.equal(JSON.parse(await page.inputValue('#scenario-json')).actuators[0].start, cancelledAt);

    before = await shownSeq(page);
    const xi = Number(await page.inputValue('#f-actuators-0-start'));
    await page.focus('#map');
    await page.keyboard.press('ArrowUp');
    assert.equal(Number(await page.inputValue('#f-actuators-0-start')), Number((xi + 0.01).toFixed(3)));
    await waitForResult(page, before);
    assert.equal(Number(await page.getAttribute('#cost-total', 'data-starts')), Number((xi + 0.01).toFixed(3)), 'the result is for the start moved by the key');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('while a start is dragged, each result is shown before the pointer is let go, and the next re-solve starts from it', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    await page.locator('#map').scrollIntoViewIfNeeded();
    const at = async (xi) => {
      const box = await page.locator('#map').boundingBox();
      const [x, y, h] = (await page.getAttribute('#map', 'data-handles')).split(',').map(Number);
      return { x: box.x + x, y: box.y + y + (1 - xi) * h };
    };
    // The result shown is for the scenario whose starts are `xi` (the field rounds to 3 places).
    const shownFor = (xi, after) =>
      page.waitForFunction(
        ([xi, after]) => {
          const el = document.getElementById('cost-total');
          return Number(el.dataset.seq ?? 0) > after && Math.abs(Number(el.dataset.starts) - xi) <= 0.006;
        },
        [xi, after],
        { timeout: SOLVE_TIMEOUT },
      );
    const from = await at(0.5);
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    let seq = await shownSeq(page);
    for (const [k, xi] of [0.45, 0.4, 0.35].entries()) {
      const p = await at(xi);
      await page.mouse.move(p.x, p.y);
      // The button is still down: the result for this position arrives during the drag.
      await shownFor(xi, seq);
      // The start's field follows the drag as well (rewritten at most every 100 ms meanwhile).
      await page.waitForFunction((xi) => Math.abs(Number(document.getElementById('f-actuators-0-start').value) - xi) <= 0.006, xi, { timeout: SOLVE_TIMEOUT });
      assert.equal(await page.getAttribute('#solve-time', 'data-mode'), 'warm');
      // From the second on, the worker re-solves from its own last optimum: it follows it
      // (the first may follow the cold multistart's other worker, whose curvature it lacks).
      if (k > 0) assert.equal(await page.getAttribute('#solve-time', 'data-followed'), 'true', `ξ0 = ${xi}`);
      // The closed loop shown (simulated on the other worker while the next re-solve may run)
      // is this result's: its z₀ᵀ S_N(0) z₀ is the result's PDE cost.
      const [pde, predicted] = await page.evaluate(() => [Number(document.getElementById('cost-pde').dataset.value), Number(document.getElementById('closed-loop').dataset.predicted)]);
      assert.ok(Math.abs(predicted - pde) <= 1e-9 * pde, `ξ0 = ${xi}: closed loop for z₀ᵀSz₀ = ${predicted}, result's PDE cost ${pde}`);
      seq = await shownSeq(page);
    }
    // A pointer held still gets the error bars of the result it holds (once no newer re-solve
    // has come for a moment).
    await page.waitForFunction(() => document.getElementById('cost-error').dataset.seq === document.getElementById('cost-total').dataset.seq, null, { timeout: SOLVE_TIMEOUT });
    await page.mouse.up();
    await page.waitForFunction(() => document.body.dataset.state === 'done' && !document.body.hasAttribute('data-pending'), null, { timeout: SOLVE_TIMEOUT });
    assert.ok(Math.abs(Number(await page.inputValue('#f-actuators-0-start')) - 0.35) <= 0.006);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a worker that traps or dies is restarted, and the scenario and the last result stay', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const shown = await page.textContent('#cost-total');
    const solvers = () => page.workers().filter((w) => w.url().endsWith('/worker.js'));
    // Every worker of the pool ready (a replacement has loaded its module), and page.workers()
    // listing exactly the live ones (a new worker joins it when Playwright has seen it start,
    // a terminated one leaves it when its target has closed).
    const workersSettled = async () => {
      await waitForWorkers(page);
      const size = Number(await page.getAttribute('#status', 'data-workers'));
      const deadline = Date.now() + 60_000; // a ceiling
      while (solvers().length !== size) {
        const left = deadline - Date.now();
        assert.ok(left > 0, `${solvers().length} solver workers listed for a pool of ${size}`);
        let ceiling;
        await Promise.race([
          ...solvers().map((w) => new Promise((resolve) => w.once('close', resolve))),
          new Promise((resolve) => page.once('worker', resolve)),
          new Promise((resolve) => {
            ceiling = setTimeout(resolve, left);
          }),
        ]);
        clearTimeout(ceiling);
      }
    };

    // A wasm trap inside a warm re-solve, caught and reported by the worker: make the first
    // call into the solve path trap. Every solver worker is primed, since the order of
    // page.workers() need not be the pool's order; the ones that do not trap are restored below.
    // The background work for the result shown (its error bars, then the comparison panels'
    // tasks) has ended first: a task trapping instead would have its worker replaced by an
    // unprimed one before the re-solve.
    await page.waitForFunction(
      () => {
        const seq = document.getElementById('cost-total').dataset.seq;
        const done = (id) => document.getElementById(id).dataset.state === 'done' && document.getElementById(id).dataset.seq === seq;
        return document.getElementById('cost-error').dataset.seq === seq && done('compare-known') && done('compare-stationary') && document.getElementById('status').dataset.tasks === '0';
      },
      null,
      { timeout: SOLVE_TIMEOUT },
    );
    await workersSettled();
    for (const w of solvers()) {
      await w.evaluate(() => {
        self.__from = Float64Array.from;
        Float64Array.from = () => {
          throw new WebAssembly.RuntimeError('unreachable');
        };
      });
    }
    await page.fill('#f-ic_norm_squared', '2');
    await page
      .waitForFunction(() => document.body.dataset.state === 'error', null, { timeout: SOLVE_TIMEOUT })
      .catch(async (e) => assert.fail(`${e.message}: the page is ${await state(page)}: ${await page.textContent('#progress')}`));
    assert.match(await page.textContent('#banner-text'), /^The solver worker stopped \(unreachable\)\. It has been restarted; your scenario and the last result are kept/);
    assert.equal(await page.textContent('#cost-total'), shown);
    assert.equal(await page.inputValue('#f-ic_norm_squared'), '2');
    for (const w of solvers()) {
      await w.evaluate(() => {
        if (self.__from) Float64Array.from = self.__from;
      }).catch(() => {}); // a worker being replaced may be gone
    }
    await page.click('#banner-close');
    let before = await shownSeq(page);
    await page.press('#f-ic_norm_squared', 'Enter');
    await waitForResult(page, before);
    await workersSettled();

    // An idle worker dies (an error escaping to the top level).
    const crash = () =>
      solvers()[0].evaluate(() =>
        setTimeout(() => {
          throw new WebAssembly.RuntimeError('unreachable');
        }),
      );
    const kept = await page.textContent('#cost-total');
    await crash();
    await page.locator('#banner').waitFor({ state: 'visible', timeout: 30_000 });
    assert.match(await page.textContent('#banner-text'), /^A solver worker stopped \(.*unreachable\) and has been restarted; your scenario and the last result are kept/);
    assert.equal(await page.textContent('#cost-total'), kept);
    await page.click('#banner-close');

    // One dies in the middle of a multistart, once every worker has reported on its part.
    await workersSettled();
    await startLongMultistart(page);
    await page.waitForFunction(
      () => {
        const p = document.getElementById('progress').dataset;
        const b = document.body;
        return !b.hasAttribute('data-pending') && b.dataset.state === 'solving' && p.starts !== undefined && Number(p.count) >= 2;
      },
      null,
      { timeout: SOLVE_TIMEOUT },
    );
    await crash();
    await waitForState(page, 'error');
    assert.match(await page.textContent('#banner-text'), /^The solver worker stopped \(.*unreachable\)\. It has been restarted/);
    assert.equal(await page.textContent('#cost-total'), kept);

    // The restarted pool solves again (the paper example again, with a_IC² = 3).
    before = await shownSeq(page);
    await loadJson(page, { ic_norm_squared: 3 });
    await waitForResult(page, before);
    assert.equal(await page.inputValue('#f-ic_norm_squared'), '3');
    assert.deepEqual(
      problems.filter((p) => !/unreachable/.test(p)),
      [],
    );
  } finally {
    await context.close();
  }
});

test('P1 at the worst-case z₀ of the AP optimum: the field\'s message, then the paper example\'s V(P1)', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const ap = await total(page);

    // P1 needs a known initial condition: validated for P1, the library's message goes next
    // to that field and nothing is solved.
    await page.check('#known-ic');
    await page.locator('#ic-error').waitFor({ state: 'visible', timeout: 30_000 });
    assert.match(await page.textContent('#ic-error'), /^initial_condition: is missing; allowed: coefficients or samples, required for P1/);
    assert.equal(await state(page), 'invalid');
    assert.equal(await total(page), ap, 'the AP result stays');

    const seq = await shownSeq(page);
    await page.click('#use-worst');
    await waitForResult(page, seq);
    assert.equal(await page.textContent('#problem'), 'P1 (given z₀)');
    // A multistart: warm from AP's optimum, P1 would stay there (its gradient is AP's).
    assert.match(await page.getAttribute('#solve-time', 'data-mode'), /^cold-\d$/);
    assert.equal(await page.inputValue('#ic-kind'), 'coefficients');
    assert.equal((await page.inputValue('#ic-values')).split(',').length, 14);
    const p1 = await total(page);
    // The value tests/numerics.rs pins (README: dg compare), to the 1e-5 by which the flat AP
    // minimum's two end points give different worst cases (docs/testing.md).
    assert.ok(Math.abs(p1 - 0.4536922483) <= 5e-5 * 0.4536922483, `V(P1) = ${p1}, the stored value 0.4536922483 (to 5e-5: tests/numerics.rs says why)`);
    assert.ok(p1 < 0.8 * ap, `knowing z₀ should pay: V(P1) = ${p1}, V(AP) = ${ap}`);
    assert.ok((await ink(page, 'initial')).fraction > 0.005);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
