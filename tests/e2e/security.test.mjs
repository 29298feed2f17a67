// Hostile share links and pasted scenarios in headless Chromium: every one is refused with a
// message that says what was wrong (shown as text: markup in the input appears literally and
// creates no element), nothing runs (`window.__pwned` stays undefined), and the page goes on
// with the paper example (on opening) or the scenario it had (a link pasted into the open
// page). Also: the Content-Security-Policy is sent and enforced.
//
//   node --test tests/e2e/        (needs www/pkg from scripts/build.sh)
//
// Console policy: any console error or warning, in the page or a worker, fails a test, except
// in the CSP test, where exactly the violation reports the test provokes are expected.

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync } from 'node:fs';
import { deflateRawSync } from 'node:zlib';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));
const SOLVE_TIMEOUT = 180_000;

let server;
let url;
let browser;
let defaultCost = null;

before(async () => {
  assert.ok(existsSync(`${ROOT}www/pkg/diffusion_guidance_bg.wasm`), 'www/pkg is missing: run `bash scripts/build.sh` first');
  ({ server, url } = await startServer({ port: 0 }));
  browser = await chromium.launch({
    executablePath: '/usr/bin/chromium',
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run', '--disable-sync'],
  });
});

after(async () => {
  await browser?.close();
  await new Promise((resolve) => (server ? server.close(resolve) : resolve()));
});

// ---------------------------------------------------------------- links

const b64url = (buf) => Buffer.from(buf).toString('base64url');
const zLink = (text) => `#z=${b64url(deflateRawSync(Buffer.from(text)))}`;
const jLink = (text) => `#j=${b64url(Buffer.from(text))}`;

const IMG = '<img src=x onerror=window.__pwned=1>';
const SCRIPT = '<script>window.__pwned=1</script>';
const TOP = ['modes', 'intervals', 'diffusivity', 'horizon', 'state_weight', 'terminal_weight', 'ic_norm_squared'];
const ACTUATOR = [
  'start', 'half_width', 'gain', 'control_weight', 'drift', 'steering', 'guidance_weight',
  'position_weight', 'terminal_position_weight', 'target',
];

const valid = zLink('{"modes":10}');
const bombJson = `{"modes":10${' '.repeat(16 << 20)}}`; // 16 MiB inflated
const bomb = zLink(bombJson);

// Opened as the page's first address. `expect`: what the banner must contain (literally).
const OPENING = [
  { name: 'truncated z= payload', hash: valid.slice(0, 3 + 8), expect: 'The link was not loaded: its data is not valid compressed data' },
  { name: 'garbled base64', hash: '#z=@@@!!~~', expect: 'its data is not valid base64url' },
  { name: 'a javascript: URL as the payload', hash: '#z=javascript:window.__pwned=1', expect: 'its data is not valid base64url' },
  { name: 'valid base64 that is not deflate data', hash: `#z=${b64url(Buffer.from('not deflate at all, just text'))}`, expect: 'its data is not valid compressed data' },
  { name: 'j= that is not UTF-8', hash: `#j=${b64url(Buffer.from([0x7b, 0xff, 0xfe, 0x7d]))}`, expect: 'its scenario is not UTF-8 text' },
  { name: 'a hash without a scenario', hash: `#${encodeURIComponent(IMG)}`, expect: 'The link holds no scenario' },
  { name: 'version 2', hash: zLink('{"version":2}'), expect: 'version: got 2 (this is format version 1' },
  { name: 'a number out of range (1e999)', hash: zLink('{"modes":1e999}'), expect: 'number out of range' },
  { name: '"NaN" as a number', hash: zLink('{"horizon":"NaN"}'), expect: 'horizon: got the string "NaN"' },
  { name: '"Infinity" as a number', hash: jLink('{"diffusivity":"Infinity"}'), expect: 'diffusivity: got the string "Infinity"' },
  { name: '-1e999 in an actuator', hash: zLink('{"actuators":[{"start":-1e999}]}'), expect: 'number out of range' },
  { name: 'a huge sample array', hash: zLink(JSON.stringify({ initial_condition: { samples: Array(200_000).fill(0) } })), expect: 'initial_condition.samples: got 200000 values' },
  { name: 'a huge actuator list', hash: zLink(JSON.stringify({ actuators: Array(5000).fill({}) })), expect: 'actuators: got 5000 actuators' },
  { name: 'a payload over the 64 KiB cap', hash: `#j=${'A'.repeat(70_000)}`, expect: 'it is too long (69 KiB of link data; the limit is 64 KiB)' },
  { name: `a decompression bomb (${bomb.length} characters, 16 MiB inflated)`, hash: bomb, expect: 'its scenario is larger than 1024 KiB once decompressed' },
  { name: 'an unknown field named with an img tag', hash: zLink(`{"${IMG}":1}`), expect: `${IMG}: unknown field` },
  { name: 'an unknown field named with a script tag', hash: zLink(`{"${SCRIPT.replaceAll('/', '\\/')}":1}`), expect: `${SCRIPT}: unknown field` },
  { name: 'an unknown actuator field with markup', hash: zLink(JSON.stringify({ actuators: [{ [IMG]: 1 }] })), expect: `actuators[0].${IMG}: unknown field` },
  { name: 'deeply nested JSON', hash: jLink(`{"actuators":${'['.repeat(5000)}${']'.repeat(5000)}}`), expect: 'recursion limit exceeded' },
  { name: 'a javascript: URL as a value', hash: zLink('{"actuators":[{"start":"javascript:window.__pwned=1"}]}'), expect: 'actuators[0].start: got the string "javascript:window.__pwned=1"' },
  { name: 'a scenario that is a string of markup', hash: zLink(JSON.stringify(IMG)), expect: `scenario: got the string "${IMG}"` },
];

