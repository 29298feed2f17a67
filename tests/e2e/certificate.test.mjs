// The optimality certificate beside the cost (www/certificate.js, www/result.js): in Node, how
// each form of it reads (the library's `certificate`, converged or not, and a result's older
// `top_eigenspace`); in headless Chromium, that what the page shows is the result's own
// numbers (the result file the page exports, which is the library's), for a 2D AP result, a
// 1D AP result and a P1 result.
//
//   node --test tests/e2e/certificate.test.mjs     (needs www/pkg)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { certificateOf, describe, verdictOf } from '../../www/certificate.js';
import { ARTIFACTS, nextFrames, openPage, shownSeq, solved, useBrowser, waitForResult } from './harness.mjs';

useBrowser();

const PRESET_2D = '2D: two actuators in a cross flow';
const TWO_D_TIMEOUT = 300_000; // a 2D multistart on a busy 2-core machine

// A certificate as the library writes one at a crossing (r = 2).
const CROSSING = {
  multiplicity: 2,
  values: [0.578396142, 0.5783961419],
  spread: 1e-10,
  dual: [
    [0.61, -0.12],
    [-0.12, 0.39],
  ],
  stationarity: 2.4e-9,
  scale: 0.19,
  relative: 2.4e-9 / 0.19,
  converged: true,
  gradient_norm_first_vector: 0.19,
  worst_case: 'a_IC times the first unit eigenvector',
};

test("the library's certificate reads with its verdict, its relative stationarity and its dual", () => {
  const c = certificateOf({ certificate: CROSSING, crossing: true, top_eigenspace: { multiplicity: 9 } });
  assert.equal(c.legacy, false, 'the certificate wins over an older field beside it');
  assert.equal(c.crossing, true);
  const d = describe(c);
  assert.equal(d.verdict, 'certified');
  assert.equal(d.line, 'optimum certified: multiplicity 2, stationarity 1.3e-8 (relative)');
  assert.equal(d.stationarity, CROSSING.relative);
  assert.match(d.explain, /The top 2 eigenvalues of S_N\(0\) coincide \(0\.5783961420, 0\.5783961419; spread 1\.0e-10\)/);
  assert.match(d.explain, /Y = \[0\.61 -0\.12; -0\.12 0\.39\] \(positive semidefinite, trace 1\)/);
  assert.match(d.explain, /is 2\.4e-9, 1\.3e-8 of its scale 0\.19: small enough for the library to call the point converged\./);
  assert.match(d.explain, /The crossing step .* produced this point\.$/);
});

test('a certificate the library does not call converged says so, whatever its size', () => {
  // The verdict is the library's `converged`, not a tolerance of the page's.
  for (const relative of [2e-4, 1e-9]) {
    const c = certificateOf({ certificate: { ...CROSSING, multiplicity: 1, values: [0.5], dual: [[1]], relative, converged: false } });
    const d = describe(c);
    assert.equal(verdictOf(c), 'not converged');
    assert.equal(d.line, `not converged: multiplicity 1, stationarity ${relative.toExponential(1)} (relative)`);
    assert.match(d.explain, /^λmax of S_N\(0\) is simple \(0\.5000000000\)/);
    assert.match(d.explain, /too large for the library to call the point converged/);
    assert.doesNotMatch(d.explain, /crossing step/);
  }
});

test("a result's older top_eigenspace reads as an absolute stationarity with no verdict; none reads as null", () => {
  const old = { multiplicity: 3, values: [0.4, 0.4, 0.4], optimality: 1.3867e-6, gradient_norm_first_vector: 0.1068, worst_case: 'w' };
  const c = certificateOf({ top_eigenspace: old });
  assert.equal(c.legacy, true);
  assert.equal(c.stationarity, old.optimality);
  for (const k of ['relative', 'scale', 'converged', 'dual', 'spread']) assert.equal(c[k], null, k);
  const d = describe(c);
  assert.equal(d.verdict, 'unjudged');
  assert.equal(d.line, 'multiplicity 3, stationarity 1.4e-6 (absolute)');
  assert.match(d.explain, /this result gives it absolute only/);
  assert.equal(certificateOf({ problem: 'P1' }), null);
  assert.equal(certificateOf(null), null);
});

// The shown result's file (the Export JSON button: the library's result_json).
async function exported(page) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#export-json')]);
  return JSON.parse(readFileSync(await download.path(), 'utf8'));
}

// The certificate the page shows, against the result file's.
async function shownIs(page, file) {
  const c = certificateOf(file);
  if (!c) {
    assert.equal(await page.isVisible('#cost-certificate'), false, 'no certificate, none shown');
    assert.match(await page.textContent('#certificate'), /^— \(/);
    return null;
  }
  const d = describe(c);
  assert.equal(await page.isVisible('#cost-certificate'), true);
  assert.equal(await page.textContent('#cost-certificate'), d.line);
  assert.equal(await page.getAttribute('#cost-certificate', 'data-source'), c.legacy ? 'top_eigenspace' : 'certificate');
  assert.equal(await page.getAttribute('#cost-certificate', 'data-verdict'), d.verdict);
  assert.equal(Number(await page.getAttribute('#certificate-multiplicity', 'data-value')), c.multiplicity);
  // The number shown is the file's, to the last digit.
  assert.equal(Number(await page.getAttribute('#certificate-stationarity', 'data-value')), c.legacy ? c.stationarity : c.relative);
  assert.equal(await page.getAttribute('#cost-certificate', 'title'), d.explain);
  assert.equal(await page.textContent('#certificate'), d.line);
  assert.equal(await page.textContent('#certificate-explain'), d.explain);
  return c;
}

test("beside the cost: the 1D paper example's certificate, a 2D preset's and none for P1, each as its result file says", async (t) => {
  const { page, context, problems } = await openPage({ acceptDownloads: true });
  try {
    await solved(page);
    await waitForResult(page, -1);
    t.diagnostic(`1D: ${(await page.isVisible('#cost-certificate')) ? await page.textContent('#cost-certificate') : 'no certificate in this result'}`);
    await shownIs(page, await exported(page));

    let before = await shownSeq(page);
    await page.selectOption('#preset', { label: PRESET_2D });
    await waitForResult(page, before, TWO_D_TIMEOUT);
    const c = await shownIs(page, await exported(page));
    assert.ok(c, 'a 2D AP result carries a certificate');
    t.diagnostic(`2D: ${await page.textContent('#cost-certificate')} (from ${c.legacy ? 'top_eigenspace' : 'certificate'})`);
    for (const [w, h] of [
      [1280, 800],
      [390, 844],
    ]) {
      await page.setViewportSize({ width: w, height: h });
      await page.locator('#cost-total').scrollIntoViewIfNeeded();
      await nextFrames(page);
      await page.screenshot({ path: `${ARTIFACTS}/certificate-2d-${w}x${h}.png` });
      await page.locator('#certificate').scrollIntoViewIfNeeded();
      await page.screenshot({ path: `${ARTIFACTS}/certificate-result-${w}x${h}.png` });
      assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), `nothing is wider than ${w} px`);
    }
    await page.setViewportSize({ width: 1280, height: 800 });

    // P1 at the worst case: no certificate.
    before = await shownSeq(page);
    await page.click('#use-worst');
    await waitForResult(page, before, TWO_D_TIMEOUT);
    const p1 = await exported(page);
    assert.equal(p1.problem, 'P1');
    assert.equal(await shownIs(page, p1), null);
    assert.match(await page.textContent('#certificate'), /P1/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
