// The readers of a closed loop's flat snapshots (www/snapshots.js), in Node without a browser:
// a frame is the numbers of its place in the flat array (frame-major, then y, then x), as a
// view that shares the array's buffer; a frame outside the shape is refused; and the buffers a
// worker transfers are exactly the snapshots' own.
//
//   node --test tests/e2e/snapshots.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { absMaxOf, fieldRows, frame, frameCount, lineField, snapshotBuffers, stateAt } from '../../www/snapshots.js';

// A 2D field whose value at (frame k, row y, column x) encodes its indices: 100k + 10y + x.
const [K, NY, NX] = [3, 2, 4];
const field2d = Float64Array.from({ length: K * NY * NX }, (_, i) => {
  const k = Math.floor(i / (NY * NX));
  const y = Math.floor((i % (NY * NX)) / NX);
  return 100 * k + 10 * y + (i % NX);
});

test('a 2D frame is its rows by y, each row by x, viewing the flat array', () => {
  const sim = { field_2d: field2d, field_2d_shape: [K, NY, NX] };
  assert.equal(frameCount(sim.field_2d_shape), K);
  for (let k = 0; k < K; k++) {
    const rows = fieldRows(sim, k);
    assert.equal(rows.length, NY);
    rows.forEach((row, y) => assert.deepEqual(Array.from(row), Array.from({ length: NX }, (_, x) => 100 * k + 10 * y + x)));
    assert.equal(rows[0].buffer, field2d.buffer, 'a view, not a copy');
  }
  assert.equal(absMaxOf(field2d), 213);
});

test('a 1D frame and a state are the rows of their shapes; a frame outside the shape is refused', () => {
  const sim = {
    field: Float64Array.from([1, 2, 3, -7, 5, 6]),
    field_shape: [2, 3],
    states: Float64Array.from([0.5, 0.25, -1, 2]),
    states_shape: [2, 2],
  };
  assert.deepEqual(Array.from(lineField(sim, 1)), [-7, 5, 6]);
  assert.deepEqual(stateAt(sim, 1), [-1, 2]);
  assert.ok(Array.isArray(stateAt(sim, 0)), 'a state travels as JSON: a plain array');
  assert.equal(absMaxOf(sim.field), 7);
  assert.equal(absMaxOf(new Float64Array(4)), 1, 'an all-zero field scales as 1');
  for (const k of [-1, 2, 0.5, NaN]) assert.throws(() => frame(sim.field, sim.field_shape, k), RangeError, `frame ${k}`);
});

test("the buffers transferred are the snapshots' own, and none without a simulation", () => {
  const loop = { simulation: { field: new Float64Array(2), field_2d: field2d, states: new Float64Array(3), norms: [1, 2] }, parked: { total: 1 } };
  const buffers = snapshotBuffers(loop);
  assert.deepEqual(buffers, [loop.simulation.field.buffer, field2d.buffer, loop.simulation.states.buffer]);
  assert.deepEqual(snapshotBuffers({}), []);
  // A transfer detaches them: what the worker posted is the page's alone.
  const { port1, port2 } = new MessageChannel();
  const copy = new Float64Array([1, 2, 3]);
  port1.postMessage({ simulation: { states: copy } }, snapshotBuffers({ simulation: { states: copy } }));
  assert.equal(copy.length, 0, 'the sender no longer holds the numbers');
  port1.close();
  port2.close();
});
