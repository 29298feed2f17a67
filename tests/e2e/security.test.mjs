// Hostile share links and pasted scenarios in headless Chromium: every one is refused with a
// message that says what was wrong (shown as text: markup in the input appears literally and
// creates no element), nothing runs (`window.__pwned` stays undefined), and the page goes on
// with the paper example (on opening) or the scenario it had (a link pasted into the open
// page). A link whose scenario is good but which has parts the page does not know is loaded,
// with a message naming them. Also: the Content-Security-Policy is sent and enforced.
//
//   node --test tests/e2e/security.test.mjs     (needs www/pkg from scripts/build.sh)
//
// Console policy: any console error or warning, in the page or a worker, fails a test, except
// in the CSP test, where exactly the violation reports the test provokes are expected.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { deflateRawSync } from 'node:zlib';
import { openPage, shownSeq, solved, total, useBrowser, waitForResult } from './harness.mjs';

const { url } = useBrowser();
let defaultCost = null;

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
// A longer link (a P1 scenario with 41 samples), to cut at several places.
const long = zLink(JSON.stringify({ version: 1, actuators: [{ start: 0.7 }], initial_condition: { samples: Array.from({ length: 41 }, (_, i) => Math.round(Math.sin(i) * 1000) / 1000) } }));
const bombJson = `{"modes":10${' '.repeat(16 << 20)}}`; // 16 MiB inflated
const bomb = zLink(bombJson);
const version = (v) => zLink(`{"version":${v},"modes":10}`);
const NOT_A_VERSION = 'which is not a version of the format (this page reads version 1)';

