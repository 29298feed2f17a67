// Export and import (www/exports.js): each export parses back to what the page shows — the
// CSV to the closed loop row for row, the JSON to the shown costs in the CLI's `solve` shape,
// every view's PNG to its canvas — the native CLI's `simulate` and `solve` read the JSON, an
// exported file imported by the picker or a drop restores its scenario and cost, and a bad
// file is refused by name with the page unchanged. Any console error fails a test.
//
//   node --test tests/e2e/exports.test.mjs   (needs www/pkg; runs the native CLI through cargo)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { nextFrames, openPage, runCli, shownSeq, solved, state, total, useBrowser, waitForResult } from './harness.mjs';

useBrowser();

const link = (scenario, p1 = false) => `#j=${Buffer.from(JSON.stringify(scenario)).toString('base64url')}${p1 ? '&p1' : ''}`;
const TWO_ACTUATORS = link({ actuators: [{ start: 0.3 }, { start: 0.7 }] });
const KNOWN_Z0 = link({ initial_condition: { coefficients: [1, ...Array(13).fill(0)] } }, true);

// One page with two actuators (so the CSV has u1, u2, xi1, xi2) at devicePixelRatio 2 (so a
// PNG's size is the backing store's, not the CSS size), shared by the tests that leave it as
// it is; the import test opens its own. Opened by the first test that asks (top-level hooks
// of a file do not wait for each other), closed with the browser.
let opening = null;
function sharedPage() {
  opening ??= openPage({ path: TWO_ACTUATORS, deviceScaleFactor: 2, acceptDownloads: true }).then(async (opened) => {
    await solved(opened.page);
    return opened;
  });
  return opening;
}

/** Clicks `selector` and returns the download: {name, bytes}. */
async function downloadOf(page, selector) {
  const [download] = await Promise.all([page.waitForEvent('download'), page.click(selector)]);
  return { name: download.suggestedFilename(), bytes: readFileSync(await download.path()) };
}
const exportedJson = async (page) => JSON.parse((await downloadOf(page, '#export-json')).bytes.toString('utf8'));

/** A CSV with a header as {header, columns: name -> numbers}. */
function parseCsv(text) {
  assert.ok(text.endsWith('\n'), 'the CSV ends with a newline');
  const [head, ...lines] = text.trimEnd().split('\n');
  const header = head.split(',');
  const rows = lines.map((line) => line.split(',').map(Number));
  for (const [j, row] of rows.entries()) assert.equal(row.length, header.length, `row ${j + 1} has ${row.length} cells`);
  return { header, columns: Object.fromEntries(header.map((name, i) => [name, rows.map((r) => r[i])])) };
}

const value = async (page, id) => Number(await page.getAttribute(`#${id}`, 'data-value'));

// Values within `rel` of the larger magnitude in the column (final norms and controls are
// far smaller than the first).
function assertClose(got, want, rel, what) {
  assert.equal(got.length, want.length, `${what}: ${got.length} values, want ${want.length}`);
  const size = Math.max(...want.map(Math.abs), 1e-300);
  const worst = Math.max(...got.map((g, j) => Math.abs(g - want[j]) / size));
  assert.ok(worst <= rel, `${what}: differs by ${worst.toExponential(2)} of its largest value`);
}

// The page as a failed import must leave it.
const snapshot = async (page) => ({
  state: await state(page),
  pending: await page.evaluate(() => document.body.hasAttribute('data-pending')),
  total: await page.getAttribute('#cost-total', 'data-value'),
  seq: await page.getAttribute('#cost-total', 'data-seq'),
  scenario: await page.inputValue('#scenario-json'),
  hash: await page.evaluate(() => location.hash),
  knownIc: await page.isChecked('#known-ic'),
});

/** Dispatches drag events (`types`, in order) carrying files, each {name, text} or {name, size} of zeros. */
function dragFiles(page, types, files) {
  return page.evaluate(
    ({ types: events, files: list }) => {
      const dt = new DataTransfer();
      for (const f of list) dt.items.add(new File([f.text ?? new Uint8Array(f.size)], f.name, { type: 'application/json' }));
      for (const type of events) document.body.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
    },
    { types, files },
  );
}
/** Drops files on the page as a user would. */
const dropFiles = (page, files) => dragFiles(page, ['dragenter', 'dragover', 'drop'], files);

