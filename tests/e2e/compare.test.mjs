// The paper's comparisons on the page (www/compare.js): P1 at AP's worst-case z₀ against the
// native CLI, a z₀ painted with a mouse and a finger, and the best stationary placement.
// Every test fails on a console error, an uncaught exception, a failed request or an HTTP error.
//
//   node --test tests/e2e/compare.test.mjs     (needs www/pkg; runs the native CLI through cargo)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { SOLVE_TIMEOUT, ink, nextFrames, openPage, runCli, shownSeq, solved, total, useBrowser, waitForResult } from './harness.mjs';

useBrowser();

// The JSON the native CLI writes with `--out` for `args` and the scenario `stdin`.
async function native(args, stdin) {
  const dir = mkdtempSync(join(tmpdir(), 'dg-compare-'));
  const out = join(dir, 'out.json');
  try {
    await runCli([...args, '-', '--out', out], stdin);
    return JSON.parse(readFileSync(out, 'utf8'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

const value = async (page, id) => Number(await page.getAttribute(`#${id}`, 'data-value'));
const seqShown = (page) => page.getAttribute('#cost-total', 'data-seq');

/** Waits until panel `id` has taken up the result shown (its note is written for it). */
async function panelShown(page, id, seq) {
  await page.waitForFunction(([panel, want]) => document.getElementById(panel).dataset.shown === want, [id, seq], { timeout: SOLVE_TIMEOUT });
}

/** Waits until panel `id` is done for the result shown (its data-seq names the result it used). */
async function panelDone(page, id, seq) {
  await page.waitForFunction(
    ([panel, want]) => {
      const s = document.getElementById(panel);
      return s.dataset.state === 'done' && s.dataset.seq === want;
    },
    [id, seq],
    { timeout: SOLVE_TIMEOUT },
  );
}

// ⟨ẑ, √2 sin(nπx)⟩ for the piecewise-linear interpolant ẑ of samples on a uniform grid of
// [0, 1], n = 1..modes, by composite Simpson on every cell (independent of the library's
// integration by parts).
function projection(samples, modes) {
  const cells = samples.length - 1;
  const sub = 64;
  const out = [];
  for (let n = 1; n <= modes; n++) {
    let sum = 0;
    for (let j = 0; j < cells; j++) {
      const f = (s) => {
        const x = (j + s) / cells;
        return (samples[j] + s * (samples[j + 1] - samples[j])) * Math.SQRT2 * Math.sin(n * Math.PI * x);
      };
      for (let k = 0; k < sub; k++) {
        const a = k / sub;
        const b = (k + 1) / sub;
        sum += ((b - a) / 6) * (f(a) + 4 * f((a + b) / 2) + f(b)) / cells;
      }
    }
    out.push(sum);
  }
  return out;
}

test('known versus unknown: P1 at the worst case gives the native compare\'s and the native P1\'s costs, and both closed loops drawn', async (t) => {
  const compare = native(['compare'], '{}');
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const seq = await seqShown(page);
    await panelDone(page, 'compare-known', seq);
    const vAp = await value(page, 'known-v-ap');
    const vP1 = await value(page, 'known-v-p1');
    assert.equal(vAp, await total(page), 'V(AP) is the shown result');
    // (V(P1) ≤ V(AP) holds by construction here: P1 is started at AP's optimum among others.
    // The native tests check Proposition 1 with P1 solved from its own starts.)
    assert.match(await page.textContent('#known-verdict'), /^V\(P1\) ≤ V\(AP\), as Proposition 1 says: knowing z₀ lowers the optimal cost by [\d.]+ %/);
    assert.ok(Math.abs((await value(page, 'known-gap')) - (vAp - vP1) / vAp) <= 1e-12, 'the relative gap');
    assert.equal(await page.locator('#known-parts tbody tr').count(), 2);

    // The CLI's compare solves AP itself, and may rank another of AP's near-tied minima first
    // (their costs differ by ~1e-10); with an eigen-gap of 3e-3 λmax the worst-case z₀ then
    // moves by ~1e-5, and V(P1) with it (5e-5, as tests/numerics.rs explains).
    const cli = await compare;
    const relCompare = Math.abs(vP1 - cli.v_p1) / cli.v_p1;
    t.diagnostic(`page V(AP) ${vAp}, V(P1) ${vP1}; CLI compare V(AP) ${cli.v_ap}, V(P1) ${cli.v_p1}: ${relCompare.toExponential(2)} relative`);
    assert.ok(relCompare <= 5e-5, `V(P1) ${vP1} vs the CLI's compare ${cli.v_p1}`);

    // From the page's own worst-case z₀ (copied into the editor, which solves P1 for it), the
    // native P1 multistart gives the panel's V(P1) to solver precision.
    const before = await shownSeq(page);
    await page.click('#use-worst');
    await waitForResult(page, before);
    const coefficients = (await page.inputValue('#ic-values')).split(/[\s,]+/).map(Number);
    assert.equal(coefficients.length, 14);
    const p1 = await native(['solve', '--known-ic'], JSON.stringify({ initial_condition: { coefficients } }));
    const relSolve = Math.abs(vP1 - p1.cost.total) / p1.cost.total;
    t.diagnostic(`native P1 at the page's worst case: ${p1.cost.total} (${relSolve.toExponential(2)} relative)`);
    assert.ok(relSolve <= 1e-8, `V(P1) ${vP1} vs native P1 at the same z₀ ${p1.cost.total}`);

    // A P1 result of the same scenario keeps the comparison and says what it shows.
    assert.match(await page.textContent('#problem'), /^P1/);
    await panelShown(page, 'compare-known', await seqShown(page));
    assert.equal(await page.isVisible('#known-body'), true);
    assert.match(await page.textContent('#known-note'), /^The shown result is P1 for its given z₀ \(V = [\d.]+\)\. Here: the AP solution of the same scenario/);
    assert.equal(await value(page, 'known-v-p1'), vP1);
    const plot = await ink(page, 'known-plot');
    t.diagnostic(`#known-plot: ${(plot.fraction * 100).toFixed(2)} % drawn, ${plot.colours} colours`);
    assert.ok(plot.fraction > 0.004 && plot.colours > 10, `#known-plot: ${JSON.stringify(plot)}`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('known versus unknown: a newer result replaces the comparison, and a P1 result of another scenario is explained', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    await panelDone(page, 'compare-known', await seqShown(page));
    const first = await value(page, 'known-v-p1');

    // Two edits in a row: the panel ends on the last result, for its own AP cost.
    await page.focus('#map');
    let before = await shownSeq(page);
    await page.keyboard.press('ArrowDown');
    await waitForResult(page, before);
    before = await shownSeq(page);
    await page.keyboard.press('ArrowDown');
    await waitForResult(page, before);
    await panelDone(page, 'compare-known', await seqShown(page));
    assert.equal(await value(page, 'known-v-ap'), await total(page));
    // P1 was solved for the shown result's worst case, at the start two steps down: what the
    // native compare gives there (1e-4: AP's minimum is flat near the centre, see sweep.test.mjs).
    const start = Number(await page.inputValue('#f-actuators-0-start'));
    assert.equal(Number(await page.getAttribute('#cost-total', 'data-starts')), start);
    assert.ok(Math.abs(start - 0.48) < 1e-9, `the start ${start}`);
    const there = await native(['compare'], JSON.stringify({ actuators: [{ start }] }));
    const vP1There = await value(page, 'known-v-p1');
    assert.ok(Math.abs(vP1There - there.v_p1) <= 1e-4 * there.v_p1, `V(P1) ${vP1There} at ξ0 = ${start} vs native ${there.v_p1}`);
    assert.ok(Math.abs(vP1There - first) > 1e-6 * first, `V(P1) ${vP1There} is the first result's ${first}`);

    // P1 after a change of the start: no AP solution of that scenario exists.
    before = await shownSeq(page);
    await page.click('#use-worst');
    await waitForResult(page, before);
    before = await shownSeq(page);
    await page.focus('#map');
    await page.keyboard.press('ArrowUp');
    await waitForResult(page, before);
    await page.waitForFunction(() => document.getElementById('compare-known').dataset.state === 'unavailable', null, { timeout: SOLVE_TIMEOUT });
    assert.equal(await page.isVisible('#known-body'), false);
    assert.match(await page.textContent('#known-note'), /no AP solution of this scenario/);

    // Back to AP: the comparison is redone for it.
    before = await shownSeq(page);
    await page.click('#known-ic');
    await waitForResult(page, before);
    await panelDone(page, 'compare-known', await seqShown(page));
    assert.equal(await page.isVisible('#known-body'), true);
    assert.equal(await page.isVisible('#known-note'), false);
    assert.equal(await value(page, 'known-v-ap'), await total(page));
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a z₀ painted with a mouse and a finger is projected and solved, and AP\'s guidance on it is within the Rayleigh bound', async (t) => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    // The panel above grows when its comparison lands, which moves the paint canvas: let it
    // land before the strokes are placed.
    await panelDone(page, 'compare-known', await seqShown(page));
    // Where data point (x, v) is on the screen now (the panels above grow as their results land).
    let at;
    const measure = async () => {
      await page.locator('#paint').scrollIntoViewIfNeeded();
      const box = await page.locator('#paint').boundingBox();
      const [px, py, pw, ph] = (await page.getAttribute('#paint', 'data-plot')).split(',').map(Number);
      const [lo, hi] = (await page.getAttribute('#paint', 'data-y-range')).split(',').map(Number);
      at = (x, v) => ({ x: box.x + px + x * pw, y: box.y + py + ((hi - v) / (hi - lo)) * ph });
    };

    // A mouse stroke at z = 1 from x = 0.197 to 0.803 in two long jumps: grid points 20..80.
    await measure();
    let p = at(0.197, 1);
    await page.mouse.move(p.x, p.y);
    await page.mouse.down();
    p = at(0.5, 1);
    await page.mouse.move(p.x, p.y);
    p = at(0.803, 1);
    await page.mouse.move(p.x, p.y);
    await page.mouse.up();
    await panelDone(page, 'compare-paint', await seqShown(page));
    const mouseVersion = Number(await page.getAttribute('#compare-paint', 'data-version'));
    const mouseP1 = await value(page, 'paint-v-p1');
    const mouseAp = await value(page, 'paint-ap-cost');
    // (V(P1) ≤ AP's guidance on it holds by construction: P1 is also started at AP's guidance.
    // What can fail: AP's guidance costs at most the Rayleigh bound λmax‖Z₀‖² + J_m.)
    assert.ok(mouseP1 > 0, `V(P1) ${mouseP1}`);
    const mouseBound = await value(page, 'paint-bound');
    assert.ok(mouseAp <= mouseBound * (1 + 1e-12), `AP's guidance ${mouseAp} above λmax‖Z₀‖² + J_m = ${mouseBound}`);

    // A finger stroke at z = −1 over x = 0.297 … 0.503 (grid points 30..50), as real touch
    // input: with touch-action other than none it would pan the page and cancel the pointer.
    await page.evaluate(() => {
      const canvas = document.getElementById('paint');
      canvas.dataset.pointerTypes = '';
      canvas.addEventListener('pointermove', (e) => {
        canvas.dataset.pointerTypes += `${e.pointerType} `;
      });
      canvas.addEventListener('pointercancel', () => {
        canvas.dataset.pointerTypes += 'cancel ';
      });
    });
    await measure();
    const cdp = await context.newCDPSession(page);
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 1 });
    const touch = (type, q) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: q ? [{ x: q.x, y: q.y }] : [] });
    await touch('touchStart', at(0.297, -1));
    for (const x of [0.33, 0.4, 0.503]) await touch('touchMove', at(x, -1));
    await touch('touchEnd');
    const types = (await page.getAttribute('#paint', 'data-pointer-types')).trim().split(' ');
    assert.ok(types.length >= 3 && types.every((k) => k === 'touch'), `pointer events of the finger stroke: ${types}`);
    // The panel's solve of a later painting (data-version: the painting it solved).
    await page.waitForFunction(
      (old) => {
        const s = document.getElementById('compare-paint').dataset;
        return Number(s.version) > old && s.state === 'done';
      },
      mouseVersion,
      { timeout: SOLVE_TIMEOUT },
    );
    await panelDone(page, 'compare-paint', await seqShown(page));
    const vP1 = await value(page, 'paint-v-p1');
    const apCost = await value(page, 'paint-ap-cost');
    const bound = await value(page, 'paint-bound');
    t.diagnostic(`painted z₀: V(P1) ${vP1}, AP's guidance ${apCost}, bound ${bound}, ‖Z₀‖ ${await value(page, 'paint-norm')}`);
    // (V(P1) ≤ AP's cost on it by construction: P1 is started at AP's guidance among others.)
    assert.ok(apCost <= bound * (1 + 1e-12), `AP's guidance ${apCost} above λmax‖Z₀‖² + J_m = ${bound}`);
    assert.ok(Math.abs((await value(page, 'paint-gap')) - (apCost - vP1)) <= 1e-12);

    // The projection the panel solved, as the editor receives it, is that of the two strokes.
    const painted = Array.from({ length: 101 }, (_, j) => (j >= 30 && j <= 50 ? -1 : j >= 20 && j <= 80 ? 1 : 0));
    const want = projection(painted, 14);
    const before = await shownSeq(page);
    await page.click('#paint-to-editor');
    await waitForResult(page, before);
    const got = (await page.inputValue('#ic-values')).split(/[\s,]+/).map(Number);
    assert.equal(got.length, 14);
    assert.ok(got.some((c) => Math.abs(c) > 0.05), `projected coefficients ${got}`);
    const err = Math.max(...got.map((c, i) => Math.abs(c - want[i])));
    t.diagnostic(`coefficients ${got.map((c) => c.toFixed(4)).join(' ')}; largest difference from the strokes' projection ${err.toExponential(2)}`);
    assert.ok(err <= 0.02, `coefficients ${got} vs ${want}`);
    assert.equal(await page.isChecked('#known-ic'), true);
    assert.match(await page.textContent('#problem'), /^P1/);

    await nextFrames(page);
    for (const id of ['paint', 'paint-plot']) {
      const c = await ink(page, id);
      assert.ok(c.fraction > 0.004, `#${id}: ${JSON.stringify(c)}`);
    }
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('mobile versus stationary: the best placement is no worse than parking at the start, and fits a phone', async (t) => {
  // Started off centre, where parking is far from the best stationary position.
  const hash = Buffer.from(JSON.stringify({ actuators: [{ start: 0.15 }] })).toString('base64url');
  const { page, context, problems } = await openPage({ path: `#j=${hash}` });
  try {
    await solved(page);
    await panelDone(page, 'compare-stationary', await seqShown(page));
    const mobile = await value(page, 'stationary-mobile');
    const best = await value(page, 'stationary-best');
    const parked = await value(page, 'stationary-parked');
    const where = Number((await page.textContent('#stationary-best')).match(/ξ = ([\d.]+)/)[1]);
    t.diagnostic(`mobile ${mobile}, best stationary ${best} at ξ = ${where}, parked at 0.15 ${parked}`);
    assert.equal(mobile, await total(page));
    assert.equal(parked, Number(await page.getAttribute('#parked', 'data-value')));
    assert.ok(best < parked, `best stationary ${best} vs parked ${parked}`);
    assert.ok(where > 0.15 && where < 0.85, `best stationary position ${where}`);
    assert.match(await page.textContent('#stationary-verdict'), mobile <= best ? /^Moving is better/ : /^The best stationary placement is better/);
    await nextFrames(page);
    assert.ok((await ink(page, 'stationary-plot')).fraction > 0.02);

    // Parking the actuator at the best position costs what the placement says.
    const before = await shownSeq(page);
    const moved = Buffer.from(JSON.stringify({ actuators: [{ start: where }] })).toString('base64url');
    await page.evaluate((h) => {
      location.hash = `j=${h}`;
    }, moved);
    await waitForResult(page, before);
    const there = Number(await page.getAttribute('#parked', 'data-value'));
    assert.ok(Math.abs(there - best) <= 1e-6 * best, `parked at ξ = ${where}: ${there} vs the placement's ${best}`);

    const seq = await seqShown(page);
    await panelDone(page, 'compare-known', seq);
    await panelDone(page, 'compare-stationary', seq);
    await page.setViewportSize({ width: 390, height: 844 });
    await nextFrames(page);
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `the page is ${overflow} px wider than a 390 px screen`);
    for (const id of ['known-plot', 'stationary-plot']) {
      const c = await ink(page, id);
      assert.ok(c.cssWidth <= 390 && c.fraction > 0.004, `#${id} at 390 px: ${JSON.stringify(c)}`);
    }
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
