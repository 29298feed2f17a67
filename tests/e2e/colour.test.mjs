// The field map's diverging colour map (www/chart.js `diverging`, after ColorBrewer's RdBu)
// read with red–green colour blindness. Each colour is passed through the simulations of
// protanopia and deuteranopia of Machado, Oliveira and Fernandes (2009, severity 1, on linear
// RGB) and compared in CIELAB:
//   - the sign is seen: z and −z of the same size stay far apart (ΔE*ab ≥ 20 from |z| = 0.25 up);
//   - the size is seen: on each side the lightness L* falls steadily from 0 to ±1, so the
//     magnitude reads from lightness alone, whatever the hue looks like;
//   - neighbouring levels (0.25 apart) stay apart (ΔE*ab ≥ 8).
// Runs in Node (no browser): `node --test tests/e2e/colour.test.mjs`.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { diverging } from '../../www/chart.js';

const MACHADO = {
  protanopia: [
    [0.152286, 1.052583, -0.204868],
    [0.114503, 0.786281, 0.099216],
    [-0.003882, -0.048116, 1.051998],
  ],
  deuteranopia: [
    [0.367322, 0.860646, -0.227968],
    [0.280085, 0.672501, 0.047413],
    [-0.01182, 0.04294, 0.968881],
  ],
  none: [
    [1, 0, 0],
    [0, 1, 0],
    [0, 0, 1],
  ],
};

const toLinear = (c) => {
  const v = c / 255;
  return v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4;
};

// sRGB (0–255) seen with `vision`, as CIELAB (D65).
function lab(rgb, vision) {
  const lin = rgb.map(toLinear);
  const m = MACHADO[vision];
  const [r, g, b] = m.map((row) => Math.min(1, Math.max(0, row[0] * lin[0] + row[1] * lin[1] + row[2] * lin[2])));
  const x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
  const y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
  const z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
  const f = (t) => (t > 216 / 24389 ? Math.cbrt(t) : (24389 / 27 * t + 16) / 116);
  return [116 * f(y) - 16, 500 * (f(x) - f(y)), 200 * (f(y) - f(z))];
}
const deltaE = (p, q) => Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]);

for (const vision of ['none', 'protanopia', 'deuteranopia']) {
  test(`the diverging map keeps sign and size apart with ${vision === 'none' ? 'normal colour vision' : vision}`, (t) => {
    const seen = (s) => lab(diverging(s), vision);
    for (const s of [0.25, 0.5, 0.75, 1]) {
      const d = deltaE(seen(-s), seen(s));
      t.diagnostic(`|z| = ${s}: ΔE(−z, z) = ${d.toFixed(1)}`);
      assert.ok(d >= 20, `z = ±${s} look alike (ΔE ${d.toFixed(1)})`);
    }
    for (const side of [-1, 1]) {
      let previous = seen(0);
      for (let k = 1; k <= 20; k++) {
        const next = seen((side * k) / 20);
        assert.ok(next[0] < previous[0], `L* does not fall at z = ${(side * k) / 20}: ${previous[0].toFixed(1)} → ${next[0].toFixed(1)}`);
        previous = next;
      }
      for (let k = 0; k < 4; k++) {
        const d = deltaE(seen((side * k) / 4), seen((side * (k + 1)) / 4));
        assert.ok(d >= 8, `z = ${(side * k) / 4} and ${(side * (k + 1)) / 4} look alike (ΔE ${d.toFixed(1)})`);
      }
    }
  });
}