test('the CSV is the shown closed loop row for row (t, norm, u, xi) and the JSON holds the shown costs', async () => {
  const { page, problems } = await sharedPage();
  const csv = await downloadOf(page, '#export-csv');
  assert.equal(csv.name, 'diffusion-guidance-closed-loop.csv');
  const { header, columns } = parseCsv(csv.bytes.toString('utf8'));
  assert.deepEqual(header, ['t', 'norm', 'u1', 'u2', 'xi1', 'xi2']);

  const json = await downloadOf(page, '#export-json');
  assert.equal(json.name, 'diffusion-guidance-result.json');
  const r = JSON.parse(json.bytes.toString('utf8'));
  assert.equal(r.cost.total, await total(page), 'J is the shown #cost-total');
  assert.equal(r.cost.pde, await value(page, 'cost-pde'));
  assert.equal(r.cost.mobility, await value(page, 'cost-mobility'));
  assert.equal(r.lambda_max, await value(page, 'lambda-max'));
  assert.equal(r.eigen_gap, await value(page, 'eigen-gap'));
  assert.equal(r.problem, 'AP');
  assert.ok((await page.textContent('#best-start')).startsWith(r.start), 'start is the shown best start');
  assert.deepEqual(
    r.scenario.actuators.map((a) => a.start),
    [0.3, 0.7],
  );
  const rows = await page.$$eval('#runs tbody tr', (trs) => trs.map((tr) => [...tr.cells].map((td) => td.textContent)));
  assert.deepEqual(
    r.runs.map((run) => [run.start, String(run.iterations)]),
    rows.map(([start, , iterations]) => [start, iterations]),
    'runs are the shown "Every start" table',
  );
  assert.equal(r.minima[0].cost.total, r.cost.total, 'the best minimum comes first (its cost split, as the CLI writes it)');
  assert.ok(r.minima[0].starts_with_equal_cost.includes(r.start));

  // The page's closed loop again, from the JSON's guidance, in the page's own wasm: the shown
  // closed-loop check (#closed-loop) comes out equal, so this is the simulation that was shown.
  const sim = await page.evaluate(async (result) => {
    const wasm = await import(new URL('pkg/diffusion_guidance.js', location.href));
    await wasm.default();
    const { simulation: s } = wasm.closedLoopOf(JSON.stringify(result.scenario), false, Float64Array.from(result.guidance.flat()), Float64Array.from(result.worst_case_ic), 101, 2);
    return { ...s, check: Math.abs(s.cost - s.predicted_cost) / Math.abs(s.predicted_cost) };
  }, r);
  assert.equal(sim.check, await value(page, 'closed-loop'), 'the simulation shown');
  assert.deepEqual(columns.t, sim.times);
  assert.deepEqual(columns.norm, sim.norms);
  for (const i of [0, 1]) {
    assert.deepEqual(columns[`u${i + 1}`], sim.controls.map((u) => u[i]));
    assert.deepEqual(columns[`xi${i + 1}`], sim.positions.map((x) => x[i]));
  }
  assert.ok(Math.abs(columns.norm[0] - 1) < 1e-12, `‖Z(0)‖ = a_IC = 1 for AP's worst case (got ${columns.norm[0]})`);
  assert.equal(columns.t.at(-1), r.scenario.horizon);
  assert.deepEqual(problems, []);
});

