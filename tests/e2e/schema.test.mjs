// The page has no copy of the scenario format: a field added to the library's field table
// (src/schema.rs) reaches the editor, the share link, the JSON box and the About panel with no
// change to www/. The wasm package is built with the `probe-field` feature, which adds
// `actuators[i].probe` to the table and to the Actuator struct and nothing else, and served
// with an unchanged copy of www/.
//
//   node --test tests/e2e/schema.test.mjs     (builds its own package into target/probe-www)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { cpSync, mkdirSync, rmSync } from 'node:fs';
import { inflateRawSync } from 'node:zlib';
import { NATIVE_TIMEOUT, ROOT, openPage, solved, useBrowser, waitForResult, shownSeq } from './harness.mjs';

const OUT = `${ROOT}target/probe-www`;

// www/ without its package, and the package built with the probe field.
async function prepare() {
  rmSync(OUT, { recursive: true, force: true });
  mkdirSync(OUT, { recursive: true });
  cpSync(`${ROOT}www`, OUT, { recursive: true, filter: (src) => !src.startsWith(`${ROOT}www/pkg`) });
  const build = `source scripts/env.sh && wasm_env wasm-pack build --target web --release --out-dir "${OUT}/pkg" --no-typescript -- --features probe-field`;
  await new Promise((resolve, reject) => {
    execFile('bash', ['-c', build], { cwd: ROOT, timeout: NATIVE_TIMEOUT, maxBuffer: 1 << 26 }, (error, _stdout, stderr) => {
      if (error) reject(new Error(`the probe build failed: ${error.message}\n${stderr}`));
      else resolve();
    });
  });
  return OUT;
}

useBrowser({ prepare });

// The scenario JSON in a #z= link.
const linkScenario = (hash) => JSON.parse(inflateRawSync(Buffer.from(/z=([\w-]+)/.exec(hash)[1], 'base64url')).toString('utf8'));

test('a field added only to the library table appears in the editor, the link, the JSON box and the About panel', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const input = page.locator('#f-actuators-0-probe');
    assert.equal(await input.getAttribute('placeholder'), '0.25', 'the default from the table');
    assert.equal(await input.inputValue(), '0.25');
    assert.match(await page.textContent('label[for="f-actuators-0-probe"]'), /probe \(test field\)/);

    const rows = await page.locator('#about-parameters tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
    const probe = rows.find((r) => r[1] === 'actuators[i].probe');
    assert.ok(probe, 'the About panel lists the field');
    assert.deepEqual(probe.slice(3), ['0.25', '[0, 1]']);

    // An edit of the field is validated by the library, linked and shown in the JSON box.
    const before = await shownSeq(page);
    await input.fill('0.75');
    await waitForResult(page, before);
    const hash = await page.evaluate(() => location.hash);
    assert.deepEqual(linkScenario(hash).actuators, [{ probe: 0.75 }]);
    assert.deepEqual(JSON.parse(await page.inputValue('#scenario-json')).actuators, [{ probe: 0.75 }]);

    // Out of its range, the library's message names it next to the field.
    await input.fill('2');
    await page.waitForFunction(() => document.body.dataset.state === 'invalid' && !document.body.hasAttribute('data-pending'));
    assert.equal(await page.textContent('#f-actuators-0-probe-error'), 'actuators[0].probe: got 2; allowed: a number in [0, 1]');

    // The link opens the edit again.
    const other = await openPage({ path: hash });
    try {
      await solved(other.page);
      assert.equal(await other.page.inputValue('#f-actuators-0-probe'), '0.75');
      assert.deepEqual(other.problems, []);
    } finally {
      await other.context.close();
    }
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
