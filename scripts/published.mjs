#!/usr/bin/env node
// Regenerates the numbers the README publishes from the shipped binary (docs/published.json
// lists them): builds the release binary, runs `figures` (docs/figures/*.svg and
// docs/sweep.csv, timed), `solve` and `compare` on the paper's example, and rewrites each
// listed number, the documented timing and the Fig. 1 table from what they print.
// tests/published.rs fails when a published number no longer matches what the library
// computes. Usage: node scripts/published.mjs   (a minute or two)
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const spec = JSON.parse(readFileSync(join(root, 'docs/published.json'), 'utf8'));
const run = (cmd, args) => execFileSync(cmd, args, { cwd: root, encoding: 'utf8', maxBuffer: 1 << 28 });

run('cargo', ['build', '--release', '--bin', 'diffusion-guidance']);
const dg = join(root, 'target/release/diffusion-guidance');

const t0 = process.hrtime.bigint();
run(dg, ['figures', '--out-dir', 'docs/figures', '--csv', spec.sweep_table.csv]);
const figuresSeconds = Number(process.hrtime.bigint() - t0) / 1e9;

const solve = JSON.parse(run(dg, ['solve', '--out', '-']));
const compare = JSON.parse(run(dg, ['compare', '--out', '-']));
const values = {
  'paper.v_ap': solve.cost.total,
  'paper.v_p1': compare.v_p1,
  'figures.seconds': `${figuresSeconds.toFixed(0)} s`,
};

// `digits` significant digits after the point for numbers below 1 (as the README writes them)
const fixed = (x, digits) => x.toFixed(digits);

const files = new Map();
const text = (file) => files.get(file) ?? readFileSync(join(root, file), 'utf8');
for (const n of [...spec.numbers, ...spec.timings]) {
  const re = new RegExp(n.pattern);
  const old = text(n.file);
  const m = old.match(re);
  if (!m) throw new Error(`${n.file}: no match for ${n.key} (${n.pattern})`);
  const v = values[n.key];
  const shown = typeof v === 'number' ? fixed(v, n.digits) : v;
  const at = m.index + m[0].lastIndexOf(m[1]);
  files.set(n.file, old.slice(0, at) + shown + old.slice(at + m[1].length));
  console.log(`${n.key}: ${m[1]} → ${shown}`);
}

// The Fig. 1 table from the CSV: ξ0, then V(AP), V(P1), parked at each a_IC².
const t = spec.sweep_table;
const rows = readFileSync(join(root, t.csv), 'utf8').trim().split('\n').slice(1).map((l) => l.split(',').map(Number));
const aic2 = [...new Set(rows.map((r) => r[1]))];
const xi0 = [...new Set(rows.map((r) => r[0]))];
const lines = xi0.map((x) => {
  const cells = aic2.flatMap((a) => {
    const r = rows.find((q) => q[0] === x && q[1] === a);
    return [r[2], r[3], r[4]].map((v) => v.toFixed(t.digits_after_point));
  });
  return `| ${x} | ${cells.join(' | ')} |`;
});
const old = text(t.file);
const head = old.indexOf('| ξ0 | V(AP)');
const sep = old.indexOf('\n', old.indexOf('\n', head) + 1) + 1;
let end = sep;
while (old.startsWith('| ', end)) end = old.indexOf('\n', end) + 1;
files.set(t.file, old.slice(0, sep) + lines.join('\n') + '\n' + old.slice(end));
console.log(`sweep table: ${lines.length} rows from ${t.csv}`);

for (const [file, body] of files) writeFileSync(join(root, file), body);
