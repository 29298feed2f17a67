// The page in headless Chromium: loads with no errors, auto-solves the paper's example,
// reports progress, cancels, and shows a scenario error naming the field.
//
//   node --test tests/e2e/        (needs www/pkg from scripts/build.sh)

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, mkdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));
const ARTIFACTS = `${ROOT}artifacts`;
const SOLVE_TIMEOUT = 180_000; // a default multistart takes seconds; CI machines are slow and busy

let server;
let url;
let browser;

before(async () => {
  assert.ok(
    existsSync(`${ROOT}www/pkg/diffusion_guidance_bg.wasm`),
    'www/pkg is missing: run `bash scripts/build.sh` first',
  );
  ({ server, url } = await startServer({ port: 0 }));
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-background-networking',
      '--disable-component-update',
      '--no-first-run',
      '--disable-sync',
    ],
  });
  mkdirSync(ARTIFACTS, { recursive: true });
});

after(async () => {
  await browser?.close();
  await new Promise((resolve) => (server ? server.close(resolve) : resolve()));
});

// Opens the page and records every console error, uncaught exception, failed request and
// HTTP error, in the page and in its worker.
async function openPage(viewport = { width: 1280, height: 800 }) {
  const context = await browser.newContext({ viewport });
  const page = await context.newPage();
  const problems = [];
  const watchConsole = (where) => (msg) => {
    if (msg.type() === 'error') problems.push(`console error (${where}): ${msg.text()}`);
  };
  page.on('console', watchConsole('page'));
  page.on('worker', (worker) => worker.on('console', watchConsole('worker')));
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
  await page.goto(url);
  return { page, context, problems };
}

const state = (page) => page.locator('body').getAttribute('data-state');

// Waits until the page leaves `solving` (or `loading`) and checks it ended in `wanted`.
async function waitForState(page, wanted, timeout = SOLVE_TIMEOUT) {
  await page.waitForFunction(() => !['loading', 'solving'].includes(document.body.dataset.state), null, {
    timeout,
  });
  const ended = await state(page);
  assert.equal(ended, wanted, `the page ended in ${ended}: ${await page.textContent('#progress')}`);
}

// Significant digits of a decimal or exponent string: "0.5871611270" has 10.
const significantDigits = (text) =>
  text
    .replace(/e.*$/i, '')
    .replace(/[-+.]/g, '')
    .replace(/^0+/, '').length;

async function waitForReady(page) {
  await page.waitForFunction(() => /^Solver ready \(v\d+\.\d+\.\d+\)$/.test(document.getElementById('status').textContent), null, {
    timeout: 60_000,
  });
}

test('the page loads, auto-solves the paper example and shows a finite positive cost', async () => {
  const { page, context, problems } = await openPage();
  try {
    await waitForReady(page);
    await waitForState(page, 'done');
    const total = await page.textContent('#cost-total');
    const value = Number(total);
    assert.ok(Number.isFinite(value) && value > 0, `#cost-total is ${JSON.stringify(total)}`);
    assert.equal(significantDigits(total), 10, `#cost-total ${total} has ten significant digits`);
    for (const id of ['cost-pde', 'cost-mobility', 'lambda-max', 'eigen-gap']) {
      const text = await page.textContent(`#${id}`);
      assert.ok(Number.isFinite(Number(text)), `#${id} is ${JSON.stringify(text)}`);
    }
    const pde = Number(await page.textContent('#cost-pde'));
    const mobility = Number(await page.textContent('#cost-mobility'));
    assert.ok(Math.abs(pde + mobility - value) <= 1e-6 * value, `pde ${pde} + mobility ${mobility} != total ${value}`);
    assert.match(await page.textContent('#progress'), /^Done in /);

    await page.screenshot({ path: `${ARTIFACTS}/page-1280x800.png`, fullPage: true });
    await page.setViewportSize({ width: 390, height: 844 });
    const overflow = await page.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 0, `the page is ${overflow} px wider than a 390 px screen`);
    await page.screenshot({ path: `${ARTIFACTS}/page-390x844.png`, fullPage: true });
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a solve reports progress and Cancel stops it without a result', async () => {
  const { page, context, problems } = await openPage();
  try {
    await waitForReady(page);
    await waitForState(page, 'done'); // the auto-solve
    await page.click('#solve');
    await page.waitForFunction(() => Number(document.getElementById('progress').dataset.count) >= 3, null, {
      timeout: 60_000,
    });
    assert.equal(await state(page), 'solving', 'the solve finished before it could be cancelled');
    assert.match(await page.textContent('#progress'), /^Start \d+\/\d+ .* iteration \d+ · cost /);
    assert.equal(await page.textContent('#cost-total'), '—', 'a new solve clears the old result');
    assert.equal(await page.isEnabled('#cancel'), true);

    await page.click('#cancel');
    await waitForState(page, 'cancelled', 30_000);
    assert.match(await page.textContent('#progress'), /^Cancelled/);
    const count = await page.locator('#progress').getAttribute('data-count');
    await page.waitForTimeout(1500);
    assert.equal(await state(page), 'cancelled');
    assert.equal(await page.textContent('#cost-total'), '—', 'no result replaced the cancelled solve');
    assert.equal(await page.locator('#progress').getAttribute('data-count'), count, 'progress after the cancel');
    assert.equal(await page.isEnabled('#cancel'), false);
    assert.equal(await page.isEnabled('#solve'), true);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('an invalid scenario shows the error naming the field', async () => {
  const { page, context, problems } = await openPage();
  try {
    await waitForReady(page);
    await waitForState(page, 'done');
    await page.fill('#scenario', '{"modes": 0}');
    await page.click('#solve');
    await waitForState(page, 'error', 30_000);
    const text = await page.textContent('#progress');
    assert.match(text, /^Error: .*modes/, text);
    assert.equal(await page.textContent('#cost-total'), '—');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
