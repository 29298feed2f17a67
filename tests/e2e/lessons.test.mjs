// The lessons (www/lessons.js) in headless Chromium: every step of each (the interval's and the
// square's) loads its scenario, points at its view and asks its question; the answer, revealed
// on request, says what the page then shows (each claimed value is checked against the page to
// 4 significant digits); a link opens a given step; the Lesson button opens the lesson on the
// edited model, and the panel goes from one lesson to the other; the lesson works from the
// keyboard alone; the projector mode makes type readable from the back of a room and steps
// through the lesson with the arrow keys.
//
//   node --test tests/e2e/lessons.test.mjs     (needs www/pkg)

import { test } from 'node:test';
import { deflateRawSync } from 'node:zlib';
import assert from 'node:assert/strict';
import { LESSON, LESSONS, LESSON_2D, stepName } from '../../www/lessons.js';
import { ARTIFACTS, SOLVE_TIMEOUT, openPage, shownSeq, solved, useBrowser, waitForResult } from './harness.mjs';

useBrowser();

const TWO_D_TIMEOUT = 300_000; // a 2D multistart (N = 36) on a busy 2-core machine

// The compare panels redo their work for each shown result: wait until the one a claim reads
// has done it for the result shown.
const PANEL_OF = { 'known-v-p1': 'compare-known', 'known-v-ap': 'compare-known', 'stationary-mobile': 'compare-stationary', 'stationary-best': 'compare-stationary' };

async function claimsHold(page, step) {
  const seq = await page.getAttribute('#cost-total', 'data-seq');
  for (const [id, want] of Object.entries(step.shows)) {
    const panel = PANEL_OF[id];
    if (panel) {
      await page.waitForFunction(([p, s]) => document.getElementById(p).dataset.state === 'done' && document.getElementById(p).dataset.seq === s, [panel, seq], { timeout: SOLVE_TIMEOUT });
    }
    const got = Number(await page.getAttribute(`#${id}`, 'data-value'));
    assert.ok(Math.abs(got - want) <= 5e-4 * Math.abs(want), `step "${step.title}": #${id} shows ${got}, the answer says ${want}`);
  }
}

const escaped = (text) => text.replace(/[.*+?^${}()|[\]\\]/g, '\\$&');

