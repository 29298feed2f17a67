// The Figure 1 panel (www/sweep.js) in headless Chromium: its sweep matches the native CLI's
// `sweep` over the same grid, Cancel stops it keeping the points done, and a bad grid input
// or a scenario the sweep cannot take is refused with a message naming it. Every test fails
// on a console error, an uncaught exception, a failed request or an HTTP error.
//
//   node --test tests/e2e/sweep.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { SOLVE_TIMEOUT, ink, nextFrames, openPage, runCli, solved, useBrowser, waitForNoTasks } from './harness.mjs';

useBrowser();

const HEADER = 'xi0,aic2,v_ap,v_p1,v_stationary,iterations,seconds';

function parseCsv(text) {
  const [header, ...lines] = text.trim().split('\n');
  assert.equal(header, HEADER);
  return lines.map((line) => {
    const [xi0, aic2, v_ap, v_p1, v_stationary, iterations, seconds] = line.split(',').map(Number);
    return { xi0, aic2, v_ap, v_p1, v_stationary, iterations, seconds };
  });
}

async function nativeSweep(xi0, aic2) {
  const dir = mkdtempSync(join(tmpdir(), 'dg-sweep-'));
  const out = join(dir, 'sweep.csv');
  try {
    await runCli(['sweep', '--xi0', xi0, '--aic2', aic2, '--out', out]);
    return parseCsv(readFileSync(out, 'utf8'));
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
}

async function setGrid(page, { from, to, step, aic2 }) {
  await page.fill('#sweep-from', from);
  await page.fill('#sweep-to', to);
  await page.fill('#sweep-step', step);
  await page.fill('#sweep-aic2', aic2);
}

const sweepState = (page) => page.getAttribute('#sweep-progress', 'data-state');
const pointsDone = async (page) => Number(await page.getAttribute('#sweep-progress', 'data-done'));

async function waitForSweepEnd(page) {
  await page.waitForFunction(() => !['checking', 'running', 'cancelling'].includes(document.getElementById('sweep-progress').dataset.state), null, {
    timeout: SOLVE_TIMEOUT,
  });
}

// ξ0 = 0.1 and 0.3, where V(P1) is well conditioned at a_IC² = 1 (the page and the CLI agree to
// 1e-8 there), and the centre, ξ0 = 0.5. From 0.35 to 0.7 AP's minimum is flat (starts end within
// 1e-10 of each other at slightly different guidances) and its worst-case z₀, the top
// eigenvector of S_N(0) at a relative eigen-gap near 5e-3, moves by ~1e-5 with the last bits in
// which wasm and native arithmetic differ (their sin and exp); V(P1), solved at that z₀, then
// differs by up to 1.3e-5 relative (docs/explorer.md). At a_IC² = 10 ξ0 = 0.3 is flat in the same
// sense: the nine starts' AP ends agree to 2e-10 in V(AP), and V(P1) at their z₀ spreads over
// 3.0e-6 relative (3.4213131 – 3.4213233; 3e-5 with RK4; `cargo run --release --example
// p1_spread`), so which start ranks first, and V(P1) with it, is decided by the last bits. So
// V(AP) and the parked cost are held to 1e-6 everywhere, V(P1) to 1e-6 outside those points and
// to 1e-4 at them.
const GRID = { from: '0.1', to: '0.5', step: '0.2', aic2: '1, 10' };
const FLAT_AP = (xi0, aic2) => (xi0 >= 0.35 && xi0 <= 0.7) || (aic2 >= 10 && xi0 >= 0.25 && xi0 <= 0.7);

test('the sweep over a small grid matches the native CLI within 1e-6 relative (V(P1) at a flat AP minimum within 1e-4)', async (t) => {
  const native = await nativeSweep('0.1:0.5:0.2', '1,10');
  const { page, context, problems } = await openPage({ acceptDownloads: true });
  try {
    await solved(page);
    await setGrid(page, GRID);
    await page.click('#sweep-run');
    await waitForSweepEnd(page);
    assert.equal(await sweepState(page), 'done', await page.textContent('#sweep-progress'));
    const progress = await page.textContent('#sweep-progress');
    t.diagnostic(progress);
    assert.match(progress, /^Done: 6 of 6 points in \d+ s on \d workers?\.$/);

    const [download] = await Promise.all([page.waitForEvent('download'), page.click('#sweep-csv')]);
    assert.equal(download.suggestedFilename(), 'sweep.csv');
    const rows = parseCsv(readFileSync(await download.path(), 'utf8'));
    assert.equal(rows.length, native.length);
    rows.forEach((row, i) => {
      const cli = native[i];
      assert.deepEqual([row.xi0, row.aic2], [cli.xi0, cli.aic2], `row ${i}: the CLI's order (a_IC² outer, ξ0 inner)`);
      for (const key of ['v_ap', 'v_p1', 'v_stationary']) {
        const rel = Math.abs(row[key] - cli[key]) / Math.abs(cli[key]);
        const tolerance = key === 'v_p1' && FLAT_AP(row.xi0, row.aic2) ? 1e-4 : 1e-6;
        t.diagnostic(`ξ0 = ${row.xi0}, a_IC² = ${row.aic2}: ${key} ${row[key]} vs native ${cli[key]} (${rel.toExponential(1)}; tolerance ${tolerance})`);
        assert.ok(rel <= tolerance, `ξ0 = ${row.xi0}, a_IC² = ${row.aic2}: ${key} ${row[key]} vs native ${cli[key]}`);
      }
    });
    assert.equal(await page.locator('#sweep-table tbody tr').count(), 6);

    await nextFrames(page);
    for (const id of ['sweep-costs', 'sweep-gap']) {
      const c = await ink(page, id);
      assert.ok(c.fraction > 0 && c.draws > 0, `#${id}: ${JSON.stringify(c)}`);
    }
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('Cancel stops the sweep: progress says cancelled, the points done stay drawn, and no more arrive', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    await page.click('#sweep-run'); // the default grid: 34 points, minutes of work
    await page.waitForFunction(() => Number(document.getElementById('sweep-progress').dataset.done) >= 1, null, { timeout: SOLVE_TIMEOUT });
    assert.equal(await sweepState(page), 'running');
    assert.match(await page.textContent('#sweep-progress'), /^Sweep · \d+\/34 points done · \d+ s elapsed · about .* left · running ξ0 = [\d.]+, a_IC² = 1: (AP|P1) \d+\/(\d+|…) starts/);
    assert.equal(await page.isEnabled('#sweep-run'), false);

    await page.click('#sweep-cancel');
    await waitForSweepEnd(page);
    assert.equal(await sweepState(page), 'cancelled');
    const done = await pointsDone(page);
    assert.ok(done >= 1 && done < 34, `${done} points done`);
    assert.match(await page.textContent('#sweep-progress'), new RegExp(`^Cancelled after ${done} of 34 points \\(\\d+ s\\); the points done stay\\.$`));
    // The sweep says cancelled once its points in flight have settled; the pool agrees once
    // every worker has answered or acknowledged its cancel, and no point can arrive after that.
    await waitForNoTasks(page);
    assert.equal(await pointsDone(page), done, 'a point arrived after the cancel');
    assert.equal(await page.locator('#sweep-table tbody tr').count(), done);
    assert.equal(await sweepState(page), 'cancelled');
    for (const id of ['sweep-costs', 'sweep-gap']) assert.ok((await ink(page, id)).fraction > 0, `#${id} keeps the points done`);
    assert.equal(await page.isEnabled('#sweep-run'), true);
    assert.equal(await page.isEnabled('#sweep-cancel'), false);
    assert.equal(await page.isEnabled('#sweep-csv'), true);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a bad grid input, too many points or a scenario with two actuators is refused with a message naming it', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const refused = async (grid, input, message) => {
      await setGrid(page, { ...GRID, ...grid });
      await page.click('#sweep-run');
      await page.waitForFunction(() => document.getElementById('sweep-progress').dataset.state === 'invalid', null, { timeout: 30_000 });
      assert.match(await page.textContent('#sweep-error'), message);
      assert.equal(await page.isVisible('#sweep-error'), true);
      if (input) assert.equal(await page.getAttribute(input, 'aria-invalid'), 'true');
      assert.equal(await page.getAttribute('#sweep-progress', 'data-total'), '0', 'no point was started');
    };
    await refused({ step: '0' }, '#sweep-step', /^ξ0 step: got 0; allowed: a number in \(0, 1\]$/);
    await refused({ from: 'abc' }, '#sweep-from', /^ξ0 from: got abc; allowed: a number in \[0, 1\]$/);
    await refused({ from: '0.5', to: '0.2' }, '#sweep-to', /^ξ0 to: got 0\.2; allowed: a number in \[0\.5, 1\]$/);
    await refused({ aic2: '1, -2' }, '#sweep-aic2', /^a_IC² values: got -2; allowed: numbers in \(0, 1e6\]/);
    await refused({ aic2: '' }, '#sweep-aic2', /^a_IC² values: got nothing/);
    await refused({ from: '0', to: '1', step: '0.001' }, '#sweep-step', /^ξ0 step: got 0\.001, which makes 1001 positions × 2 a_IC² values = 2002 points; allowed: at most 200 points in all$/);

    // Typing clears the message and the mark.
    await page.fill('#sweep-step', '0.1');
    assert.equal(await page.isVisible('#sweep-error'), false);
    assert.equal(await page.getAttribute('#sweep-step', 'aria-invalid'), null);

    await page.click('#add-actuator');
    await refused({}, null, /actuators: got 2 actuators; allowed: exactly 1 for a sweep over ξ0/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