test('in 2D the CSV has an x and a y column per actuator (xi1x, xi1y, …), holding the closed loop\'s positions', async () => {
  const square = link({ dimension: 2, modes: 2, intervals: 6, actuators: [{ start: [0.3, 0.4], half_width: 0.1 }, { start: [0.7, 0.6], half_width: 0.1 }] });
  const { page, context, problems } = await openPage({ path: square, acceptDownloads: true });
  try {
    await solved(page);
    const { header, columns } = parseCsv((await downloadOf(page, '#export-csv')).bytes.toString('utf8'));
    assert.deepEqual(header, ['t', 'norm', 'u1', 'u2', 'xi1x', 'xi1y', 'xi2x', 'xi2y']);
    // The closed loop of the exported guidance, simulated again in the page's own wasm: each
    // row's positions are its (x, y) per actuator, in that order.
    const r = await exportedJson(page);
    const sim = await page.evaluate(async (result) => {
      const wasm = await import(new URL('pkg/diffusion_guidance.js', location.href));
      await wasm.default();
      return wasm.closedLoopOf(JSON.stringify(result.scenario), false, Float64Array.from(result.guidance.flat()), Float64Array.from(result.worst_case_ic), 2, 2).simulation;
    }, r);
    assert.equal(sim.positions[0].length, 4, 'two positions per actuator');
    assert.deepEqual(columns.t, sim.times);
    for (const [c, name] of ['xi1x', 'xi1y', 'xi2x', 'xi2y'].entries()) {
      assert.deepEqual(columns[name], sim.positions.map((x) => x[c]), name);
    }
    // The first row is the starts; the last row's positions are the result's final ones.
    assert.deepEqual([0, 1, 2, 3].map((c) => columns[header[4 + c]][0]), [0.3, 0.4, 0.7, 0.6]);
    const last = [0, 1, 2, 3].map((c) => columns[header[4 + c]].at(-1));
    for (const [c, x] of r.trajectory.at(-1).entries()) assert.ok(Math.abs(last[c] - x) <= 1e-12, `${header[4 + c]} at t_f: ${last[c]} against the result's ${x}`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('every chart has a PNG button whose file is the canvas at its backing-store size on an opaque panel colour', async (t) => {
  const { page, problems } = await sharedPage();
  await nextFrames(page);
  const all = await page.$$eval('canvas.chart', (cs) =>
    cs.map((c) => ({ id: c.id, hidden: c.hidden, width: c.width, height: c.height, cssWidth: c.clientWidth, panel: getComputedStyle(c.closest('.panel')).backgroundColor })),
  );
  // The charts of the other dimension (the square's paint surface in 1D) are hidden, and so are their buttons.
  const canvases = all.filter((c) => !c.hidden);
  for (const c of all.filter((x) => x.hidden)) assert.equal(await page.isVisible(`button.png[data-canvas="${c.id}"]`), false, `#${c.id} is hidden, and its PNG button`);
  assert.ok(canvases.length >= 5, `${canvases.length} charts`);
  for (const c of canvases) {
    assert.equal(await page.locator(`button.png[data-canvas="${c.id}"]`).count(), 1, `one PNG button for #${c.id}`);
    const png = await downloadOf(page, `button.png[data-canvas="${c.id}"]`);
    assert.equal(png.name, `diffusion-guidance-${c.id}.png`);
    assert.deepEqual([...png.bytes.subarray(0, 8)], [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a], `${png.name}: PNG signature`);
    assert.equal(png.bytes.toString('latin1', 12, 16), 'IHDR');
    const size = [png.bytes.readUInt32BE(16), png.bytes.readUInt32BE(20)];
    assert.deepEqual(size, [c.width, c.height], `${png.name}: IHDR size is #${c.id}'s backing store`);
    assert.equal(c.width, Math.round(c.cssWidth * 2), `#${c.id} is drawn at devicePixelRatio 2`);

    // Decoded by the browser: no pixel is transparent, and the commonest colour is the panel's.
    const seen = await page.evaluate(async (b64) => {
      const bytes = Uint8Array.from(atob(b64), (ch) => ch.charCodeAt(0));
      const bitmap = await createImageBitmap(new Blob([bytes], { type: 'image/png' }));
      const ctx = new OffscreenCanvas(bitmap.width, bitmap.height).getContext('2d');
      ctx.drawImage(bitmap, 0, 0);
      const data = ctx.getImageData(0, 0, bitmap.width, bitmap.height).data;
      let minAlpha = 255;
      const counts = new Map();
      for (let i = 0; i < data.length; i += 4) {
        minAlpha = Math.min(minAlpha, data[i + 3]);
        const key = `rgb(${data[i]}, ${data[i + 1]}, ${data[i + 2]})`;
        counts.set(key, (counts.get(key) ?? 0) + 1);
      }
      const [commonest] = [...counts].reduce((a, b) => (b[1] > a[1] ? b : a));
      return { minAlpha, commonest };
    }, png.bytes.toString('base64'));
    t.diagnostic(`${png.name}: ${size.join('×')}, ${png.bytes.length} bytes, background ${seen.commonest}`);
    assert.equal(seen.minAlpha, 255, `${png.name} is opaque`);
    assert.equal(seen.commonest, c.panel, `${png.name}'s background is the panel colour`);
  }
  assert.deepEqual(problems, []);
});

test("the CLI's simulate and solve accept the exported JSON and reproduce the shown ‖Z‖ to 1e-9 and cost to 1e-8", async (t) => {
  const { page, problems } = await sharedPage();
  const exported = await exportedJson(page);
  const csv = parseCsv((await downloadOf(page, '#export-csv')).bytes.toString('utf8'));
  const dir = mkdtempSync(join(tmpdir(), 'dg-exports-'));
  try {
    const file = join(dir, 'exported.json');
    writeFileSync(file, JSON.stringify(exported));
    // The page's CSV columns are the first of the CLI's, by name: one reader takes both.
    const native = parseCsv(await runCli(['simulate', file]));
    assert.deepEqual(native.header.slice(0, csv.header.length), csv.header);
    assertClose(native.columns.t, csv.columns.t, 1e-12, 't');
    for (const name of csv.header.slice(1)) assertClose(native.columns[name], csv.columns[name], 1e-9, name);

    const out = join(dir, 'solved.json');
    await runCli(['solve', file, '--out', out]);
    const solved = JSON.parse(readFileSync(out, 'utf8'));
    // Native and wasm arithmetic differ in the last bits, so the two optimisers take slightly
    // different paths and their stopping rule (a cost change ≤ 1e-10·(1 + J)) may end them a
    // few iterations apart on the flat tail: a few 1e-9 of J with two actuators (the paper's
    // one-actuator example agrees to 1e-9, page.test.mjs).
    const rel = Math.abs(solved.cost.total - exported.cost.total) / exported.cost.total;
    t.diagnostic(`native J ${solved.cost.total}, page J ${exported.cost.total}, relative difference ${rel.toExponential(2)}`);
    assert.ok(rel <= 1e-8, `native solve J ${solved.cost.total} vs the page's ${exported.cost.total}`);
    assert.deepEqual(exported.scenario, solved.scenario, 'the export holds the complete scenario');
    // The CLI's result shape, plus the page's own `explorer` key.
    assert.deepEqual(Object.keys(exported).sort(), [...Object.keys(solved), 'explorer'].sort());
    assert.deepEqual(Object.keys(exported.minima[0]).sort(), Object.keys(solved.minima[0]).sort());
    assert.deepEqual(Object.keys(exported.runs[0]).sort(), Object.keys(solved.runs[0]).sort());
    assert.deepEqual(
      exported.runs.map((r) => r.start),
      solved.runs.map((r) => r.start),
    );
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  assert.deepEqual(problems, []);
});

test('a bad file (not JSON, too large, wrong shape, invalid field, P1 without z₀) is refused by name and the page keeps its scenario and result', async () => {
  const { page, problems } = await sharedPage();
  const exported = await exportedJson(page);
  const before = await snapshot(page);
  const imports = async () => Number((await page.getAttribute('#export-status', 'data-imports')) ?? 0);
  const first = await imports();
  const invalidField = structuredClone(exported);
  invalidField.scenario.actuators[1].half_width = 0;
  const { initial_condition: _, ...noZ0 } = exported.scenario;
  const cases = [
    { name: 'notes.json', text: 'modes = 14', says: 'notes.json: scenario is not valid JSON' },
    { name: 'list.json', text: '[1, 2]', says: 'list.json: scenario: got a list of 2 values; allowed: a JSON object' },
    { name: 'modes.json', text: '{"modes": 0}', says: 'modes.json: modes: got 0; allowed: a whole number in [1, 64]' },
    { name: 'result.json', text: JSON.stringify(invalidField), says: 'result.json: scenario.actuators[1].half_width: got 0; allowed:' },
    { name: 'p1.json', text: JSON.stringify({ ...exported, problem: 'P1', scenario: noZ0 }), says: 'p1.json: scenario.initial_condition: is missing; allowed: coefficients or samples, required for P1' },
    { name: 'shape.json', text: JSON.stringify({ ...exported, scenario: [] }), says: 'shape.json: scenario: got a list of 0 values; allowed: a JSON object' },
    { name: 'huge.json', size: (8 << 20) + 1, says: 'huge.json: it is 8.0 MiB; the limit is 8.0 MiB', drop: true },
    { name: 'two', files: [{ name: 'a.json', text: '{}' }, { name: 'b.json', text: '{}' }], says: '2 files: drop one scenario or result JSON at a time' },
  ];
  for (const [i, c] of cases.entries()) {
    if (c.files) await dropFiles(page, c.files);
    else if (c.drop) await dropFiles(page, [c]);
    else await page.setInputFiles('#import-file', { name: c.name, mimeType: 'application/json', buffer: Buffer.from(c.text) });
    // This import has ended (the page counts them), and how: a refused one loads nothing.
    const ended = await (
      await page.waitForFunction(
        (n) => {
          const s = document.getElementById('export-status').dataset;
          return Number(s.imports ?? 0) >= n && { imports: Number(s.imports), outcome: s.import, banner: document.getElementById('banner-text').textContent };
        },
        first + i + 1,
        { timeout: 30_000 },
      )
    ).jsonValue();
    assert.deepEqual([ended.imports, ended.outcome], [first + i + 1, 'refused'], `${c.name}: ${ended.banner}`);
    assert.ok(ended.banner.startsWith(`Not imported: ${c.says}`) && ended.banner.endsWith('. The scenario and result shown are kept.'), ended.banner);
    assert.equal(await page.isVisible('#banner'), true, `${c.name}: the banner shows`);
    assert.deepEqual(await snapshot(page), before, `${c.name}: the page is unchanged, no solve due`);
  }
  await page.click('#banner-close');
  assert.deepEqual(problems, []);
});

test('an exported JSON imported by the file picker or dropped on the page restores its scenario and cost (AP, P1, the AP half of a compare result)', async () => {
  const fromShared = await exportedJson((await sharedPage()).page);
  const { page, context, problems } = await openPage({ path: KNOWN_Z0, acceptDownloads: true });
  const dir = mkdtempSync(join(tmpdir(), 'dg-exports-'));
  try {
    await solved(page);
    const p1 = await exportedJson(page);
    assert.equal(p1.problem, 'P1');
    assert.deepEqual(p1.scenario.initial_condition, { coefficients: [1, ...Array(13).fill(0)] });
    // A P1 result is simulated from its scenario's initial condition, as on the page.
    const file = join(dir, 'p1.json');
    writeFileSync(file, JSON.stringify(p1));
    const native = parseCsv(await runCli(['simulate', file]));
    const shown = parseCsv((await downloadOf(page, '#export-csv')).bytes.toString('utf8'));
    assertClose(native.columns.norm, shown.columns.norm, 1e-9, 'P1 norm');

    // The picker: the two-actuator AP result of the shared page.
    let before = await shownSeq(page);
    await page.setInputFiles('#import-file', { name: 'two-actuators.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(fromShared)) });
    await waitForResult(page, before);
    assert.equal(await total(page), fromShared.cost.total, 'the picked file’s cost');
    assert.equal(await page.isChecked('#known-ic'), false, 'an AP result is solved as AP');
    assert.deepEqual((await exportedJson(page)).scenario, fromShared.scenario);
    assert.equal(await page.textContent('#export-status'), `Imported two-actuators.json (an AP result): re-solved to the file's cost, J = ${fromShared.cost.total.toPrecision(10)}.`);

    // The drop highlight follows the drag.
    const dragging = () => page.evaluate(() => 'dropping' in document.body.dataset && getComputedStyle(document.body, '::after').content);
    const dragged = [{ name: 'x.json', text: '{}' }];
    await dragFiles(page, ['dragenter', 'dragover'], dragged);
    assert.equal(await dragging(), '"Drop a scenario or result JSON to import it"');
    await dragFiles(page, ['dragleave'], dragged);
    assert.equal(await dragging(), false, 'the highlight goes when the drag leaves');

    // A drop: the P1 result exported above.
    before = await shownSeq(page);
    await dropFiles(page, [{ name: 'p1.json', text: JSON.stringify(p1) }]);
    await waitForResult(page, before);
    assert.equal(await total(page), p1.cost.total, 'the dropped file’s cost');
    assert.equal(await page.isChecked('#known-ic'), true, 'a P1 result is solved as P1');
    assert.deepEqual((await exportedJson(page)).scenario, p1.scenario);
    assert.equal(await page.evaluate(() => 'dropping' in document.body.dataset), false);

    // A compare result {ap, p1}: its AP half.
    before = await shownSeq(page);
    await dropFiles(page, [{ name: 'compare.json', text: JSON.stringify({ scenario: fromShared.scenario, ap: fromShared, p1 }) }]);
    await waitForResult(page, before);
    assert.equal(await total(page), fromShared.cost.total);
    assert.equal(await page.isChecked('#known-ic'), false);
    assert.match(await page.textContent('#export-status'), /^Imported compare\.json \(the AP half of a compare result\): re-solved to the file's cost/);
    assert.deepEqual(problems, []);
  } finally {
    rmSync(dir, { recursive: true, force: true });
    await context.close();
  }
});
