// Export and import: a PNG of every chart (the charts registry of chart.js), the shown closed
// loop as CSV and the shown result as JSON, each written by the library (so
// `diffusion-guidance simulate` and `solve` read them back), and importing such a file, or a
// plain scenario, by a file picker or a drop.

import { closedLoopCsv, readInput, resultJson } from './pkg/diffusion_guidance.js'; // initialised by pool.js before any import or result
import { charts } from './chart.js';
import { $, sig, status } from './format.js';
import { libraryMessage, t } from './i18n.js';
import { limits } from './scenario.js';

const MiB = (n) => `${(n / (1 << 20)).toFixed(1)} MiB`;

// ---------------------------------------------------------------- files out

/** Saves `blob` as a file called `name` (the browser's download). */
export function download(blob, name) {
  const url = URL.createObjectURL(blob);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  a.click();
  // Revoking at once can cancel the download before the browser has read the blob.
  setTimeout(() => URL.revokeObjectURL(url), 30_000);
}

// The colour a canvas is seen on: the nearest ancestor's opaque background (the panel's).
function backdrop(el) {
  for (let e = el; e; e = e.parentElement) {
    const c = getComputedStyle(e).backgroundColor;
    if (c && c !== 'transparent' && !/^rgba\(.*,\s*0\)$/.test(c)) return c;
  }
  return '#ffffff';
}

/** The canvas as PNG at its backing-store size, over its backdrop (a canvas is transparent). */
function pngOf(canvas) {
  const out = document.createElement('canvas');
  out.width = canvas.width;
  out.height = canvas.height;
  const ctx = out.getContext('2d');
  ctx.fillStyle = backdrop(canvas);
  ctx.fillRect(0, 0, out.width, out.height);
  ctx.drawImage(canvas, 0, 0);
  return new Promise((resolve) => out.toBlob(resolve, 'image/png'));
}

// The closed loop as CSV is the library's (src/csv.rs closed_loop_series): `t,norm,u1..um`,
// then `xi1..xim` in 1D or `xi1x,xi1y,…` in 2D, one row per time of the Riccati grid: the
// first columns of the CLI's `simulate` CSV, under the same names (it adds the field), so one
// reader takes either file.

/**
 * The shown result as the CLI's `solve --out` writes it, by the same library function
 * (`resultJson`, src/result.rs): the best solution's fields, `scenario` (complete), `minima`
 * (briefly), `runs`, `seconds` and `error_estimate` (null until the error bars have come,
 * a moment after the result); then `explorer`, which the CLI ignores: the page's version and
 * how it solved.
 */
const resultText = (r, estimate, version) =>
  resultJson(JSON.stringify(r.scenario), { best: r.best, minima: r.minima, runs: r.runs }, r.seconds, {
    error_estimate: estimate?.result === r ? estimate.value : null,
    explorer: { version, workers: r.workers, warm_start: r.warm },
  });

// ---------------------------------------------------------------- files in

/** A file the page does not import; the message says why, without quoting the file. */
class Refused extends Error {}



/**
 * Wires the Export group of the Result panel, a PNG button on every chart, the Import button
 * and dropping a file anywhere on the page.
 */