// Opens lesson `lesson` at its first step (the interval's with the Lesson button on the paper
// example, the square's by its link) and goes through its steps with the Next button.
async function everyStep(t, lesson) {
  const { key, steps, dimension } = LESSONS[lesson];
  const timeout = dimension === 2 ? TWO_D_TIMEOUT : SOLVE_TIMEOUT;
  const { page, context, problems } = await openPage(key ? { path: `#lesson=${stepName({ lesson, step: 0 })}` } : {});
  try {
    await solved(page);
    if (!key) await page.click('#lesson-open');
    for (const [i, step] of steps.entries()) {
      await page.waitForFunction(([k, n]) => document.getElementById('lesson').dataset.lesson === k && document.getElementById('lesson').dataset.step === String(n), [key, i + 1]);
      await page.waitForFunction(() => !document.body.hasAttribute('data-pending') && document.body.dataset.state === 'done', null, { timeout });
      t.diagnostic(`step ${i + 1}: J = ${await page.getAttribute('#cost-total', 'data-value')} (${await page.textContent('#solve-time')})`);
      assert.match(await page.textContent('#lesson-heading'), new RegExp(`step ${i + 1} of ${steps.length}: ${escaped(step.title)}$`));
      assert.equal(await page.locator('[data-lesson-target]').count(), 1, 'one view is pointed at');
      assert.ok(await page.locator('[data-lesson-target]').evaluate((box, id) => box.contains(document.getElementById(id)), step.look));
      assert.equal(await page.isVisible('.lesson-answer p'), false, 'the answer waits to be asked for');
      await page.click('.lesson-answer summary');
      assert.equal(await page.textContent('.lesson-answer p'), step.answer);
      await claimsHold(page, step);
      if (key) {
        // The step and the view it points at, on a desktop and on a phone.
        for (const [w, h] of [
          [1280, 800],
          [390, 844],
        ]) {
          await page.setViewportSize({ width: w, height: h });
          await page.locator('#lesson').scrollIntoViewIfNeeded();
          await page.screenshot({ path: `${ARTIFACTS}/lesson-${key}-${i + 1}-${w}x${h}.png` });
          await page.locator(`#${step.look}`).scrollIntoViewIfNeeded();
          await page.screenshot({ path: `${ARTIFACTS}/lesson-${key}-${i + 1}-look-${w}x${h}.png` });
        }
        await page.setViewportSize({ width: 1280, height: 800 });
      }
      if (i + 1 < steps.length) {
        const before = await shownSeq(page);
        await page.click('text=Next step');
        if (JSON.stringify(steps[i + 1].scenario) !== JSON.stringify(step.scenario)) await waitForResult(page, before, timeout);
      }
    }
    assert.match(page.url(), new RegExp(`lesson=${escaped(stepName({ lesson, step: steps.length - 1 }))}$`));
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
}

test('every step of the lesson on the interval sets its scenario, points at its view, and its answer is what the page shows', (t) => everyStep(t, 0));

test('every step of the lesson on the square sets its scenario, points at its view, and its answer is what the page shows', (t) => everyStep(t, 1));

test('the Lesson button opens the lesson on the edited model, and the panel goes from one lesson to the other', async () => {
  // A small square (its link), not one of the lesson's steps.
  const square = { dimension: 2, modes: 3, intervals: 10, actuators: [{ half_width: 0.05 }] };
  const { page, context, problems } = await openPage({ path: `#z=${deflateRawSync(Buffer.from(JSON.stringify(square))).toString('base64url')}` });
  try {
    await solved(page);
    let before = await shownSeq(page);
    await page.click('#lesson-open');
    await page.waitForFunction(() => document.getElementById('lesson').dataset.lesson === '2d' && document.getElementById('lesson').dataset.step === '1');
    assert.match(await page.textContent('#lesson-heading'), new RegExp(`^Lesson on the square, step 1 of ${LESSON_2D.length}: `));
    await page.waitForFunction(() => /[#&]lesson=2d-1(&|$)/.test(location.hash));
    // Its first step's scenario is loaded: the square with 6 modes.
    await page.waitForFunction(() => document.getElementById('f-modes').value === '6');
    before = await shownSeq(page);
    await page.click('text=The lesson on the interval');
    await page.waitForFunction(() => document.getElementById('lesson').dataset.lesson === '' && document.getElementById('lesson').dataset.step === '1');
    await waitForResult(page, before);
    assert.equal(await page.inputValue('#f-dimension'), '1');
    assert.match(await page.textContent('#lesson-heading'), new RegExp(`^Lesson, step 1 of ${LESSON.length}: `));
    assert.match(page.url(), /#lesson=1$/);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('a link opens a lesson step, and the lesson can be followed from the keyboard alone', async () => {
  const { page, context, problems } = await openPage({ path: '#lesson=3' });
  try {
    await solved(page);
    await page.waitForFunction(() => document.getElementById('lesson').dataset.step === '3');
    assert.equal(await page.inputValue('#f-ic_norm_squared'), '10');
    // Tab to the lesson's buttons and use them with Enter and Space only.
    await page.focus('#lesson-heading ~ .actions button:first-child');
    const before = await shownSeq(page);
    await page.keyboard.press('Tab'); // Next step
    await page.keyboard.press('Enter');
    await page.waitForFunction(() => document.getElementById('lesson').dataset.step === '4');
    await waitForResult(page, before);
    await page.focus('.lesson-answer summary');
    await page.keyboard.press('Space');
    assert.equal(await page.isVisible('.lesson-answer p'), true);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('the projector mode: views fill the screen, type is at least 18 px at 1920×1080, the editor is hidden, the arrows step the lesson', async () => {
  const { page, context, problems } = await openPage({ path: '#lesson=1&present', viewport: { width: 1920, height: 1080 } });
  try {
    await solved(page);
    assert.equal(await page.evaluate(() => document.body.hasAttribute('data-present')), true);
    assert.equal(await page.isVisible('#editor'), false);
    const sizes = await page.evaluate(() =>
      ['#cost-total', '#cost-pde', '.result dt', '.caption', '#lesson-heading', '.lesson-text'].map((s) => [s, parseFloat(getComputedStyle(document.querySelector(s)).fontSize)]),
    );
    for (const [s, px] of sizes) assert.ok(px >= 18, `${s} is ${px} px`);
    // The canvases say the smallest type they drew (axis labels and tick numbers), once they
    // have drawn (the page draws its charts from its first result on).
    const views = ['map', 'cost-plot', 'norms', 'initial', 'profile'];
    await page.waitForFunction((ids) => ids.every((id) => document.getElementById(id).dataset.fontMin !== undefined), views);
    for (const id of views) {
      const least = Number(await page.getAttribute(`#${id}`, 'data-font-min'));
      assert.ok(least >= 18, `#${id} draws ${least} px type`);
    }
    const map = await page.locator('#map').boundingBox();
    assert.ok(map.width >= 1200, `the map is ${map.width} px wide`);
    await page.screenshot({ path: `${ARTIFACTS}/present-1920x1080.png` });
    await page.keyboard.press('ArrowRight');
    await page.waitForFunction(() => document.getElementById('lesson').dataset.step === '2');
    await page.keyboard.press('ArrowLeft');
    await page.waitForFunction(() => document.getElementById('lesson').dataset.step === '1');
    // Back on step 1, the result shown is step 1's: its answer's numbers hold.
    await page.waitForFunction(() => !document.body.hasAttribute('data-pending') && document.body.dataset.state === 'done');
    await claimsHold(page, LESSON[0]);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});

test('with prefers-reduced-motion the player moves in ten jumps instead of animating', async () => {
  const { page, context, problems } = await openPage();
  try {
    await page.emulateMedia({ reducedMotion: 'reduce' });
    await solved(page);
    const K = Number(await page.getAttribute('#time', 'max'));
    await page.click('#play');
    await page.waitForFunction((k) => document.getElementById('time').value === String(k) && document.getElementById('play').getAttribute('aria-pressed') === 'false', K, { timeout: 60_000 });
    const frames = Number(await page.getAttribute('#play', 'data-frames'));
    assert.ok(frames >= 1 && frames <= 10, `${frames} player frames (at most 10 jumps; an animation draws one a display frame)`);
    assert.deepEqual(problems, []);
  } finally {
    await context.close();
  }
});