// Opened as the page's first address. `expect`: what the banner must contain (literally).
const OPENING = [
  // Cut off or altered on the way.
  { name: 'truncated z= payload', hash: valid.slice(0, 3 + 8), expect: 'The link was not loaded: its data is not valid compressed data' },
  { name: 'a z= payload cut in half', hash: long.slice(0, Math.floor(long.length / 2)), expect: 'its data is not valid compressed data (the link may have been cut off or altered)' },
  { name: 'a z= payload missing its last character', hash: long.slice(0, -1), expect: 'its data is not valid compressed data' },
  { name: 'a z= payload missing its last two characters', hash: long.slice(0, -2), expect: 'its data is not valid base64url (the link may have been cut off or altered)' },
  { name: 'an empty z= payload', hash: '#z=', expect: 'its data is not valid compressed data' },
  { name: 'garbled base64', hash: '#z=@@@!!~~', expect: 'its data is not valid base64url' },
  { name: 'percent-encoded markup as the payload', hash: '#z=%3Cscript%3Ewindow.__pwned%3D1%3C%2Fscript%3E', expect: 'its data is not valid base64url' },
  { name: 'a javascript: URL as the payload', hash: '#z=javascript:window.__pwned=1', expect: 'its data is not valid base64url' },
  { name: 'valid base64 that is not deflate data', hash: `#z=${b64url(Buffer.from('not deflate at all, just text'))}`, expect: 'its data is not valid compressed data' },
  { name: 'j= that is not UTF-8', hash: `#j=${b64url(Buffer.from([0x7b, 0xff, 0xfe, 0x7d]))}`, expect: 'its scenario is not UTF-8 text' },
  { name: 'a z= that inflates to markup, not JSON', hash: zLink('<b>not json</b>'), expect: 'scenario is not valid JSON: expected value at line 1 column 1' },
  { name: 'a z= that inflates to cut-off JSON', hash: zLink('{"modes":'), expect: 'scenario is not valid JSON: EOF while parsing a value' },
  { name: 'j= holding a JavaScript object, not JSON', hash: jLink('{modes: 10}'), expect: 'scenario is not valid JSON: key must be a string' },
  { name: 'two z= parts', hash: `${valid}&${valid.slice(1)}`, expect: 'it has 2 scenario parts (z=, z=); a link holds one' },
  { name: 'a z= and a j= part', hash: `${valid}&j=e30`, expect: 'it has 2 scenario parts (z=, j=)' },
  // No scenario at all.
  { name: 'a hash without a scenario', hash: `#${encodeURIComponent(IMG)}`, expect: `The link holds no scenario (it has no z= or j= part; this page does not know this part of it: "${IMG}")` },
  { name: 'only unknown flags', hash: '#foo&bar=1&baz', expect: 'this page does not know these parts of it: "foo", "bar=1" and 1 more' },
  // Another format version.
  { name: 'version 2', hash: zLink('{"version":2}'), expect: 'The link was not loaded: it was made by a newer version of the explorer (scenario format version 2; this page reads version 1)' },
  { name: 'version 99 with fields this page does not know', hash: zLink('{"version":99,"colour":"red"}'), expect: 'made by a newer version of the explorer (scenario format version 99;' },
  { name: 'version as a string', hash: version('"2"'), expect: `its scenario format version is the string "2", ${NOT_A_VERSION}` },
  { name: 'version holding markup', hash: zLink(JSON.stringify({ version: IMG })), expect: `its scenario format version is the string "${IMG}", ${NOT_A_VERSION}` },
  { name: 'version 0', hash: version('0'), expect: `its scenario format version is 0, ${NOT_A_VERSION}` },
  { name: 'version -1', hash: version('-1'), expect: `its scenario format version is -1, ${NOT_A_VERSION}` },
  { name: 'version 1.5', hash: version('1.5'), expect: `its scenario format version is 1.5, ${NOT_A_VERSION}` },
  { name: 'version 1e999', hash: version('1e999'), expect: `its scenario format version is Infinity, ${NOT_A_VERSION}` },
  { name: 'version null', hash: version('null'), expect: `its scenario format version is null, ${NOT_A_VERSION}` },
  // Numbers the library refuses.
  { name: 'a number out of range (1e999)', hash: zLink('{"modes":1e999}'), expect: 'number out of range' },
  { name: '"NaN" as a number', hash: zLink('{"horizon":"NaN"}'), expect: 'horizon: got the string "NaN"' },
  { name: '"Infinity" as a number', hash: jLink('{"diffusivity":"Infinity"}'), expect: 'diffusivity: got the string "Infinity"' },
  { name: '-1e999 in an actuator', hash: zLink('{"actuators":[{"start":-1e999}]}'), expect: 'number out of range' },
  { name: 'a huge mode count (1e300)', hash: zLink('{"modes":1e300}'), expect: 'modes: got 1e300; allowed: a whole number in [1, 64]' },
  { name: 'a huge diffusivity (1e308)', hash: zLink('{"diffusivity":1e308}'), expect: 'diffusivity: got 1e308; allowed: a number in (0, 1]' },
  { name: 'a negative diffusivity', hash: zLink('{"diffusivity":-0.01}'), expect: 'diffusivity: got -0.01; allowed: a number in (0, 1]' },
  { name: 'a negative interval count', hash: zLink('{"intervals":-5}'), expect: 'intervals: got -5; allowed: a whole number in [1, 1000]' },
  { name: 'a zero footprint', hash: zLink('{"actuators":[{"half_width":0}]}'), expect: 'actuators[0].half_width: got 0; allowed: a number in [0.0001, 0.5]' },
  { name: 'more work than the sweep may do', hash: zLink('{"modes":64,"intervals":1000}'), expect: '(modes: the Riccati sweep would need' },
  // Too much of something.
  { name: 'a huge sample array', hash: zLink(JSON.stringify({ initial_condition: { samples: Array(200_000).fill(0) } })), expect: 'initial_condition.samples: got 200000 values' },
  { name: 'a huge actuator list', hash: zLink(JSON.stringify({ actuators: Array(5000).fill({}) })), expect: 'actuators: got 5000 actuators' },
  { name: 'nine actuators', hash: zLink(JSON.stringify({ actuators: Array(9).fill({}) })), expect: 'actuators: got 9 actuators; allowed: a list of 1 to 8 actuator objects' },
  { name: 'a payload over the 64 KiB cap', hash: `#j=${'A'.repeat(70_000)}`, expect: 'it is too long (69 KiB of link data; the limit is 64 KiB)' },
  { name: `a decompression bomb (${bomb.length} characters, 16 MiB inflated)`, hash: bomb, expect: 'its scenario is larger than 1024 KiB once decompressed' },
  { name: 'a 40 000-character field name', hash: jLink(`{"${'x'.repeat(40_000)}":1}`), expect: `${'x'.repeat(40)}: unknown field` },
  { name: 'deeply nested JSON', hash: jLink(`{"actuators":${'['.repeat(5000)}${']'.repeat(5000)}}`), expect: 'recursion limit exceeded' },
  // Markup and script where the format has names and values.
  { name: 'an unknown field named with an img tag', hash: zLink(`{"${IMG}":1}`), expect: `${IMG}: unknown field` },
  { name: 'an unknown field named with a script tag', hash: zLink(`{"${SCRIPT.replaceAll('/', '\\/')}":1}`), expect: `${SCRIPT}: unknown field` },
  { name: 'an unknown actuator field with markup', hash: zLink(JSON.stringify({ actuators: [{ [IMG]: 1 }] })), expect: `actuators[0].${IMG}: unknown field` },
  { name: 'a javascript: URL as a value', hash: zLink('{"actuators":[{"start":"javascript:window.__pwned=1"}]}'), expect: 'actuators[0].start: got the string "javascript:window.__pwned=1"' },
  { name: 'a scenario that is a string of markup', hash: zLink(JSON.stringify(IMG)), expect: `scenario: got the string "${IMG}"` },
  { name: 'a scenario that is null', hash: zLink('null'), expect: 'scenario: got null; allowed: a JSON object' },
  { name: 'a scenario that is a list', hash: zLink('[1,2]'), expect: 'scenario: got a list of 2 values; allowed: a JSON object' },
];

