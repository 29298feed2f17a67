// Scenario links, presets, the embed view, the About panel and the keyboard shortcuts, in
// headless Chromium (and the link format itself in Node, which has the same compression
// streams). Every preset's link opens the same scenario with the same cost; the embed view
// hides the editor and keeps its flag; the About panel's tables match the field and shortcut
// lists; the shortcuts act outside text fields only; every control has an accessible name.
//
//   node --test tests/e2e/share.test.mjs     (needs www/pkg from scripts/build.sh)

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { deflateRawSync } from 'node:zlib';
import { ARTIFACTS, nextFrames, openPage, runCli, shownSeq as seq, solved, total, useBrowser, waitForResult, waitForState } from './harness.mjs';
import { LinkError, PRESETS, decodeLink, encodeLink, useSchema, withEmbed } from '../../www/scenario.js';
import { CANVAS_KEYS, SHORTCUTS } from '../../www/shortcuts.js';

const { url } = useBrowser();

// The format as the native library describes it (`diffusion-guidance schema`): the link
// functions in Node read it as the page reads the worker's, and the About panel must show it.
const SCHEMA = JSON.parse(await runCli(['schema']));
useSchema(SCHEMA);
const FORMAT_VERSION = SCHEMA.version;

const PRESET_TIMEOUT = 120_000; // "a few seconds" each, on a busy 2-core machine
const zLink = (value) => `#z=${deflateRawSync(Buffer.from(JSON.stringify(value))).toString('base64url')}`;
const nextResult = (page, before) => waitForResult(page, before, PRESET_TIMEOUT);

const shownScenario = async (page) => ({
  diff: JSON.parse(await page.inputValue('#scenario-json')),
  knownIc: await page.isChecked('#known-ic'),
  preset: await page.inputValue('#preset'),
});

// ---------------------------------------------------------------- the link format (Node)

test('a link holds the format version and what differs; the paper example is the plain address', async () => {
  assert.equal(await encodeLink({}, false), '');
  const hash = await encodeLink({ modes: 10, actuators: [{ start: 0.3 }] }, true);
  assert.match(hash, /^z=[\w-]+&p1$/);
  const link = await decodeLink(`#${withEmbed(hash)}`);
  assert.deepEqual(JSON.parse(link.text), { version: FORMAT_VERSION, modes: 10, actuators: [{ start: 0.3 }] });
  assert.deepEqual([link.knownIc, link.embed, link.unknown], [true, true, []]);
  assert.equal(withEmbed(''), 'embed');
  assert.equal(await decodeLink(''), null);
  assert.deepEqual(await decodeLink('#embed'), { text: null, knownIc: false, embed: true, present: false, lesson: null, unknown: [] });
});

test('a link refuses other format versions by name, and reports parts it does not know', async () => {
  const refused = async (hash) => {
    try {
      await decodeLink(hash);
    } catch (e) {
      assert.ok(e instanceof LinkError, `${hash}: ${e}`);
      return e.message;
    }
    return assert.fail(`${hash} was accepted`);
  };
  assert.equal(await refused(zLink({ version: 2 })), 'it was made by a newer version of the explorer (scenario format version 2; this page reads version 1)');
  assert.match(await refused(zLink({ version: '1' })), /^its scenario format version is the string "1", which is not a version/);
  assert.match(await refused(zLink({ version: 0.5 })), /^its scenario format version is 0\.5,/);
  assert.match(await refused(`${zLink({})}&j=e30`), /^it has 2 scenario parts \(z=, j=\)/);
  // Not JSON at all: left to the library's validation, which says where it breaks.
  assert.equal((await decodeLink(`#j=${Buffer.from('{"modes":').toString('base64url')}`)).text, '{"modes":');
  const odd = await decodeLink(`${zLink({ modes: 10 })}&view=map&%3Cb%3E&${'x'.repeat(60)}`);
  assert.deepEqual(odd.unknown, ['view=map', '<b>', `${'x'.repeat(40)}…`]);
});

// ---------------------------------------------------------------- presets

