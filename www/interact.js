// Pointer and keyboard input on the views that show the actuator starts at t = 0: drag a dot
// (mouse, pen or touch) to move a start; press or drag elsewhere to scrub time; keys pick an
// actuator, move it and step through time.

/**
 * @param view   a view from views.js whose last draw left `view.handles` = {rect, x, y, px}
 * @param hooks  {starts(), selected(), select(i), move(i, xi, final), scrub(t), step(dk), togglePlay()}
 */
export function attachStartDragging(view, hooks) {
  const canvas = view.canvas;
  let drag = null; // {pointerId, kind: 'start' | 'time', index}

  const local = (event) => {
    const box = canvas.getBoundingClientRect();
    return { px: event.clientX - box.left, py: event.clientY - box.top };
  };

  function handleAt(px, py, slop) {
    const h = view.handles;
    if (!h) return -1;
    let best = -1;
    let bestD = slop;
    hooks.starts().forEach((xi, i) => {
      if (!Number.isFinite(xi)) return;
      const d = Math.hypot(px - h.px, py - h.y(Math.min(1, Math.max(0, xi))));
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    });
    return best;
  }

  const xiAt = (py) => {
    const h = view.handles;
    return Math.min(1, Math.max(0, h.y.invert(py)));
  };
  const tAt = (px) => {
    const h = view.handles;
    const [t0, t1] = h.x.domain;
    return Math.min(t1, Math.max(t0, h.x.invert(px)));
  };
  const inside = (px, py) => {
    const r = view.handles?.rect;
    return r && px >= r.x && px <= r.x + r.w && py >= r.y && py <= r.y + r.h;
  };

  canvas.addEventListener('pointerdown', (event) => {
    if (event.button !== 0 || !view.handles || view.handles.square) return;
    const { px, py } = local(event);
    const slop = event.pointerType === 'touch' ? 24 : 14;
    const index = handleAt(px, py, slop);
    if (index >= 0) {
      drag = { pointerId: event.pointerId, kind: 'start', index };
      hooks.select(index);
    } else if (inside(px, py)) {
      drag = { pointerId: event.pointerId, kind: 'time' };
      hooks.scrub(tAt(px));
    } else {
      return;
    }
    try {
      canvas.setPointerCapture(event.pointerId);
    } catch {
      // The pointer is already gone (released before this handler ran); the drag still works.
    }
    canvas.dataset.dragging = drag.kind;
    event.preventDefault();
  });

  canvas.addEventListener('pointermove', (event) => {
    const { px, py } = local(event);
    if (view.handles?.square) return;
    if (!drag) {
      canvas.style.cursor = handleAt(px, py, 14) >= 0 ? 'grab' : inside(px, py) ? 'col-resize' : '';
      return;
    }
    if (event.pointerId !== drag.pointerId) return;
    if (drag.kind === 'start') hooks.move(drag.index, xiAt(py), false);
    else hooks.scrub(tAt(px));
  });

  const end = (event) => {
    if (!drag || event.pointerId !== drag.pointerId) return;
    // A cancelled pointer (the browser took the gesture) ends the drag where it had got to: the
    // last edit is final, so the result and the link follow it.
    if (drag.kind === 'start') hooks.move(drag.index, event.type === 'pointerup' ? xiAt(local(event).py) : hooks.starts()[drag.index], true);
    drag = null;
    delete canvas.dataset.dragging;
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);

  canvas.addEventListener('keydown', (event) => {
    if (view.handles?.square) return;
    const m = hooks.starts().length;
    const i = hooks.selected();
    if (/^[1-8]$/.test(event.key) && Number(event.key) <= m) {
      hooks.select(Number(event.key) - 1);
    } else if (event.key === 'ArrowUp' || event.key === 'ArrowDown') {
      const xi = hooks.starts()[i];
      if (!Number.isFinite(xi)) return;
      const step = (event.shiftKey ? 0.1 : event.altKey ? 0.001 : 0.01) * (event.key === 'ArrowUp' ? 1 : -1);
      hooks.move(i, Math.min(1, Math.max(0, xi + step)), true);
    } else if (event.key === 'ArrowLeft' || event.key === 'ArrowRight') {
      hooks.step(event.key === 'ArrowRight' ? 1 : -1);
    } else if (event.key === ' ') {
      hooks.togglePlay();
    } else {
      return;
    }
    event.preventDefault();
  });
}