// A good scenario with parts the page does not know: loaded, and the parts are named.
const IGNORED = [
  { name: 'an unknown flag', hash: `${zLink('{"version":1,"modes":10}')}&view=map`, expect: 'this page does not know this part of it: "view=map" (ignored; a newer release may use it)' },
  { name: 'a part named with markup', hash: `${zLink('{"version":1,"modes":10}')}&${encodeURIComponent(IMG)}`, expect: `this page does not know this part of it: "${IMG}"` },
  { name: 'a misspelt flag and a flag with a value', hash: `${zLink('{"version":1,"modes":10}')}&p2&embed=yes`, expect: 'these parts of it: "p2", "embed=yes" (ignored; a newer release may use them)' },
];

// Pasted into the address bar of the open page (a hashchange): markup in every field.
const PASTED = [
  ...TOP.map((k) => ({ name: k, json: { [k]: IMG }, expect: `${k}: got the string "${IMG}"` })),
  ...ACTUATOR.map((k) => ({ name: `actuators[0].${k}`, json: { actuators: [{ [k]: SCRIPT }] }, expect: `actuators[0].${k}: got the string "${SCRIPT}"` })),
  { name: 'version', json: { version: IMG }, expect: `its scenario format version is the string "${IMG}"` },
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

const open = (hash = '') => openPage({ path: hash, warnings: true });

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
  assert.deepEqual(found.scripts, ['boot.js', 'main.js'], `${label}: a script element was injected`); // the page's own two
  assert.equal(found.handlers, 0, `${label}: an element has an on… attribute`);
}

async function bannerText(page) {
  assert.equal(await page.locator('#banner').isVisible(), true, 'the banner is not shown');
  return page.evaluate(() => document.getElementById('banner-text').textContent);
}

// ---------------------------------------------------------------- tests

test('the page response carries the CSP header and the CSP is enforced on injected inline script', async (t) => {
  const response = await fetch(url());
  const { page, context, problems } = await open();
  try {
    const csp = response.headers.get('content-security-policy');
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
    await solved(page);

    // The test itself injects inline script, an inline handler and a javascript: URL; the
    // browser fires a securitypolicyviolation event on the document for each one it blocks.
    await page.evaluate(() => {
      window.__violations = [];
      document.addEventListener('securitypolicyviolation', (e) => window.__violations.push({ directive: e.effectiveDirective, policy: e.originalPolicy }));
    });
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
    // One violation each, of each of the two policies (the header's and the meta element's):
    // the script element, the inline onerror handler (once the image has failed to load) and
    // the javascript: URL. Whatever they would have run has been refused once all are reported.
    const violations = await (
      await page.waitForFunction(() => window.__violations.length >= 6 && window.__violations, null, { timeout: 30_000 })
    ).jsonValue();
    const policies = [...new Set(violations.map((v) => v.policy))];
    assert.equal(policies.length, 2, JSON.stringify(violations));
    for (const policy of policies) {
      const directives = violations.filter((v) => v.policy === policy).map((v) => v.directive);
      assert.deepEqual(directives.sort(), ['script-src-attr', 'script-src-elem', 'script-src-elem'], policy);
    }
    assert.equal(await page.evaluate(() => typeof window.__pwned), 'undefined', 'injected script ran');
    // (eval cannot be checked from here: code run through the DevTools protocol, as
    // page.evaluate is, is exempt from the page's CSP.)
    // Exactly the violations provoked here, each reported by Chromium as a console error too
    // (those messages travel separately from the events: wait for all of them).
    const reports = () => problems.filter((m) => m.startsWith('console '));
    let ceiling;
    await new Promise((resolve) => {
      const check = () => {
        if (reports().length < violations.length) return;
        page.off('console', check);
        clearTimeout(ceiling);
        resolve();
      };
      ceiling = setTimeout(() => {
        page.off('console', check);
        resolve();
      }, 30_000);
      page.on('console', check);
      check();
    });
    assert.deepEqual(problems.filter((m) => !m.startsWith('console ')), []);
    t.diagnostic(`${violations.length} violation events, ${reports().length} console reports`);
    assert.equal(reports().length, violations.length, `expected one console report per violation: ${problems.join('\n')}`);
    for (const m of reports()) assert.match(m, /Content Security Policy/, `an unexpected console message: ${m}`);
  } finally {
    await context.close();
  }
});

