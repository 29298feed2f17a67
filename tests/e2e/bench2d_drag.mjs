// The 2D page timings of `node tests/e2e/bench2d.mjs --drag` and `--presets` (a script, not a
// test; see there). Each measurement runs for this checkout's www/ (or --root) and, with
// --baseline DIR, for another www/ (its pkg/ built) in turn, repeat by repeat, so that both see
// the same machine; the figures are printed side by side.

import { cpus, loadavg } from 'node:os';
import { pathToFileURL } from 'node:url';
import { deflateRawSync } from 'node:zlib';
import { chromium } from 'playwright-core';
import { startServer } from '../../scripts/serve.mjs';
import { scriptedDrag } from './scripted_drag.mjs';

const TIMEOUT = 600_000;
const median = (xs) => {
  const s = xs.filter(Number.isFinite).sort((a, b) => a - b);
  if (!s.length) return NaN;
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const ms = (v) => (Number.isFinite(v) ? `${v.toFixed(1)} ms` : '—');
const load = () => loadavg().map((l) => l.toFixed(2)).join(' ');
const link = (scenario) => `#z=${deflateRawSync(Buffer.from(JSON.stringify(scenario))).toString('base64url')}`;

// The 2D presets as a checkout's www/scenario.js writes them.
async function presetsOf(www) {
  const { PRESETS } = await import(pathToFileURL(`${www.replace(/\/$/, '')}/scenario.js`).href);
  return PRESETS.map((p, index) => ({ ...p, index })).filter((p) => p.scenario.dimension === 2);
}

// Runs `measure(page, www)` for each root in turn, `repeat` times; returns {www: [results]}.
async function alternate(roots, repeat, measure) {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', headless: true, args: ['--no-sandbox', '--disable-gpu'] });
  const servers = await Promise.all(roots.map((root) => startServer({ port: 0, root })));
  const out = Object.fromEntries(roots.map((r) => [r, []]));
  try {
    for (let k = 0; k < repeat; k++) {
      for (const [i, root] of roots.entries()) {
        const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
        page.on('pageerror', (e) => console.error(`page error (${root}): ${e.message}`));
        out[root].push(await measure(page, servers[i].url, root));
        await page.close();
      }
    }
  } finally {
    await browser.close();
    for (const { server } of servers) server.close();
  }
  return out;
}

const settled = (page) =>
  page.waitForFunction(
    () => document.body.dataset.state === 'done' && !document.body.hasAttribute('data-pending') && document.getElementById('cost-error')?.dataset.seq === document.getElementById('cost-total')?.dataset.seq,
    null,
    { timeout: TIMEOUT },
  );

/**
 * Dragging actuator 1's start on 2D preset `which` (0, 1, 2 in the 2D presets' order) for
 * `duration` ms, a pointer move each animation frame: the results shown during the drag, how
 * many a second, and where a result's time went; then the closed loop's message on its own.
 */
export async function drag({ roots, preset: which, ms: duration, repeat }) {
  const presets = await presetsOf(roots[0]);
  const preset = presets[which];
  if (!preset) throw new Error(`--preset ${which}: there are ${presets.length} 2D presets`);
  console.log(`drag on "${preset.name}" ${JSON.stringify(preset.scenario)} for ${duration} ms; ${cpus().length} cores, load average ${load()}`);
  const runs = await alternate(roots, repeat, async (page, url) => {
    await page.goto(`${url}${link(preset.scenario)}`);
    await settled(page);
    await page.locator('#map').scrollIntoViewIfNeeded();
    const box = await page.locator('#map').boundingBox();
    const [left, top, side] = (await page.getAttribute('#map', 'data-square')).split(',').map(Number);
    const at = ([x, y]) => ({ x: box.x + left + x * side, y: box.y + top + (1 - y) * side });
    const start = preset.scenario.actuators[0].start ?? [0.5, 0.5];
    // A diagonal of 0.4 in x and 0.3 in y, towards the middle.
    const end = [start[0] + (start[0] < 0.5 ? 0.4 : -0.4), start[1] + (start[1] < 0.5 ? 0.3 : -0.3)].map((v) => Math.min(0.9, Math.max(0.1, v)));
    await page.evaluate(() => {
      const el = document.getElementById('cost-total');
      const timing = document.getElementById('solve-time');
      window.__shown = [];
      new MutationObserver(() =>
        window.__shown.push({ t: performance.now(), mode: timing.dataset.mode, followed: timing.dataset.followed, latency: Number(timing.dataset.latency), timing: JSON.parse(timing.dataset.timing ?? 'null') }),
      ).observe(el, { attributes: true, attributeFilter: ['data-seq'] });
      // Each canvas's draws and their script time so far (chart.js).
      window.__draws = () => Object.fromEntries([...document.querySelectorAll('canvas')].map((c) => [c.id, [Number(c.dataset.draws ?? 0), Number(c.dataset.drawMs ?? 0)]]));
      window.__draw0 = window.__draws();
    });
    const { dragStart, dragEnd, moves } = await page.evaluate(scriptedDrag, [at(start), at(end), duration]);
    const canvases = await page.evaluate(() =>
      Object.entries(window.__draws())
        .map(([id, [n, t]]) => [id, n - (window.__draw0[id]?.[0] ?? 0), t - (window.__draw0[id]?.[1] ?? 0)])
        .filter(([, n, t]) => n > 0 || t > 0),
    );
    const drawn = canvases.reduce((a, [, , t]) => a + t, 0);
    await settled(page);
    const shown = await page.evaluate(() => window.__shown);
    const after = await page.getAttribute('#cost-total', 'data-starts');
    // The closed loop's message alone, for this scenario under a guidance parked at the starts.
    const message = await page.evaluate(async (text) => {
      const m = await import('./pkg/diffusion_guidance.js');
      await m.default();
      const v = m.validateScenario(text, false).scenario;
      const row = v.actuators.flatMap((a) => a.start);
      const guidance = Float64Array.from(Array.from({ length: v.intervals }, () => row).flat());
      const ic = Float64Array.from({ length: v.modes * v.modes }, (_, i) => (i === 0 ? 1 : 0));
      const times = { simulate: [], clone: [] };
      let loop;
      for (let k = 0; k < 20; k++) {
        const a = performance.now();
        loop = m.closedLoopOf(text, false, guidance, ic);
        const b = performance.now();
        structuredClone(loop);
        times.simulate.push(b - a);
        times.clone.push(performance.now() - b);
      }
      const f = loop.simulation.field_2d;
      return { times, kind: ArrayBuffer.isView(f) ? f.constructor.name : Array.isArray(f) ? 'nested arrays' : typeof f };
    }, JSON.stringify(preset.scenario));
    const during = shown.filter((r) => r.t >= dragStart && r.t <= dragEnd + 1);
    const seconds = (dragEnd - dragStart) / 1000;
    const T = (f) => median(during.map((r) => f(r.timing ?? {})));
    return {
      seconds,
      moves,
      results: during.length,
      rate: during.length / seconds,
      followed: during.filter((r) => r.followed === 'true').length,
      solve: 1000 * T((t) => t.solve),
      loop: 1000 * T((t) => t.loop),
      transfer: T((t) => t.transfer),
      latency: 1000 * median(during.map((r) => r.latency)),
      between: median(during.slice(1).map((r, i) => r.t - during[i].t)),
      drawPerResult: drawn / Math.max(1, during.length),
      canvases,
      after,
      simulate: median(message.times.simulate),
      clone: median(message.times.clone),
      kind: message.kind,
    };
  });
  const rows = [
    ['results a second during the drag', (r) => r.rate.toFixed(2)],
    ['results shown (following the last optimum)', (r) => `${r.results} (${r.followed})`],
    ['solve in its worker, per result (median)', (r) => ms(r.solve)],
    ['closed loop in a worker (median)', (r) => ms(r.loop)],
    ["the loop's message to the page (median)", (r) => ms(r.transfer)],
    ['edit → shown (median)', (r) => ms(r.latency)],
    ['between results shown (median)', (r) => ms(r.between)],
    ['canvas drawing during the drag, per result', (r) => ms(r.drawPerResult)],
    ['  each canvas: draws, ms', (r) => r.canvases.map(([id, n, t]) => `${id} ${n}, ${t.toFixed(0)}`).join('; ') || '—'],
    ['closedLoopOf alone (median of 20)', (r) => ms(r.simulate)],
    ['structuredClone of its answer (median of 20)', (r) => ms(r.clone)],
    ['the field as', (r) => r.kind],
  ];
  table(roots, runs, rows);
  for (const root of roots) console.log(`${root}: starts shown after the drag: ${runs[root].map((r) => r.after).join(' | ')}`);
  console.log(`load average after: ${load()}`);
}

/**
 * Each 2D preset chosen in the page's preset menu (after the paper example's first result):
 * the time from the choice to its result shown (#cost-total's next data-seq).
 */
export async function presets({ roots, repeat }) {
  const names = (await presetsOf(roots[0])).map((p) => p.name);
  console.log(`time from choosing each 2D preset to its result shown (2 workers); ${cpus().length} cores, load average ${load()}`);
  const runs = await alternate(roots, repeat, async (page, url, root) => {
    await page.goto(`${url}?workers=2`);
    await settled(page);
    const own = await presetsOf(root);
    const out = {};
    for (const name of names) {
      const p = own.find((q) => q.name === name);
      if (!p) continue;
      const seconds = await page.evaluate(
        (index) =>
          new Promise((resolve) => {
            const el = document.getElementById('cost-total');
            const seq = el.dataset.seq;
            const select = document.getElementById('preset');
            const t0 = performance.now();
            new MutationObserver((_, observer) => {
              if (el.dataset.seq === seq) return;
              observer.disconnect();
              resolve((performance.now() - t0) / 1000);
            }).observe(el, { attributes: true, attributeFilter: ['data-seq'] });
            select.value = String(index);
            select.dispatchEvent(new Event('change'));
          }),
        p.index,
      );
      out[name] = { seconds, modes: p.scenario.modes, total: Number(await page.getAttribute('#cost-total', 'data-value')) };
      await settled(page);
    }
    return out;
  });
  table(
    roots,
    runs,
    names.map((name) => [`"${name}"`, (r) => (r[name] ? `${r[name].seconds.toFixed(2)} s (n = ${r[name].modes}, J = ${r[name].total.toPrecision(7)})` : '—')]),
    (rs, f) => rs.map(f).join(', '),
  );
  console.log(`load average after: ${load()}`);
}

// One line per row: its name, then for each root the median (or, with `all`, every run).
function table(roots, runs, rows, all = null) {
  const width = Math.max(...rows.map(([name]) => name.length)) + 2;
  console.log(''.padEnd(width) + roots.map((r, i) => (i === 0 ? 'this checkout' : `baseline ${r}`)).join('   |   '));
  for (const [name, f] of rows) {
    const cells = roots.map((root) => {
      const rs = runs[root];
      if (all) return all(rs, f);
      // The run whose rate (or first figure) is the median stands for the others.
      const sorted = [...rs].sort((a, b) => (a.rate ?? 0) - (b.rate ?? 0));
      const mid = sorted[(sorted.length - 1) >> 1];
      return rs.length > 1 ? `${f(mid)} [${rs.map(f).join(', ')}]` : f(mid);
    });
    console.log(name.padEnd(width) + cells.join('   |   '));
  }
}