/**
 * The same on the square of a 2D view (`view.handles` = {rect, x, y, square: true}, starts as
 * [x, y]): drag a dot anywhere in the square; 1–8 pick an actuator, the arrows move its start
 * (←/→ in x, ↑/↓ in y; Shift 0.1, Alt 0.001), `,` and `.` step the time, Space plays.
 * @param hooks  {starts(), selected(), select(i), move(i, [x, y], final), step(dk), togglePlay()}
 */
export function attachSquareDragging(view, hooks) {
  const canvas = view.canvas;
  let drag = null; // {pointerId, index}
  const on = () => Boolean(view.handles?.square);
  const clamp = (v) => Math.min(1, Math.max(0, v));
  const local = (event) => {
    const box = canvas.getBoundingClientRect();
    return { px: event.clientX - box.left, py: event.clientY - box.top };
  };
  function handleAt(px, py, slop) {
    const h = view.handles;
    let best = -1;
    let bestD = slop;
    hooks.starts().forEach((s, i) => {
      if (!Array.isArray(s) || !s.every(Number.isFinite)) return;
      const d = Math.hypot(px - h.x(clamp(s[0])), py - h.y(clamp(s[1])));
      if (d <= bestD) {
        best = i;
        bestD = d;
      }
    });
    return best;
  }
  const at = ({ px, py }) => [clamp(view.handles.x.invert(px)), clamp(view.handles.y.invert(py))];

  canvas.addEventListener('pointerdown', (event) => {
    if (event.button !== 0 || !on()) return;
    const index = handleAt(...Object.values(local(event)), event.pointerType === 'touch' ? 24 : 14);
    if (index < 0) return;
    drag = { pointerId: event.pointerId, index };
    hooks.select(index);
    try {
      canvas.setPointerCapture(event.pointerId);
    } catch {
      // The pointer is already gone; the drag still works.
    }
    canvas.dataset.dragging = 'start';
    event.preventDefault();
  });
  canvas.addEventListener('pointermove', (event) => {
    if (!on()) return;
    const p = local(event);
    if (!drag) {
      canvas.style.cursor = handleAt(p.px, p.py, 14) >= 0 ? 'grab' : '';
      return;
    }
    if (event.pointerId === drag.pointerId) hooks.move(drag.index, at(p), false);
  });
  const end = (event) => {
    if (!drag || event.pointerId !== drag.pointerId) return;
    hooks.move(drag.index, event.type === 'pointerup' ? at(local(event)) : hooks.starts()[drag.index], true); // (as above)
    drag = null;
    delete canvas.dataset.dragging;
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);

  canvas.addEventListener('keydown', (event) => {
    if (!on()) return;
    const m = hooks.starts().length;
    const i = hooks.selected();
    const arrows = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (/^[1-8]$/.test(event.key) && Number(event.key) <= m) {
      hooks.select(Number(event.key) - 1);
    } else if (arrows[event.key]) {
      const s = hooks.starts()[i];
      if (!Array.isArray(s) || !s.every(Number.isFinite)) return;
      const step = event.shiftKey ? 0.1 : event.altKey ? 0.001 : 0.01;
      const [dx, dy] = arrows[event.key];
      hooks.move(i, [clamp(s[0] + dx * step), clamp(s[1] + dy * step)], true);
    } else if (event.key === ',' || event.key === '.') {
      hooks.step(event.key === '.' ? 1 : -1);
    } else if (event.key === ' ') {
      hooks.togglePlay();
    } else {
      return;
    }
    event.preventDefault();
  });
}