// Pasted into the address bar of the open page (a hashchange): markup in every field.
const PASTED = [
  ...TOP.map((k) => ({ name: k, json: { [k]: IMG }, expect: `${k}: got the string "${IMG}"` })),
  ...ACTUATOR.map((k) => ({ name: `actuators[0].${k}`, json: { actuators: [{ [k]: SCRIPT }] }, expect: `actuators[0].${k}: got the string "${SCRIPT}"` })),
  { name: 'version', json: { version: IMG }, expect: `version: got the string "${IMG}"` },
  { name: 'actuators', json: { actuators: IMG }, expect: `actuators: got the string "${IMG}"` },
  { name: 'actuators[0]', json: { actuators: [IMG] }, expect: `actuators[0]: got the string "${IMG}"` },
  { name: 'initial_condition', json: { initial_condition: IMG }, expect: `initial_condition: got the string "${IMG}"` },
  { name: 'initial_condition.<img>', json: { initial_condition: { [IMG]: [1] } }, expect: `initial_condition.${IMG}: unknown field` },
  { name: 'initial_condition.coefficients', json: { initial_condition: { coefficients: IMG } }, expect: `initial_condition.coefficients: got the string "${IMG}"` },
  { name: 'initial_condition.coefficients[0]', json: { initial_condition: { coefficients: [IMG, ...Array(13).fill(0)] } }, expect: 'initial_condition.coefficients' },
  { name: 'initial_condition.samples[1]', json: { initial_condition: { samples: [0, SCRIPT, 0] } }, expect: 'initial_condition.samples' },
  { name: 'an object for a number', json: { actuators: [{ start: { [IMG]: 1 } }] }, expect: 'actuators[0].start: got an object' },
];

// ---------------------------------------------------------------- helpers

// Opens the page and records every console error and warning, uncaught exception, failed
// request and HTTP error, in the page and in its workers.
async function openPage(hash = '') {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  const page = await context.newPage();
  const problems = [];
  const consoleMessages = [];
  const watch = (where) => (msg) => {
    if (msg.type() === 'error' || msg.type() === 'warning') consoleMessages.push(`console ${msg.type()} (${where}): ${msg.text()}`);
  };
  page.on('console', watch('page'));
  page.on('worker', (worker) => worker.on('console', watch('worker')));
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
  const response = await page.goto(url + hash);
  return { page, context, problems, consoleMessages, response };
}

async function waitForDone(page) {
  await page.waitForFunction(() => /^Solver ready/.test(document.getElementById('status').textContent), null, { timeout: 60_000 });
  await page.waitForFunction(() => !['loading', 'ready', 'solving'].includes(document.body.dataset.state), null, { timeout: SOLVE_TIMEOUT });
  const ended = await page.locator('body').getAttribute('data-state');
  assert.equal(ended, 'done', `the page ended in ${ended}: ${await page.textContent('#progress')}`);
}

