// What the end-to-end tests share: one static server and one headless Chromium per test file,
// a page opener that records every console error, uncaught exception, failed request and HTTP
// error (in the page and its workers), waits on the page's states, the native CLI, and a
// canvas ink probe.
//
// A test file calls `useBrowser()` at top level; its before/after hooks start and stop
// the server and the browser.

import { after, before } from 'node:test';
import assert from 'node:assert/strict';
import { execFile, spawn } from 'node:child_process';
import { cpSync, existsSync, mkdirSync, rmSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';

export const ROOT = fileURLToPath(new URL('../../', import.meta.url));
export const ARTIFACTS = `${ROOT}artifacts`;
export const SOLVE_TIMEOUT = 180_000; // a default multistart takes seconds; CI machines are slow and busy
export const NATIVE_TIMEOUT = 30 * 60_000; // cargo may have to build the CLI first

const env = { browser: null, server: null, url: null };

// DG_SITE=dist (a site written by scripts/dist.mjs) runs a test file against that site as a
// static host serves it: Python's http.server (no headers of ours, no CSP header) under the
// sub-path SITE_PATH, as a course page would put it.
export const SITE = process.env.DG_SITE ? `${ROOT}${process.env.DG_SITE.replace(/\/$/, '')}` : null;
export const SITE_PATH = '/course/explorer/';

/** Serves `dir` under SITE_PATH with `python3 -m http.server`; resolves to {server, url}. */
export const STATIC_HOST = `${ROOT}target/static-host`;
export function serveStatic(dir) {
  const top = STATIC_HOST;
  rmSync(top, { recursive: true, force: true });
  cpSync(dir, `${top}${SITE_PATH}`, { recursive: true });
  const child = spawn('python3', ['-u', '-m', 'http.server', '0', '--bind', '127.0.0.1', '--directory', top], { stdio: ['ignore', 'pipe', 'ignore'] });
  return new Promise((resolve, reject) => {
    let out = '';
    child.once('error', reject);
    child.once('exit', (code) => reject(new Error(`python3 -m http.server exited (${code}): ${out}`)));
    child.stdout.on('data', (chunk) => {
      out += chunk;
      const port = /port (\d+)/.exec(out)?.[1];
      if (!port) return;
      child.removeAllListeners('exit');
      child.stdout.removeAllListeners('data');
      child.stdout.resume();
      const server = { close: (done) => (child.once('exit', () => done()), child.kill()) };
      resolve({ server, url: `http://127.0.0.1:${port}${SITE_PATH}` });
    });
  });
}

/**
 * Registers the hooks that start the server and the browser; returns {url(), browser()}.
 * `prepare` (async) may return another directory to serve instead of www/ (or DG_SITE);
 * `staticHost` serves it as a static host would, under SITE_PATH (see serveStatic).
 */
export function useBrowser({ prepare, staticHost = Boolean(SITE) } = {}) {
  before(async () => {
    const root = prepare ? await prepare() : (SITE ?? `${ROOT}www`);
    assert.ok(existsSync(`${root}/pkg/diffusion_guidance_bg.wasm`), `${root}/pkg is missing: run \`bash scripts/build.sh\` first`);
    ({ server: env.server, url: env.url } = staticHost ? await serveStatic(root) : await startServer({ port: 0, root }));
    env.browser = await chromium.launch({
      executablePath: '/usr/bin/chromium',
      headless: true,
      args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update', '--no-first-run', '--disable-sync'],
    });
    mkdirSync(ARTIFACTS, { recursive: true });
  });
  after(async () => {
    await env.browser?.close();
    await new Promise((resolve) => (env.server ? env.server.close(resolve) : resolve()));
  });
  return { url: () => env.url, browser: () => env.browser };
}

/**
 * Opens the page at `path` (query and hash) in a new context and records problems:
 * console errors (and warnings with `warnings`), uncaught exceptions, failed requests and
 * HTTP errors. `locale` is the browser's language (navigator.languages), English unless given;
 * `colorScheme` its light or dark preference. Returns {page, context, problems}.
 */
export async function openPage({ viewport = { width: 1280, height: 800 }, deviceScaleFactor = 1, path = '', warnings = false, acceptDownloads = false, locale = 'en-US', colorScheme = 'light' } = {}) {
  const context = await env.browser.newContext({ viewport, deviceScaleFactor, acceptDownloads, locale, colorScheme });
  const page = await context.newPage();
  const problems = [];
  const watchConsole = (where) => (msg) => {
    if (msg.type() === 'error' || (warnings && msg.type() === 'warning')) problems.push(`console ${msg.type()} (${where}): ${msg.text()}`);
  };
  page.on('console', watchConsole('page'));
  page.on('worker', (worker) => worker.on('console', watchConsole('worker')));
  page.on('pageerror', (err) => problems.push(`page error: ${err.message}`));
  page.on('requestfailed', (req) => problems.push(`request failed: ${req.url()} ${req.failure()?.errorText}`));
  page.on('response', (res) => {
    if (res.status() >= 400) problems.push(`HTTP ${res.status()}: ${res.url()}`);
  });
  await page.goto(env.url + path);
  return { page, context, problems };
}

export const state = (page) => page.locator('body').getAttribute('data-state');
export const total = async (page) => Number(await page.getAttribute('#cost-total', 'data-value'));
/** The sequence number of the shown result (#cost-total's data-seq), -1 before the first. */
export const shownSeq = async (page) => Number((await page.getAttribute('#cost-total', 'data-seq')) ?? -1);

// The page's state and progress line, read at once; `settled` when no solve is running or due
// (an edit is pending until its debounced solve has started: data-state is the last solve's).
// With `until`, returns them only once they show: 'settled', or 'result' (settled and done,
// with a result newer than `after` shown, and its error bars); null until then.
function pageNow({ until = null, after = -1 } = {}) {
  const b = document.body;
  const now = {
    state: b.dataset.state,
    pending: b.hasAttribute('data-pending'),
    settled: !b.hasAttribute('data-pending') && !['loading', 'ready', 'solving'].includes(b.dataset.state),
    seq: Number(document.getElementById('cost-total').dataset.seq ?? -1),
    // the shown result's error bars have come (they follow it)
    estimated: document.getElementById('cost-error').dataset.seq === document.getElementById('cost-total').dataset.seq,
    progress: document.getElementById('progress').textContent,
  };
  const shown = { settled: now.settled, result: now.settled && now.state === 'done' && now.seq > after && now.estimated }[until] ?? true;
  return shown ? now : null;
}

// Waits for pageNow(arg) and returns it: the state that was waited for, not a second read.
async function waitForPage(page, arg, timeout, what) {
  try {
    return await (await page.waitForFunction(pageNow, arg, { timeout })).jsonValue();
  } catch (e) {
    const now = await page.evaluate(pageNow).catch(() => null);
    throw new Error(`${what}: ${e.message.split('\n')[0]}; the page: ${JSON.stringify(now)}`);
  }
}

/** Waits until no solve is running or due and checks the page ended in `wanted`; returns pageNow(). */
export async function waitForState(page, wanted, timeout = SOLVE_TIMEOUT) {
  const now = await waitForPage(page, { until: 'settled' }, timeout, `waiting for ${wanted}`);
  assert.equal(now.state, wanted, `the page ended in ${now.state}: ${now.progress}`);
  return now;
}

/**
 * Waits until a result newer than `after` (a shownSeq) is shown with its error bars, no solve
 * is running or due, and the page is done: the result of an edit made after `after` was read.
 * Returns pageNow().
 */
export function waitForResult(page, after, timeout = SOLVE_TIMEOUT) {
  return waitForPage(page, { until: 'result', after }, timeout, `waiting for a result after #${after}`);
}

/** Waits until every worker of the pool is ready (#status's data-ready, written by the pool). */
export async function waitForWorkers(page, timeout = SOLVE_TIMEOUT) {
  await page.waitForFunction(
    () => {
      const s = document.getElementById('status').dataset;
      return s.workers !== undefined && s.ready === s.workers;
    },
    null,
    { timeout },
  );
}

/**
 * Waits until the workers run no task: each one answered, or its cancel acknowledged by its
 * worker (#status's data-tasks, written by the pool). After that no task result can arrive.
 */
export async function waitForNoTasks(page, timeout = SOLVE_TIMEOUT) {
  await page.waitForFunction(() => document.getElementById('status').dataset.tasks === '0', null, { timeout });
}

export async function waitForReady(page) {
  await page.waitForFunction(() => /^Solver ready \(v\d+\.\d+\.\d+, \d+ workers?\)$/.test(document.getElementById('status').textContent), null, {
    timeout: 120_000, // two workers compiling the module on a busy machine
  });
}

/** The auto-solve of a freshly opened page. */
export async function solved(page) {
  await waitForReady(page);
  await waitForState(page, 'done');
}

/**
 * A finger on canvas `id`: pressed at `from`, moved there to `to` in five steps, then lifted
 * (`end` 'pointerup') or taken by the browser ('pointercancel') at `to`; page coordinates.
 */
export const touchDrag = (page, id, pointerId, from, to, end = 'pointerup') =>
  page.evaluate(
    ([id, pointerId, a, b, end]) => {
      const canvas = document.getElementById(id);
      const fire = (type, p) =>
        canvas.dispatchEvent(new PointerEvent(type, { pointerId, pointerType: 'touch', isPrimary: true, button: 0, buttons: 1, clientX: p.x, clientY: p.y, bubbles: true }));
      fire('pointerdown', a);
      for (let k = 1; k <= 5; k++) fire('pointermove', { x: a.x + ((b.x - a.x) * k) / 5, y: a.y + ((b.y - a.y) * k) / 5 });
      fire(end, b);
    },
    [id, pointerId, from, to, end],
  );

export const nextFrames = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

/**
 * Runs the native CLI (`cargo run --release --bin diffusion-guidance -- ...args`) with `stdin`;
 * resolves to its standard output.
 */
export function runCli(args, stdin = '') {
  return new Promise((resolve, reject) => {
    const child = execFile(
      'cargo',
      ['run', '--release', '--quiet', '--bin', 'diffusion-guidance', '--', ...args],
      { cwd: ROOT, timeout: NATIVE_TIMEOUT, maxBuffer: 1 << 26, env: { ...process.env, PATH: `${process.env.HOME}/.cargo/bin:${process.env.PATH}` } },
      (error, stdout, stderr) => {
        if (error) reject(new Error(`the native CLI failed (${args.join(' ')}): ${error.message}\n${stderr}`));
        else resolve(stdout);
      },
    );
    child.stdin.end(stdin);
  });
}

/**
 * Pixels that are not background inside a canvas's plot rectangle (its data-plot, inset by
 * 3 CSS px so the frame does not count): {width, height, cssWidth, cssHeight, dpr, draws,
 * fraction, colours}.
 */
export function ink(page, id) {
  return page.evaluate((canvasId) => {
    const canvas = document.getElementById(canvasId);
    const [x, y, w, h] = (canvas.dataset.plot ?? '0,0,0,0').split(',').map(Number);
    const sx = canvas.width / canvas.clientWidth;
    const sy = canvas.height / canvas.clientHeight;
    const box = [x + 3, y + 3, w - 6, h - 6].map((v, i) => Math.round(v * (i % 2 ? sy : sx)));
    const out = {
      width: canvas.width,
      height: canvas.height,
      cssWidth: canvas.clientWidth,
      cssHeight: canvas.clientHeight,
      dpr: window.devicePixelRatio,
      draws: Number(canvas.dataset.draws ?? 0),
      fraction: 0,
      colours: 0,
    };
    if (box[2] <= 0 || box[3] <= 0) return out;
    // The grid and the frame are drawn in exactly these colours (crisp 1 px lines); they are
    // not data.
    const rgb = (name) => {
      const probe = document.createElement('canvas').getContext('2d');
      probe.fillStyle = getComputedStyle(canvas).getPropertyValue(name).trim();
      probe.fillRect(0, 0, 1, 1);
      const [r, g, b] = probe.getImageData(0, 0, 1, 1).data;
      return (r << 16) | (g << 8) | b;
    };
    const chrome = new Set([rgb('--line'), rgb('--muted')]);
    const data = canvas.getContext('2d').getImageData(...box).data;
    const colours = new Set();
    let drawn = 0;
    for (let i = 0; i < data.length; i += 4) {
      const c = (data[i] << 16) | (data[i + 1] << 8) | data[i + 2];
      if (data[i + 3] > 0 && !(data[i + 3] === 255 && chrome.has(c))) {
        drawn += 1;
        colours.add(c);
      }
    }
    out.fraction = drawn / (data.length / 4);
    out.colours = colours.size;
    return out;
  }, id);
}
