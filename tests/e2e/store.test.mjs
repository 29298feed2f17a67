// The page's store (www/store.js), in Node without a browser: a subscriber is told of each
// change with the fields that changed, not of a patch that changes nothing, and no more once
// it has unsubscribed; a set made while subscribers are told reaches every subscriber after.
//
//   node --test tests/e2e/store.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { createStore } from '../../www/store.js';

test('a subscriber is told each change with the fields that changed, and the new state', () => {
  const store = createStore({ time: 0, result: null });
  const seen = [];
  store.subscribe((state, changed) => seen.push([state.time, [...changed]]));
  assert.equal(store.set({ time: 3 }), true);
  store.update((s) => ({ time: s.time + 1, result: 'r' }));
  assert.deepEqual(seen, [
    [3, ['time']],
    [4, ['time', 'result']],
  ]);
  assert.deepEqual(store.get(), { time: 4, result: 'r' });
  assert.ok(Object.isFrozen(store.get()), 'a state is never changed in place');
});

test('a patch of equal values tells no one; another object is a change', () => {
  const a = { k: 1 };
  const store = createStore({ time: 2, result: a, nan: NaN });
  let calls = 0;
  store.subscribe(() => (calls += 1));
  assert.equal(store.set({ time: 2, result: a, nan: NaN }), false);
  assert.equal(store.set({}), false);
  assert.equal(calls, 0);
  store.set({ result: { k: 1 } });
  assert.equal(calls, 1, 'an equal-looking but other object has changed');
});

test('an unsubscribed function is not told; the others still are', () => {
  const store = createStore({ time: 0 });
  const told = { a: 0, b: 0 };
  const offA = store.subscribe(() => (told.a += 1));
  store.subscribe(() => (told.b += 1));
  store.set({ time: 1 });
  assert.equal(offA(), true);
  store.set({ time: 2 });
  assert.deepEqual(told, { a: 1, b: 2 });
});

test('watch calls only on its fields', () => {
  const store = createStore({ time: 0, selected: 0 });
  const times = [];
  store.watch(['time'], (s) => times.push(s.time));
  store.set({ selected: 1 });
  store.set({ time: 5, selected: 2 });
  assert.deepEqual(times, [5]);
});

test('a set inside a subscriber is seen at once and told to everyone in a round after', () => {
  const store = createStore({ result: null, time: 9 });
  // The player's rule: a new result clamps the time to its horizon.
  store.watch(['result'], (s) => store.set({ time: Math.min(s.time, s.result.K) }));
  const seen = [];
  store.subscribe((s, changed) => seen.push([[...changed].join(), s.time]));
  store.set({ result: { K: 4 } });
  assert.equal(store.get().time, 4);
  // The second subscriber saw the clamped time already in the first round, and is told of
  // the time in a round of its own.
  assert.deepEqual(seen, [
    ['result', 4],
    ['time', 4],
  ]);
});
