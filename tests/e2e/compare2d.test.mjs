// The paper's comparisons on the square (www/compare.js with a 2D result): P1 at AP's
// worst-case z₀ against the native CLI's compare, the repeated λ_max named, a z₀ painted on the
// square's heatmap with the mouse, a finger and the keyboard, and the best stationary placement
// over the square. Every test fails on a console error, an uncaught exception, a failed request
// or an HTTP error. Small scenarios (n = 3, K = 10): each 2D solve takes seconds.
//
//   node --test tests/e2e/compare2d.test.mjs     (needs www/pkg; runs the native CLI through cargo)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { deflateRawSync } from 'node:zlib';
import { ARTIFACTS, ink, nextFrames, openPage, runCli, shownSeq, total, useBrowser, waitForResult, waitForState } from './harness.mjs';

useBrowser();

const TWO_D_TIMEOUT = 240_000; // a 2D multistart and a panel's P1 multistart on a busy 2-core machine
const zLink = (value) => `#z=${deflateRawSync(Buffer.from(JSON.stringify(value))).toString('base64url')}`;

// λ_max simple at the optimum (relative eigen-gap 9e-3): the worst-case z₀ is one vector up to
// sign, so P1 at it is the native compare's.
const FLOW = {
  dimension: 2,
  modes: 3,
  intervals: 10,
  advection: [0.4, -0.2],
  actuators: [{ start: [0.3, 0.6], half_width: 0.05 }],
};
// Still water, off centre: λ_max is double at the optimum (the top two eigenvalues agree to
// 2e-10), so the worst case is any unit vector of a plane.
const STILL = { dimension: 2, modes: 3, intervals: 10, actuators: [{ start: [0.3, 0.3], half_width: 0.05 }] };