const total = async (page) => Number(await page.getAttribute('#cost-total', 'data-value'));

// Nothing the input carried became markup or ran.
async function assertInert(page, label) {
  const found = await page.evaluate(() => ({
    pwned: typeof window.__pwned,
    imgX: document.querySelectorAll('img[src=x], img').length,
    scripts: [...document.querySelectorAll('script')].map((s) => s.getAttribute('src') ?? `inline: ${s.textContent}`),
    handlers: [...document.querySelectorAll('*')].filter((n) => [...n.attributes].some((a) => /^on/i.test(a.name))).length,
  }));
  assert.equal(found.pwned, 'undefined', `${label}: window.__pwned was set`);
  assert.equal(found.imgX, 0, `${label}: an img element was created`);
  assert.deepEqual(found.scripts, ['main.js'], `${label}: a script element was injected`);
  assert.equal(found.handlers, 0, `${label}: an element has an on… attribute`);
}

async function bannerText(page) {
  assert.equal(await page.locator('#banner').isVisible(), true, 'the banner is not shown');
  return page.evaluate(() => document.getElementById('banner-text').textContent);
}

// ---------------------------------------------------------------- tests

test('the page response carries the CSP header and the CSP is enforced on injected inline script', async () => {
  const { page, context, problems, consoleMessages, response } = await openPage();
  try {
    const csp = response.headers()['content-security-policy'];
    assert.ok(csp, 'no Content-Security-Policy header');
    const directives = Object.fromEntries(csp.split(';').map((d) => d.trim().split(/\s+/)).map(([k, ...v]) => [k, v]));
    assert.deepEqual(directives['script-src'], ["'self'", "'wasm-unsafe-eval'"]);
    assert.deepEqual(directives['default-src'], ["'self'"]);
    assert.deepEqual(directives['object-src'], ["'none'"]);
    assert.ok(!csp.includes('unsafe-inline') && !/https?:/.test(csp), `a weak CSP: ${csp}`);
    for (const [k, v] of Object.entries(directives)) {
      if (k !== 'script-src') assert.ok(!v.includes("'wasm-unsafe-eval'"), `'wasm-unsafe-eval' in ${k}`);
    }
    // The meta element holds the same policy less frame-ancestors (ignored in a meta element).
    const meta = await page.getAttribute('meta[http-equiv="Content-Security-Policy"]', 'content');
    assert.equal(meta, csp.split(';').map((d) => d.trim()).filter((d) => !d.startsWith('frame-ancestors')).join('; '));
    await waitForDone(page);

    // The test itself injects inline script, an inline handler and a javascript: URL.
    await page.evaluate(() => {
      const s = document.createElement('script');
      s.textContent = 'window.__pwned = "inline script"';
      document.body.append(s);
      const img = document.createElement('img');
      img.setAttribute('onerror', 'window.__pwned = "inline handler"');
      img.src = 'data:,not-an-image';
      document.body.append(img);
      const a = document.createElement('a');
      a.href = 'javascript:window.__pwned = "javascript: URL"';
      document.body.append(a);
      a.click();
    });
    await page.waitForTimeout(500);
    assert.equal(await page.evaluate(() => typeof window.__pwned), 'undefined', 'injected script ran');
    // (eval cannot be checked from here: code run through the DevTools protocol, as
    // page.evaluate is, is exempt from the page's CSP.)
    assert.deepEqual(problems, []);
    // Exactly the violations provoked here, reported by Chromium as console errors.
    assert.ok(consoleMessages.length >= 1, `expected the CSP violations in the console: ${consoleMessages.join('\n')}`);
    for (const m of consoleMessages) assert.match(m, /Content Security Policy/, `an unexpected console message: ${m}`);
  } finally {
    await context.close();
  }
});

test('the paper example for reference', async () => {
  const { page, context, problems, consoleMessages } = await openPage();
  try {
    await waitForDone(page);
    defaultCost = await total(page);
    assert.ok(Number.isFinite(defaultCost));
    assert.equal(await page.locator('#banner').isVisible(), false);
    assert.deepEqual([...problems, ...consoleMessages], []);
  } finally {
    await context.close();
  }
});