export function setupExports(app) {
  const { store } = app;
  const csvButton = $('export-csv');
  const jsonButton = $('export-json');
  const picker = $('import-file');
  const statusLine = $('export-status');
  let pending = null; // the last import: {key, name, what, cost}, until its solve is shown
  let importSeq = 0;
  let settled = 0;

  // How the last import ended ('refused', or 'accepted': its scenario is loaded and solved) and
  // how many have ended, on the status line: after a refusal nothing is loaded or solved.
  const settle = (outcome) => {
    statusLine.dataset.import = outcome;
    statusLine.dataset.imports = String(++settled);
  };

  const say = (text, kind) => status(statusLine, text, kind, 'export-status');

  // ---- PNG of every chart in the registry (chart.js `charts`), including charts made later
  const pngButtons = new Map(); // view -> its button
  function addPngButtons({ views, hidden }) {
    for (const v of views) {
      if (pngButtons.has(v) || !v.canvas.classList.contains('chart')) continue;
      const { canvas } = v;
      const section = canvas.closest('section, .panel') ?? canvas.parentElement;
      let tools = section.querySelector(':scope > .png-tools');
      if (!tools) {
        tools = document.createElement('div');
        tools.className = 'png-tools';
        section.prepend(tools);
      }
      const view = canvas.id || `view-${tools.childElementCount + 1}`;
      const name = `diffusion-guidance-${view}.png`;
      const button = document.createElement('button');
      button.type = 'button';
      button.className = 'secondary small png';
      button.dataset.canvas = view;
      button.title = t('export.png', { name });
      button.addEventListener('click', async () => {
        const blob = canvas.width > 0 && canvas.height > 0 ? await pngOf(canvas) : null;
        if (blob) download(blob, name);
        else say(t('export.png.empty'), 'error');
      });
      // In the panel's order of canvases, whichever was registered first.
      const after = [...tools.children].find((b) => canvas.compareDocumentPosition(pngCanvas.get(b)) & Node.DOCUMENT_POSITION_FOLLOWING);
      tools.insertBefore(button, after ?? null);
      pngButtons.set(v, button);
      pngCanvas.set(button, canvas);
    }
    label(hidden);
  }
  const pngCanvas = new WeakMap(); // button -> its canvas
  // A hidden chart (the paint panel's surface for the other dimension) hides its button. One
  // shown button reads "PNG"; several in one panel are told apart by their canvas. The
  // accessible name starts with the text shown (WCAG 2.5.3), then says what it saves.
  function label(hidden) {
    const panels = new Set();
    for (const [v, button] of pngButtons) {
      button.hidden = hidden.has(v);
      panels.add(button.parentElement);
    }
    for (const tools of panels) {
      const shown = [...tools.children].filter((b) => !b.hidden);
      for (const b of shown) {
        b.textContent = shown.length === 1 ? 'PNG' : `PNG · ${b.dataset.canvas}`;
        b.setAttribute('aria-label', t('export.png.aria', { text: b.textContent, title: b.title }));
      }
    }
  }
  addPngButtons(charts.get());
  charts.subscribe(addPngButtons);

  // ---- CSV and JSON of the shown result
  csvButton.addEventListener('click', () => {
    const r = store.get().result;
    if (r) download(new Blob([closedLoopCsv(JSON.stringify(r.scenario), r.sim)], { type: 'text/csv' }), 'diffusion-guidance-closed-loop.csv');
  });
  jsonButton.addEventListener('click', () => {
    const r = store.get().result;
    if (!r) return;
    const text = resultText(r, store.get().estimate, app.pool.version);
    download(new Blob([text], { type: 'application/json' }), 'diffusion-guidance-result.json');
  });

  store.watch(['result'], ({ result: r }) => {
    csvButton.disabled = false;
    jsonButton.disabled = false;
    if (!pending) return;
    if (JSON.stringify([r.scenario, r.knownIc]) !== pending.key) {
      say(''); // something else is shown now; the import's message would mislead
      return;
    }
    const { name, what, cost } = pending;
    pending = null;
    const total = r.best.cost.total;
    const file = t('import.file', { name, what });
    if (cost === null) say(t('import.solved', { file, total: sig(total, 10) }), 'done');
    else if (Math.abs(total - cost) <= 1e-9 * Math.abs(cost)) say(t('import.same', { file, total: sig(total, 10) }), 'done');
    else say(t('import.differs', { file, total: sig(total, 10), cost: sig(cost, 10) }), 'warn');
  });

  // ---- import
  function refuse(name, why) {
    app.banner.show(t('import.refused', { name, why }), 'import', { reveal: true });
    say('');
    settle('refused');
  }

  async function importFile(file) {
    const seq = ++importSeq;
    const name = file.name || t('import.the-file');
    if (file.size > limits().result_bytes) {
      refuse(name, t('import.too-large', { size: MiB(file.size), limit: MiB(limits().result_bytes) }));
      return;
    }
    say(t('import.reading', { name }));
    let found;
    let v;
    try {
      let text;
      try {
        text = await file.text();
      } catch {
        throw new Refused(t('import.unreadable'));
      }
      // The library's one rule for what a file holds (src/result.rs read_input): a scenario,
      // a result (a P1 result with its z₀) or a compare result's AP half; errors name the
      // field by its path in the file.
      const read = readInput(text);
      if (read.error) throw new Refused(libraryMessage(read.error.message));
      found = read.input;
      v = { scenario: found.scenario };
    } catch (e) {
      if (!(e instanceof Refused)) throw e;
      if (seq === importSeq) refuse(name, e.message);
      return;
    }
    if (seq !== importSeq) return; // a newer import replaced this one
    // A bare scenario keeps the page's problem when it can (P1 needs an initial condition).
    const knownIc = found.problem ? found.problem === 'P1' : app.editor.knownIc && Boolean(v.scenario.initial_condition);
    app.banner.hide('import'); // this import's predecessor's refusal, if it is still shown
    pending = { key: JSON.stringify([v.scenario, knownIc]), name, what: found.what, cost: found.cost ?? null };
    say(t('import.solving', { name, what: `${found.what}${found.cost === null ? '' : `, J = ${sig(found.cost, 10)}`}` }));
    settle('accepted');
    // A cold multistart, as the CLI's `solve` runs: it reproduces a multistart result's optimum
    // exactly, with its minima and every start, instead of trusting the file's numbers.
    await app.loadScenario(JSON.stringify(v.scenario), knownIc, { cold: true });
  }

  $('import-json').addEventListener('click', () => picker.click());
  picker.addEventListener('change', () => {
    const [file] = picker.files;
    picker.value = ''; // choosing the same file again is a new import
    if (file) importFile(file);
  });

  // ---- drop a file anywhere
  let depth = 0; // dragenter/dragleave pairs: children fire them too
  const carriesFiles = (event) => Array.from(event.dataTransfer?.types ?? []).includes('Files');
  const highlight = (on) => store.set({ dropping: on });
  document.addEventListener('dragenter', (event) => {
    if (!carriesFiles(event)) return;
    event.preventDefault();
    depth += 1;
    highlight(true);
  });
  document.addEventListener('dragover', (event) => {
    if (!carriesFiles(event)) return;
    event.preventDefault(); // allows the drop
    event.dataTransfer.dropEffect = 'copy';
  });
  document.addEventListener('dragleave', (event) => {
    if (!carriesFiles(event)) return;
    depth = Math.max(0, depth - 1);
    if (depth === 0) highlight(false);
  });
  document.addEventListener('drop', (event) => {
    if (!carriesFiles(event)) return;
    event.preventDefault(); // the browser would open the file instead
    depth = 0;
    highlight(false);
    const files = [...event.dataTransfer.files];
    if (files.length === 1) importFile(files[0]);
    else refuse(t('import.files', { n: files.length }), t('import.one-at-a-time'));
  });
}
