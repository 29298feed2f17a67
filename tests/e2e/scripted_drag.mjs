// The scripted drag of tests/e2e/bench.mjs (e), tests/e2e/drag_probe.mjs and
// tests/e2e/bench2d_drag.mjs, run inside the page by `page.evaluate(scriptedDrag, [from, to,
// ms])`: a pointer pressed on the map at `from`, moved once an animation frame (as a mouse
// reports, 60–125 moves a second) in a straight line to `to` over `ms` milliseconds (default
// one second), and let go there. Playwright's mouse.move reached the page about 20 times a
// second here (each move a round trip, while a worker takes a core), which capped the
// results. Resolves to {dragStart, dragEnd, moves} (performance.now() times).
export async function scriptedDrag([a, b, ms = 1000]) {
  const map = document.getElementById('map');
  const event = (type, p, buttons = 1) =>
    map.dispatchEvent(new PointerEvent(type, { bubbles: true, cancelable: true, pointerId: 1, pointerType: 'mouse', isPrimary: true, clientX: p.x, clientY: p.y, button: 0, buttons }));
  event('pointerdown', a);
  const t0 = performance.now();
  let count = 0;
  await new Promise((resolve) => {
    const frame = () => {
      const f = Math.min(1, (performance.now() - t0) / ms);
      event('pointermove', { x: a.x + (b.x - a.x) * f, y: a.y + (b.y - a.y) * f });
      count += 1;
      if (f >= 1) resolve();
      else requestAnimationFrame(frame);
    };
    requestAnimationFrame(frame);
  });
  const t1 = performance.now();
  event('pointerup', b, 0);
  return { dragStart: t0, dragEnd: t1, moves: count };
}
