// A store: one value (an object of named fields) that changes only through `set`, and tells
// its subscribers when it has changed — the shape of Svelte's `writable`, with the fields that
// changed named. The page keeps what it shows in one (app.js); the PNG buttons' registry of
// charts is another (chart.js). No DOM here, so the tests run it in Node (tests/e2e/store.test.mjs).
//
//   const store = createStore({ time: 0, result: null });
//   const off = store.subscribe((state, changed) => { if (changed.has('time')) … });
//   store.set({ time: 3 });        // tells every subscriber: the fields whose value changed
//   store.update((s) => ({ time: s.time + 1 }));
//   store.get().time;              // 4
//   off();                          // no more calls
//
// A field has changed when its new value is not Object.is its old one: a patch of equal values
// tells no one, and a field holding an object changes when it holds another object (a view
// that mutated what it was given would not be told). The state object is frozen and replaced
// on each change, so a subscriber may keep the one it was given.
//
// A `set` made by a subscriber while the others are being told is applied at once (`get()`
// returns it); its subscribers are told after the current round, in a round of their own.

/**
 * @template {object} T
 * @param {T} initial
 * @returns {{get(): T, set(patch: Partial<T>): boolean, update(fn: (state: T) => Partial<T>): boolean,
 *           subscribe(fn: (state: T, changed: Set<string>) => void): () => void,
 *           watch(keys: string[], fn: (state: T, changed: Set<string>) => void): () => void}}
 */
export function createStore(initial) {
  let state = Object.freeze({ ...initial });
  const subscribers = new Set();
  let queued = null; // fields changed since the round being told began (null: no round)

  function tell(changed) {
    queued = new Set();
    try {
      for (let keys = changed; keys.size > 0; keys = queued, queued = new Set()) {
        for (const fn of [...subscribers]) if (subscribers.has(fn)) fn(state, keys);
      }
    } finally {
      queued = null;
    }
  }

  function set(patch) {
    const changed = new Set(Object.keys(patch).filter((k) => !Object.is(state[k], patch[k])));
    if (changed.size === 0) return false;
    state = Object.freeze({ ...state, ...patch });
    if (queued) for (const k of changed) queued.add(k);
    else tell(changed);
    return true;
  }

  return {
    get: () => state,
    set,
    update: (fn) => set(fn(state)),
    subscribe(fn) {
      subscribers.add(fn);
      return () => subscribers.delete(fn);
    },
    /** subscribe, called only when one of `keys` has changed. */
    watch(keys, fn) {
      return this.subscribe((s, changed) => {
        if (keys.some((k) => changed.has(k))) fn(s, changed);
      });
    },
  };
}
