// The page's subtitle (www/lede.js), in Node without a browser: it names the model of the
// library's complete scenario, the interval or the square, with or without flow.
//
//   node --test tests/e2e/lede.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { describeModel } from '../../www/lede.js';

test('the subtitle names the interval or the square, and a flow where there is one', () => {
  // A complete 1D scenario has no dimension field; advection is a number in 1D, [v_x, v_y] in 2D.
  assert.match(describeModel({ advection: 0 }), /^a 1D diffusion process .* on \[0, 1\]$/);
  assert.match(describeModel({ advection: 0.5 }), /^a 1D diffusion–advection process .*− v ∂z\/∂x/);
  assert.match(describeModel({ dimension: 2, advection: [0, 0] }), /^a 2D diffusion process .* on the unit square/);
  assert.match(describeModel({ dimension: 2, advection: [0, -0.2] }), /^a 2D diffusion–advection process .*v·∇z/);
});
