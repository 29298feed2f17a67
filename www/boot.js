// The page's first script (a classic script at the top of <head>, before anything else loads):
// it starts what the first result waits for while the page's modules are still being fetched.
// The solver's wasm is fetched and compiled once (WebAssembly.compileStreaming), the pool's
// workers are started, each is sent the compiled module (a WebAssembly.Module is shared, not
// copied: one compile and one tier-up for all of them), and, when the page opens on the paper
// example (no link in the hash), the first multistart is sent to them at once, shared out as
// pool.js shares it. pool.js takes all of this over (globalThis.dgBoot): the workers, with the
// messages they sent meanwhile, and that first solve, which it hands to the page's first
// request for the same scenario (or cancels). Without this script pool.js does it all itself.
'use strict';

(() => {
  performance.mark('boot');
  const requested = Number(new URLSearchParams(location.search).get('workers'));
  const size = Math.max(1, Math.min(4, requested || navigator.hardwareConcurrency || 2));
  const base = document.currentScript.src;
  const wasmUrl = new URL('./pkg/diffusion_guidance_bg.wasm', base);

  // A server that does not send application/wasm (compileStreaming refuses the response) gets
  // the bytes compiled instead.
  async function compile() {
    try {
      return await WebAssembly.compileStreaming(fetch(wasmUrl));
    } catch (e) {
      if (!(e instanceof TypeError)) throw e;
      const response = await fetch(wasmUrl);
      if (!response.ok) throw new Error(`${wasmUrl.pathname}: ${response.status} ${response.statusText}`);
      return WebAssembly.compile(await response.arrayBuffer());
    }
  }
  const compiled = compile();
  compiled.then(
    () => performance.mark('wasm-compiled'),
    () => {},
  );

  // The paper example, as the page asks for it when no link names another scenario.
  const early = location.hash === '' ? { scenario: '{}', knownIc: false, ids: [], t0: 0 } : null;
  let nextId = 1;
  const workers = [];
  for (let w = 0; w < size; w++) {
    const worker = new Worker(new URL('./worker.js', base), { type: 'module' });
    // What the worker says before pool.js listens: kept, and handed over in order.
    const held = [];
    const hold = (event) => {
      if (event.type === 'error') event.preventDefault();
      held.push(event);
    };
    worker.onmessage = hold;
    worker.onerror = hold;
    worker.onmessageerror = hold;
    workers.push({ worker, held });
    const id = early ? nextId++ : 0;
    if (early) early.ids.push(id);
    compiled.then(
      (module) => {
        worker.postMessage({ type: 'module', module });
        if (!early) return;
        const shared = size > 1;
        worker.postMessage({ type: 'solve', id, scenario: early.scenario, knownIc: early.knownIc, multistart: true, first: shared ? w : undefined, stride: shared ? size : undefined, loop: true });
        if (w === 0) {
          early.t0 = performance.now();
          performance.mark('early-solve-sent');
        }
      },
      () => {},
    );
  }

  globalThis.dgBoot = { size, compiled, workers, early, nextId };
})();