for (const c of OPENING) {
  test(`a link with ${c.name} is refused with a message, and the page shows the paper example`, async () => {
    assert.ok(defaultCost !== null, 'the reference test did not run');
    const { page, context, problems, consoleMessages } = await openPage(c.hash);
    try {
      await waitForDone(page);
      const text = await bannerText(page);
      assert.ok(text.includes(c.expect), `the banner says:\n${text}\nexpected it to contain:\n${c.expect}`);
      assert.ok(text.length < 2000, `the banner is ${text.length} characters long`);
      await assertInert(page, c.name);
      assert.equal(await total(page), defaultCost, 'the paper example is not what is shown');
      assert.equal(await page.evaluate(() => location.hash), '', 'the refused link is still in the address bar');
      assert.deepEqual([...problems, ...consoleMessages], []);
    } finally {
      await context.close();
    }
  });
}

test('links with markup in every field, pasted into the open page, are refused and the previous scenario stays', async () => {
  const start = zLink('{"intervals":40,"actuators":[{"start":0.3}]}');
  const { page, context, problems, consoleMessages } = await openPage(start);
  try {
    await waitForDone(page);
    const hash = await page.evaluate(() => location.hash);
    const cost = await total(page);
    assert.equal(await page.inputValue('#f-intervals'), '40');
    const cases = [
      ...PASTED.map((c) => ({ ...c, hash: zLink(JSON.stringify(c.json)) })),
      ...OPENING,
    ];
    for (const c of cases) {
      if (await page.locator('#banner').isVisible()) await page.click('#banner-close');
      await page.evaluate((h) => {
        location.hash = h;
      }, c.hash);
      await page.waitForFunction((want) => {
        const b = document.getElementById('banner');
        return !b.hidden && b.textContent.includes(want);
      }, c.expect, { timeout: 30_000 }).catch(async () => {
        assert.fail(`${c.name}: the banner says ${await page.textContent('#banner-text')}; expected ${c.expect}`);
      });
      const text = await bannerText(page);
      assert.ok(text.endsWith('Showing the previous scenario.'), `${c.name}: ${text}`);
      await page.waitForFunction((h) => location.hash === h && document.body.dataset.state === 'done', hash, { timeout: 30_000 });
      await assertInert(page, c.name);
      assert.equal(await total(page), cost, `${c.name}: the result changed`);
      assert.equal(await page.inputValue('#f-intervals'), '40', `${c.name}: the editor changed`);
    }
    // And a valid link pasted afterwards is loaded.
    await page.evaluate((h) => {
      location.hash = h;
    }, zLink('{"intervals":40,"actuators":[{"start":0.7}]}'));
    await page.waitForFunction(() => document.getElementById('f-actuators-0-start')?.value === '0.7', null, { timeout: 30_000 });
    await waitForDone(page);
    assert.equal(await page.locator('#banner').isVisible(), false);
    assert.deepEqual([...problems, ...consoleMessages], []);
  } finally {
    await context.close();
  }
});

test('pasted scenario JSON: markup shows as text, and over 1 MiB is refused before it is parsed', async () => {
  const { page, context, problems, consoleMessages } = await openPage();
  try {
    await waitForDone(page);
    const cost = await total(page);
    await page.click('#json-details summary');
    for (const [json, expect] of [
      [`{"${IMG}": 1}`, `${IMG}: unknown field`],
      [`{"actuators":[{"target":"${SCRIPT.replaceAll('/', '\\/')}"}]}`, `actuators[0].target: got the string "${SCRIPT}"`],
      [`{"modes":10${' '.repeat(1 << 20)}}`, 'The scenario is too large (1025 KiB; the limit is 1024 KiB). Nothing was loaded.'],
      [`{"modes":"${'€'.repeat(400_000)}"}`, 'The scenario is too large (1172 KiB; the limit is 1024 KiB)'],
    ]) {
      await page.fill('#scenario-json', json);
      await page.click('#load-json');
      await page.waitForFunction((want) => {
        const e = document.getElementById('json-error');
        return !e.hidden && e.textContent.includes(want);
      }, expect, { timeout: 30_000 }).catch(async () => {
        assert.fail(`the JSON message says ${await page.textContent('#json-error')}; expected ${expect}`);
      });
      await assertInert(page, json.slice(0, 40));
      assert.equal(await page.locator('body').getAttribute('data-state'), 'done');
      assert.equal(await total(page), cost);
    }
    assert.deepEqual([...problems, ...consoleMessages], []);
  } finally {
    await context.close();
  }
});