test('every preset solves, shows its caption, and its link opens the same scenario with the same cost', async (t) => {
  const { page, context, problems } = await openPage();
  const shown = [];
  try {
    await solved(page);
    assert.equal(await page.inputValue('#preset'), '0', 'the paper example is recognised as the first preset');
    assert.deepEqual(await page.locator('#preset option:not([disabled])').allTextContents(), PRESETS.map((p) => p.name));
    for (const [i, preset] of PRESETS.entries()) {
      if (preset.scenario.dimension === 2) continue; // two_d.test.mjs solves those (minutes each)
      const before = await seq(page);
      const t0 = Date.now();
      await page.selectOption('#preset', String(i));
      await nextResult(page, before);
      const seconds = (Date.now() - t0) / 1000;
      t.diagnostic(`${preset.name}: J = ${await total(page)} in ${seconds.toFixed(1)} s (${await page.textContent('#progress')})`);
      assert.equal(await page.textContent('#preset-caption'), preset.caption);
      assert.ok(!preset.caption.includes('\n') && preset.caption.length <= 120, `${preset.name}: the caption is not one short line`);
      const s = await shownScenario(page);
      assert.deepEqual(s, { diff: preset.scenario, knownIc: preset.knownIc, preset: String(i) }, `${preset.name}: the editor holds another scenario`);
      assert.match(await page.textContent('#problem'), preset.knownIc ? /^P1/ : /^AP/);
      shown.push({
        preset,
        link: page.url(),
        scenario: s,
        cost: await total(page),
        parked: Number(await page.getAttribute('#parked', 'data-value')),
      });
    }
    // An edit leaves the presets: the select says so.
    const before = await seq(page);
    await page.fill('#f-actuators-0-start', '0.21');
    await nextResult(page, before);
    assert.equal(await page.inputValue('#preset'), '');
    assert.match(await page.textContent('#preset-caption'), /not one of the presets/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }

  // What the captions claim, on the costs just computed.
  const cost = (name) => shown.find((s) => s.preset.name.startsWith(name)).cost;
  const paper = shown[0];
  assert.equal(paper.link, url(), 'the paper example is the plain address');
  assert.ok(cost('Off-centre') < paper.cost, 'ξ₀ = 0.1 costs less than the middle');
  assert.ok(cost('Two actuators') < 0.7 * paper.cost, 'two actuators cost well below one');
  const mobile = shown.find((s) => s.preset.name.startsWith('Stationary'));
  assert.ok(mobile.cost < 0.5 * mobile.parked && mobile.cost < 0.5 * paper.parked, `moving (${mobile.cost}) is not under half of parking (${mobile.parked}, ${paper.parked} at 0.5)`);

  for (const s of shown) {
    const second = await openPage({ path: s.link.slice(url().length) });
    try {
      await solved(second.page);
      assert.deepEqual(await shownScenario(second.page), s.scenario, `${s.preset.name}: the link opens another scenario`);
      assert.equal(await second.page.textContent('#preset-caption'), s.preset.caption);
      const again = await total(second.page);
      assert.ok(Math.abs(again - s.cost) <= 1e-9 * Math.abs(s.cost), `${s.preset.name}: ${again} from the link, ${s.cost} from the preset`);
      assert.equal(await second.page.locator('#banner').isVisible(), false);
      assert.deepEqual(second.problems, []);
    } finally {
      await second.context.close();
    }
  }
});

// ---------------------------------------------------------------- embed view

test('the embed view hides the editor, keeps the views and its flag, and links to the full explorer', async () => {
  const scenario = { actuators: [{ start: 0.3 }] };
  const hash = `${zLink({ version: FORMAT_VERSION, ...scenario })}&embed`;
  const { page, context, problems } = await openPage({ path: hash, viewport: { width: 600, height: 400 } });
  let full;
  try {
    await solved(page);
    for (const hidden of ['#editor', '.lede', 'footer', '#about-open']) assert.equal(await page.locator(hidden).isVisible(), false, `${hidden} is shown`);
    for (const shown of ['#map', '#profile', '#norms', '#play', '#cost-total', '#open-full']) assert.equal(await page.locator(shown).isVisible(), true, `${shown} is hidden`);
    // The field comes first in a small frame.
    const top = (sel) => page.locator(sel).evaluate((el) => el.getBoundingClientRect().top);
    assert.ok((await top('#map')) < (await top('#cost-pde')), 'the map is below the Result panel');
    assert.ok((await page.evaluate(() => document.documentElement.scrollWidth)) <= 600, 'the page is wider than the frame');
    assert.ok(page.url().endsWith('&embed'), page.url());
    full = await page.getAttribute('#open-full', 'href');
    // The page's own address (the site's sub-path on a static host), without the flag.
    assert.equal(full, `${new URL(url()).pathname}${hash.replace('&embed', '')}`);
    await nextFrames(page);
    await page.screenshot({ path: `${ARTIFACTS}/embed-600x400.png` });

    // An edit (a key on the map) keeps the flag and moves the full explorer's link along.
    const before = await seq(page);
    await page.focus('#map');
    await page.keyboard.press('ArrowUp');
    await nextResult(page, before);
    assert.match(page.url(), /#z=[\w-]+&embed$/);
    full = await page.getAttribute('#open-full', 'href');
    assert.equal(`#${page.url().split('#')[1]}`, `${full.slice(new URL(url()).pathname.length)}&embed`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }

  const second = await openPage({ path: full.slice(new URL(url()).pathname.length) });
  try {
    await solved(second.page);
    assert.equal(await second.page.locator('#editor').isVisible(), true);
    assert.equal(await second.page.locator('#open-full').isVisible(), false);
    assert.equal(await second.page.inputValue('#f-actuators-0-start'), '0.31');
    assert.deepEqual(second.problems, []);
  } finally {
    await second.context.close();
  }
});

// ---------------------------------------------------------------- about and shortcuts

test('the About panel has the model in MathML, a row for every scenario field and the shortcuts; ? opens it there', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    assert.equal(await page.locator('#about').isVisible(), false);
    await page.locator('h1').click();
    await page.keyboard.press('?');
    await page.waitForFunction(() => document.getElementById('about').open);
    assert.equal(await page.evaluate(() => document.activeElement?.id), 'about-shortcuts-heading');
    assert.equal(await page.locator('#about-shortcuts-heading').isVisible(), true);

    const math = await page.evaluate(() =>
      [...document.querySelectorAll('#about math')].map((m) => ({
        mathml: m instanceof MathMLElement,
        display: getComputedStyle(m).display,
        width: m.getBoundingClientRect().width,
        text: m.textContent,
      })),
    );
    assert.ok(math.length >= 10, `${math.length} equations`);
    for (const m of math) {
      assert.ok(m.mathml && m.width > 0, `not rendered as MathML: ${m.text}`);
    }
    const all = math.map((m) => m.text).join(' | ');
    for (const piece of ['∂z∂t', 'Ki(ξ)(x)', 'dξidt', 'dZdt=AZ+B(ξ)u', 'SN(tf)=QfI', 'JAP=aIC2λmax(SN(0))+Jm', 'JP1=Z0TSN(0)Z0+Jm', 'Jm=']) {
      assert.ok(all.includes(piece), `no equation holds ${piece}`);
    }

    const rows = await page.locator('#about-parameters tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.cells].map((c) => c.textContent)));
    const fields = [
      ...SCHEMA.top.map((f) => [f.symbol, f.key, f.detail, String(f.default), f.allowed.replace(/^a (whole )?number in /, (_, w) => (w ? 'whole, ' : ''))]),
      ...SCHEMA.actuator.map((f) => [f.symbol, `actuators[i].${f.key}`, f.detail, String(f.default), f.allowed.replace(/^a (whole )?number in /, (_, w) => (w ? 'whole, ' : ''))]),
      ...SCHEMA.initial_condition.map((f) => [f.symbol, `initial_condition.${f.key}`, f.detail, 'not given', '']),
    ];
    assert.deepEqual(
      rows,
      fields.map(([symbol, ...rest]) => [symbol.replace(/[_^]/g, ''), ...rest]),
    );
    const keys = await page.locator('#about-shortcuts tbody tr').evaluateAll((trs) => trs.map((tr) => [...tr.querySelectorAll('kbd')].map((k) => k.textContent)));
    assert.deepEqual(keys, [...SHORTCUTS, ...CANVAS_KEYS].map((s) => s.names));
    await page.screenshot({ path: `${ARTIFACTS}/about-1280x800.png` });

    // Escape closes it (the dialog's own key) and cancels nothing.
    const shown = await seq(page);
    await page.keyboard.press('Escape');
    await page.waitForFunction(() => !document.getElementById('about').open);
    assert.equal((await waitForState(page, 'done')).seq, shown, 'Escape started or cancelled a solve');
    await page.click('#about-open');
    assert.equal(await page.evaluate(() => document.getElementById('about').open), true);
    await page.click('#about-close');
    // No font or script from elsewhere.
    const foreign = await page.evaluate(() => performance.getEntriesByType('resource').map((r) => r.name).filter((n) => !n.startsWith(location.origin)));
    assert.deepEqual(foreign, []);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('shortcuts play, step and solve outside text fields, Escape cancels, and typing is left alone', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const time = () => page.inputValue('#time');
    const pressed = () => page.getAttribute('#play', 'aria-pressed');
    await page.locator('h1').click();
    for (const [key, want] of [['.', '1'], ['.', '2'], [',', '1'], ['ArrowRight', '2'], ['ArrowLeft', '1']]) {
      await page.keyboard.press(key);
      assert.equal(await time(), want, `after ${key}`);
    }
    for (const key of ['k', ' ']) {
      await page.keyboard.press(key);
      assert.equal(await pressed(), 'true', `${key} does not play`);
      await page.keyboard.press(key);
      assert.equal(await pressed(), 'false', `${key} does not pause`);
    }

    // In a text field the keys type.
    await page.click('#json-details summary');
    await page.focus('#scenario-json');
    await page.keyboard.press('End');
    const shown = await seq(page);
    await page.keyboard.type('k.,s');
    assert.ok((await page.inputValue('#scenario-json')).endsWith('k.,s'));
    assert.equal(await pressed(), 'false');
    // A solve asked for marks the page pending at once; none was.
    assert.deepEqual(await page.evaluate(() => [document.body.dataset.state, document.body.hasAttribute('data-pending')]), ['done', false], 's in a text field solved');
    assert.equal(await seq(page), shown);
    // Space on a button presses that button, not the player.
    await page.focus('#copy-link');
    await page.keyboard.press(' ');
    assert.equal(await pressed(), 'false');

    // s solves from the nine starts; Escape cancels; Ctrl+Enter solves again.
    await page.locator('h1').click();
    await page.keyboard.press('s');
    await page.waitForFunction(() => document.body.dataset.state === 'solving', null, { timeout: PRESET_TIMEOUT });
    await page.keyboard.press('Escape');
    await waitForState(page, 'cancelled');
    const before = await seq(page);
    await page.keyboard.press('Control+Enter');
    await nextResult(page, before);
    assert.match(await page.getAttribute('#solve-time', 'data-mode'), /^cold-\d$/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('every button, input, select, textarea and canvas has an accessible name', async () => {
  const { page, context, problems } = await openPage();
  try {
    await solved(page);
    const before = await seq(page);
    await page.click('#add-actuator');
    await nextResult(page, before); // the re-solve with two actuators, whose form is checked
    await page.evaluate(() => document.querySelectorAll('details').forEach((d) => (d.open = true)));
    const cdp = await context.newCDPSession(page);
    const CONTROLS = 'button, input, select, textarea, canvas';
    // Names as the browser's accessibility tree computes them (labels, aria-label, text).
    async function unnamed() {
      const { root } = await cdp.send('DOM.getDocument', { depth: 0 });
      const { nodeIds } = await cdp.send('DOM.querySelectorAll', { nodeId: root.nodeId, selector: CONTROLS });
      const out = { checked: 0, missing: [] };
      for (const nodeId of nodeIds) {
        const { nodes } = await cdp.send('Accessibility.getPartialAXTree', { nodeId, fetchRelatives: false });
        const node = nodes[0];
        if (!node || node.ignored) continue; // not rendered (hidden, or behind the open dialog)
        out.checked += 1;
        if (!node.name?.value?.trim()) {
          const { outerHTML } = await cdp.send('DOM.getOuterHTML', { nodeId });
          out.missing.push(outerHTML.slice(0, 160));
        }
      }
      return out;
    }
    const page1 = await unnamed();
    assert.deepEqual(page1.missing, []);
    const visible = await page.locator(CONTROLS).evaluateAll((els) => els.filter((e) => e.checkVisibility()).length);
    assert.equal(page1.checked, visible, 'every visible control was checked');
    assert.ok(page1.checked > 40, `only ${page1.checked} controls`);
    await page.click('#about-open');
    const dialog = await unnamed();
    assert.deepEqual(dialog.missing, []);
    assert.ok(dialog.checked >= 1, 'the dialog has its Close button');
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
