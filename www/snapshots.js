// A closed loop's snapshots as the worker hands them over (src/bindings/wasm.rs, `loop_to_js`):
// each a flat Float64Array with its shape, frames first — `field` [frames, points] (1D),
// `field_2d` [frames, rows (y), points (x)] (2D), `states` [times, N]. These read them without
// copying (subarray views). No DOM here: tests/e2e/snapshots.test.mjs runs them in Node.

/** The number of frames of a flat snapshot array of `shape`. */
export const frameCount = (shape) => shape?.[0] ?? 0;

/** Frame k (0-based) of a flat snapshot array of `shape`: a view of its numbers. */
export function frame(data, shape, k) {
  const size = shape.slice(1).reduce((a, b) => a * b, 1);
  if (!(Number.isInteger(k) && k >= 0 && k < shape[0])) throw new RangeError(`frame ${k} of ${shape[0]}`);
  return data.subarray(k * size, (k + 1) * size);
}

/** Frame k of a 2D field as rows (y from 0), each a view of `points` numbers (x from 0). */
export function fieldRows(sim, k) {
  const [, ny, nx] = sim.field_2d_shape;
  const f = frame(sim.field_2d, sim.field_2d_shape, k);
  return Array.from({ length: ny }, (_, j) => f.subarray(j * nx, (j + 1) * nx));
}

/** The 1D field on its grid at frame k (a view). */
export const lineField = (sim, k) => frame(sim.field, sim.field_shape, k);

/** Z(t_j), the state's N coefficients at time index j, as a plain array (it travels as JSON). */
export const stateAt = (sim, j) => Array.from(frame(sim.states, sim.states_shape, j));

/** The largest |v| of a typed array (1 when all are 0). */
export function absMaxOf(data) {
  let max = 0;
  for (let i = 0; i < data.length; i++) {
    const a = Math.abs(data[i]);
    if (a > max) max = a;
  }
  return max || 1;
}

/** The buffers of a closed loop's snapshots, to transfer with the message that carries it. */
export function snapshotBuffers(loop) {
  const sim = loop?.simulation;
  if (!sim) return [];
  return [sim.field, sim.field_2d, sim.states].filter((a) => ArrayBuffer.isView(a)).map((a) => a.buffer);
}