// The JSON the native CLI writes with `--out` for `args` and the scenario `stdin`.
async function native(args, stdin) {
  const dir = mkdtempSync(join(tmpdir(), 'dg-compare2d-'));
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
const numbers = (text) => text.split(/[\s,;]+/).filter(Boolean).map(Number);

/** Waits until panel `id` is done for the result shown (its data-seq), and for `more` of its data. */
async function panelDone(page, id, seq, more = {}) {
  await page.waitForFunction(
    ([panel, want, extra]) => {
      const s = document.getElementById(panel).dataset;
      return s.state === 'done' && s.seq === want && Object.entries(extra).every(([k, v]) => Number(s[k]) > v);
    },
    [id, seq, more],
    { timeout: TWO_D_TIMEOUT },
  );
}

async function opened(scenario, options = {}) {
  const opened = await openPage({ path: zLink(scenario), ...options });
  await waitForState(opened.page, 'done', TWO_D_TIMEOUT);
  return opened;
}

test("known versus unknown on the square: P1 at AP's worst case costs what the native compare gives, and the mobile optimum is set against the best placement over the square", async (t) => {
  const compare = native(['compare'], JSON.stringify(FLOW));
  const { page, context, problems } = await opened(FLOW);
  try {
    const seq = await seqShown(page);
    await panelDone(page, 'compare-known', seq);
    const vAp = await value(page, 'known-v-ap');
    const vP1 = await value(page, 'known-v-p1');
    assert.equal(vAp, await total(page), 'V(AP) is the shown result');
    assert.match(await page.textContent('#known-verdict'), /^V\(P1\) ≤ V\(AP\), as Proposition 1 says/);
    assert.equal(await page.getAttribute('#known-eigenspace', 'data-multiplicity'), '1');
    assert.equal(await page.isVisible('#known-eigenspace'), false, 'a simple λ_max needs no note');
    const cli = await compare;
    const rel = Math.abs(vP1 - cli.v_p1) / cli.v_p1;
    t.diagnostic(`page V(AP) ${vAp}, V(P1) ${vP1}; native compare V(AP) ${cli.v_ap}, V(P1) ${cli.v_p1}: ${rel.toExponential(2)} relative`);
    assert.ok(Math.abs(vAp - cli.v_ap) <= 1e-9 * cli.v_ap, `V(AP) ${vAp} vs native ${cli.v_ap}`);
    // AP's optimum is flat: costs equal to 1e-12 leave the guidance different by ~1e-6, and with
    // an eigen-gap of 9e-3 λ_max the worst-case z₀ moves by ~1e-4, V(P1) with it (2e-6 seen).
    // The exact check is P1 at the page's own worst case, below.
    assert.ok(rel <= 5e-5, `V(P1) ${vP1} vs the native compare's ${cli.v_p1}`);
    await nextFrames(page);
    const plot = await ink(page, 'known-plot');
    assert.ok(plot.fraction > 0.004 && plot.colours > 10, `#known-plot: ${JSON.stringify(plot)}`);

    // Mobile versus stationary: the search over the square from the start.
    await panelDone(page, 'compare-stationary', seq);
    const mobile = await value(page, 'stationary-mobile');
    const best = await value(page, 'stationary-best');
    const parked = await value(page, 'stationary-parked');
    const where = JSON.parse(await page.getAttribute('#stationary-best', 'data-positions'));
    t.diagnostic(`mobile ${mobile}, best stationary ${best} at ${where}, parked at (0.3, 0.6) ${parked}`);
    assert.equal(mobile, vAp);
    assert.equal(parked, Number(await page.getAttribute('#parked', 'data-value')));
    assert.equal(where.length, 2, 'one actuator: a point (x, y)');
    assert.ok(best < parked, `best stationary ${best} vs parked ${parked}`);
    assert.match(await page.textContent('#stationary-best'), /at ξ = \(0\.\d+, 0\.\d+\)$/);
    assert.match(await page.textContent('#stationary-verdict'), mobile <= best ? /^Moving is better/ : /^The best stationary placement is better/);

    for (const [w, h] of [
      [1280, 800],
      [390, 844],
    ]) {
      await page.setViewportSize({ width: w, height: h });
      await nextFrames(page);
      for (const id of ['compare-known', 'compare-stationary']) await page.locator(`#${id}`).screenshot({ path: `${ARTIFACTS}/compare2d-${id.slice(8)}-${w}x${h}.png` });
      assert.ok(await page.evaluate(() => document.documentElement.scrollWidth <= window.innerWidth), `nothing is wider than ${w} px`);
    }
    await page.setViewportSize({ width: 1280, height: 800 });

    // From the page's own worst-case z₀ (copied into the editor), the native P1 multistart
    // gives the panel's V(P1) to solver precision.
    let before = await shownSeq(page);
    await page.click('#use-worst');
    await waitForResult(page, before, TWO_D_TIMEOUT);
    const coefficients = numbers(await page.inputValue('#ic-values'));
    assert.equal(coefficients.length, 9);
    const p1 = await native(['solve', '--known-ic'], JSON.stringify({ ...FLOW, initial_condition: { coefficients } }));
    const relP1 = Math.abs(vP1 - p1.cost.total) / p1.cost.total;
    t.diagnostic(`native P1 at the page's worst case: ${p1.cost.total} (${relP1.toExponential(2)} relative)`);
    assert.ok(relP1 <= 1e-8, `V(P1) ${vP1} vs native P1 at the same z₀ ${p1.cost.total}`);
    // The native solve runs P1's own starts only (no AP optimum among them): the panel's V(P1)
    // is theirs, and below V(AP) as an outcome, not by construction.
    assert.notEqual(p1.start, 'AP optimum');
    assert.ok(p1.cost.total < vAp, `P1 from its own starts ${p1.cost.total} vs V(AP) ${vAp}`);

    // Parked at the best placement, the team costs what the placement said.
    before = await shownSeq(page);
    await page.evaluate((h) => {
      location.hash = h;
    }, zLink({ ...FLOW, actuators: [{ ...FLOW.actuators[0], start: where }] }).slice(1));
    await waitForResult(page, before, TWO_D_TIMEOUT);
    const there = Number(await page.getAttribute('#parked', 'data-value'));
    assert.ok(Math.abs(there - best) <= 1e-12 * best, `parked at ${where}: ${there} vs the placement's ${best}`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test("a repeated λ_max is named: P1 takes the library's vector of the eigenspace, and costs what the native P1 gives at it", async (t) => {
  const { page, context, problems } = await opened(STILL);
  try {
    const seq = await seqShown(page);
    await panelDone(page, 'compare-known', seq);
    const vP1 = await value(page, 'known-v-p1');
    const vAp = await total(page);
    assert.equal(await page.getAttribute('#known-eigenspace', 'data-multiplicity'), '2');
    const note = await page.textContent('#known-eigenspace');
    t.diagnostic(note);
    assert.ok(await page.isVisible('#known-eigenspace'));
    assert.match(note, /^λ_max is repeated here: the top 2 eigenvalues of S_N\(0\) \([\d.]+, [\d.]+\)/);
    await page.locator('#compare-known').screenshot({ path: `${ARTIFACTS}/compare2d-known-repeated-1280x800.png` });
    assert.match(note, /P1 was solved at z₀ = a_IC times the eigen-solver's first unit eigenvector of the top eigenspace \(dimension 2; largest-magnitude entry positive\); every unit vector of that eigenspace is a worst case\.$/);

    // That vector, copied into the editor, solved natively as P1.
    const before = await shownSeq(page);
    await page.click('#use-worst');
    await waitForResult(page, before, TWO_D_TIMEOUT);
    const coefficients = numbers(await page.inputValue('#ic-values'));
    assert.equal(coefficients.length, 9);
    const p1 = await native(['solve', '--known-ic'], JSON.stringify({ ...STILL, initial_condition: { coefficients } }));
    const rel = Math.abs(vP1 - p1.cost.total) / p1.cost.total;
    t.diagnostic(`panel V(P1) ${vP1}, native P1 at the page's worst case ${p1.cost.total} (${rel.toExponential(2)} relative)`);
    assert.ok(rel <= 1e-8, `V(P1) ${vP1} vs native ${p1.cost.total}`);
    assert.ok(p1.cost.total < vAp, `P1 from its own starts ${p1.cost.total} vs V(AP) ${vAp}`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a z₀ painted on the square (mouse, finger, keyboard) is projected and solved; scaled to a_IC, AP\'s guidance on it is within λmax‖Z₀‖² + J_m ≤ V(AP)', async (t) => {
  const { page, context, problems } = await opened(FLOW);
  try {
    const seq = await seqShown(page);
    // The panel above grows when its comparison lands, which moves the paint canvas.
    await panelDone(page, 'compare-known', seq);
    assert.equal(await page.isVisible('#paint'), false);
    assert.equal(await page.isVisible('#paint-square'), true);
    assert.equal(await page.textContent('#compare-paint [data-shape="sine"]'), 'sin πx sin πy');
    assert.equal(await page.getAttribute('#compare-paint', 'data-state'), 'waiting');
    // Where the point (x, y) of the square is on the screen now.
    const at = async (x, y) => {
      await page.locator('#paint-square').scrollIntoViewIfNeeded();
      const box = await page.locator('#paint-square').boundingBox();
      const [left, top, side] = (await page.getAttribute('#paint-square', 'data-square')).split(',').map(Number);
      return { x: box.x + left + x * side, y: box.y + top + (1 - y) * side };
    };
    const version = async () => Number((await page.getAttribute('#compare-paint', 'data-version')) ?? -1);

    // A mouse stroke from (0.3, 0.3) to (0.7, 0.7), in a few moves.
    let p = await at(0.3, 0.3);
    await page.mouse.move(p.x, p.y);
    await page.mouse.down();
    for (const s of [0.4, 0.55, 0.7]) {
      p = await at(s, s);
      await page.mouse.move(p.x, p.y);
    }
    await page.mouse.up();
    await panelDone(page, 'compare-paint', seq, { version: -1 });
    const stroke = await version();
    const strokeNorm = await value(page, 'paint-norm');
    assert.ok(strokeNorm > 0.1, `‖Z₀‖ of the stroke ${strokeNorm}`);
    // (P1 no worse than AP's guidance holds by construction: P1 also starts there. What can
    // fail: AP's guidance costs at most the Rayleigh bound λmax‖Z₀‖² + J_m.)
    assert.ok((await value(page, 'paint-ap-cost')) <= (await value(page, 'paint-bound')) * (1 + 1e-12), "AP's guidance above λmax‖Z₀‖² + J_m");

    // Scaled to ‖Z₀‖ = a_IC (= 1 here), Proposition 1: V(P1) ≤ V(AP).
    await page.click('#paint-scale');
    await panelDone(page, 'compare-paint', seq, { version: stroke });
    const norm = await value(page, 'paint-norm');
    const vP1 = await value(page, 'paint-v-p1');
    const apCost = await value(page, 'paint-ap-cost');
    const bound = await value(page, 'paint-bound');
    const vAp = await total(page);
    t.diagnostic(`painted z₀ scaled: ‖Z₀‖ ${norm}, V(P1) ${vP1}, AP's guidance ${apCost}, bound ${bound}, V(AP) ${vAp}`);
    assert.ok(Math.abs(norm - 1) <= 1e-12, `‖Z₀‖ = ${norm}`);
    // V(P1) ≤ AP's guidance by construction (P1 starts there); the two bounds can fail.
    assert.ok(apCost <= bound * (1 + 1e-12) && bound <= vAp * (1 + 1e-9), `${apCost} ≤ ${bound} ≤ V(AP) ${vAp}`);
    assert.match(await page.textContent('#paint-bound'), /≤ V\(AP\) = [\d.]+, as ‖Z₀‖ ≤ a_IC$/);
    await nextFrames(page);
    for (const id of ['paint-square', 'paint-projected', 'paint-plot']) {
      const c = await ink(page, id);
      t.diagnostic(`#${id}: ${(100 * c.fraction).toFixed(1)} % ink, ${c.colours} colours`);
      assert.ok(c.fraction > 0.004, `#${id}: ${JSON.stringify(c)}`);
    }
    assert.ok((await ink(page, 'paint-square')).fraction > 0.9, 'the painting fills its square');
    for (const [w, h] of [
      [1280, 800],
      [390, 844],
    ]) {
      await page.setViewportSize({ width: w, height: h });
      await nextFrames(page);
      await page.locator('#compare-paint').screenshot({ path: `${ARTIFACTS}/compare2d-paint-${w}x${h}.png` });
    }
    await page.setViewportSize({ width: 1280, height: 800 });

    // A finger stroke with Subtract on takes z₀ away where it passes: the norm falls.
    await page.click('#paint-subtract');
    assert.equal(await page.getAttribute('#paint-subtract', 'aria-pressed'), 'true');
    const scaled = await version();
    const cdp = await context.newCDPSession(page);
    await cdp.send('Emulation.setTouchEmulationEnabled', { enabled: true, maxTouchPoints: 1 });
    const touch = (type, q) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: q ? [{ x: q.x, y: q.y }] : [] });
    await touch('touchStart', await at(0.45, 0.45));
    for (const s of [0.5, 0.55]) await touch('touchMove', await at(s, s));
    await touch('touchEnd');
    await panelDone(page, 'compare-paint', seq, { version: scaled });
    const erased = await value(page, 'paint-norm');
    assert.ok(erased < norm, `‖Z₀‖ after the subtracting stroke ${erased} vs ${norm}`);
    await page.click('#paint-subtract');

    // The keyboard: the arrows move the brush, Enter adds a bump there.
    const touched = await version();
    await page.focus('#paint-square');
    await page.keyboard.press('ArrowLeft');
    await page.keyboard.press('Shift+ArrowDown');
    await page.keyboard.press('Enter');
    await panelDone(page, 'compare-paint', seq, { version: touched });
    assert.notEqual(await value(page, 'paint-norm'), erased);

    // The projection the panel solved, in the editor: the native P1 gives the editor's cost.
    // (The panel's P1 is no worse by construction: it has the same starts and AP's guidance.)
    const panelP1 = await value(page, 'paint-v-p1');
    const before = await shownSeq(page);
    await page.click('#paint-to-editor');
    await waitForResult(page, before, TWO_D_TIMEOUT);
    const coefficients = numbers(await page.inputValue('#ic-values'));
    assert.equal(coefficients.length, 9);
    const p1 = await native(['solve', '--known-ic'], JSON.stringify({ ...FLOW, initial_condition: { coefficients } }));
    const editorP1 = await total(page);
    t.diagnostic(`painted z₀ in the editor: page P1 ${editorP1}, native ${p1.cost.total}, panel ${panelP1}`);
    assert.ok(Math.abs(editorP1 - p1.cost.total) <= 1e-8 * p1.cost.total, `page P1 ${editorP1} vs native ${p1.cost.total}`);

    // Back on the interval: the curve is the surface again, with its own shapes.
    const back = await shownSeq(page);
    await page.evaluate((h) => {
      location.hash = h;
    }, zLink({ intervals: 10 }).slice(1));
    await waitForResult(page, back, TWO_D_TIMEOUT);
    await page.waitForFunction(() => !document.getElementById('paint').hidden);
    assert.equal(await page.isVisible('#paint-square'), false);
    assert.equal(await page.textContent('#compare-paint [data-shape="sine"]'), 'sin πx');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