test('the paper example for reference', async () => {
  const { page, context, problems } = await open();
  try {
    await solved(page);
    defaultCost = await total(page);
    assert.ok(Number.isFinite(defaultCost));
    assert.equal(await page.locator('#banner').isVisible(), false);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

for (const c of OPENING) {
  test(`a link with ${c.name} is refused with a message, and the page shows the paper example`, async () => {
    assert.ok(defaultCost !== null, 'the reference test did not run');
    const { page, context, problems } = await open(c.hash);
    try {
      await solved(page);
      const text = await bannerText(page);
      assert.ok(text.includes(c.expect), `the banner says:\n${text}\nexpected it to contain:\n${c.expect}`);
      assert.ok(text.endsWith('Showing the paper example.'), text);
      assert.ok(text.length < 2000, `the banner is ${text.length} characters long`);
      await assertInert(page, c.name);
      assert.equal(await total(page), defaultCost, 'the paper example is not what is shown');
      assert.equal(await page.evaluate(() => location.hash), '', 'the refused link is still in the address bar');
      assert.deepEqual(problems, []);
    } finally {
      await context.close();
    }
  });
}

for (const c of IGNORED) {
  test(`a good link with ${c.name} is loaded, and the message names what was ignored`, async () => {
    const { page, context, problems } = await open(c.hash);
    try {
      await solved(page);
      const text = await bannerText(page);
      assert.ok(text.startsWith("The link's scenario is loaded, but") && text.includes(c.expect), `the banner says:\n${text}\nexpected it to contain:\n${c.expect}`);
      await assertInert(page, c.name);
      assert.equal(await page.inputValue('#f-modes'), '10');
      // The address bar holds the shown scenario's own link, without the ignored parts.
      assert.match(await page.evaluate(() => location.hash), /^#z=[\w-]+$/);
      assert.deepEqual(problems, []);
    } finally {
      await context.close();
    }
  });
}

test('a refused link with the embed flag keeps the embed view and says why', async () => {
  const { page, context, problems } = await open(`${version(2)}&embed`);
  try {
    await solved(page);
    assert.match(await bannerText(page), /made by a newer version of the explorer/);
    assert.equal(await page.locator('#editor').isVisible(), false);
    assert.equal(await page.evaluate(() => location.hash), '#embed');
    assert.equal(await total(page), defaultCost);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('links with markup in every field, pasted into the open page, are refused and the previous scenario stays', async () => {
  const start = zLink('{"intervals":40,"actuators":[{"start":0.3}]}');
  const { page, context, problems } = await open(start);
  try {
    await solved(page);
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
    const before = await shownSeq(page);
    await page.evaluate((h) => {
      location.hash = h;
    }, zLink('{"intervals":40,"actuators":[{"start":0.7}]}'));
    await page.waitForFunction(() => document.getElementById('f-actuators-0-start')?.value === '0.7', null, { timeout: 30_000 });
    await waitForResult(page, before);
    assert.equal(await page.locator('#banner').isVisible(), false);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('pasted scenario JSON: markup shows as text, and over 1 MiB is refused before it is parsed', async () => {
  const { page, context, problems } = await open();
  try {
    await solved(page);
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
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
