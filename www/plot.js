// Draws the actuator trajectories ξ_i(t) on a canvas: time across, position [0, 1] up.
// Redraws only when the data or the canvas size changed, at most once per frame.

const LINE_COLOURS = ['#1f77b4', '#d62728', '#2ca02c', '#9467bd', '#ff7f0e', '#17becf', '#8c564b', '#e377c2'];
const MARGIN = { left: 56, right: 14, top: 12, bottom: 34 };

export function createPlot(canvas) {
  const ctx = canvas.getContext('2d');
  let data = null; // {trajectory: rows of m positions at K+1 equally spaced times, horizon}
  let frame = 0;

  function schedule() {
    if (!frame) frame = requestAnimationFrame(render);
  }

  function render() {
    frame = 0;
    const dpr = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(canvas.clientWidth * dpr));
    const height = Math.max(1, Math.round(canvas.clientHeight * dpr));
    if (canvas.width !== width || canvas.height !== height) {
      canvas.width = width;
      canvas.height = height;
    }
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    const w = width / dpr;
    const h = height / dpr;
    ctx.clearRect(0, 0, w, h);

    const style = getComputedStyle(canvas);
    const ink = style.color;
    const left = MARGIN.left;
    const top = MARGIN.top;
    const plotW = Math.max(1, w - MARGIN.left - MARGIN.right);
    const plotH = Math.max(1, h - MARGIN.top - MARGIN.bottom);
    const px = (s) => left + s * plotW; // s = t / t_f
    const py = (xi) => top + (1 - xi) * plotH;

    ctx.font = `12px ${style.fontFamily}`;
    ctx.fillStyle = ink;
    ctx.strokeStyle = ink;
    ctx.globalAlpha = 0.18;
    ctx.lineWidth = 1;
    ctx.beginPath();
    for (let i = 0; i <= 4; i++) {
      ctx.moveTo(left, py(i / 4));
      ctx.lineTo(left + plotW, py(i / 4));
      ctx.moveTo(px(i / 4), top);
      ctx.lineTo(px(i / 4), top + plotH);
    }
    ctx.stroke();
    ctx.globalAlpha = 1;
    ctx.strokeRect(left, top, plotW, plotH);

    ctx.textAlign = 'right';
    ctx.textBaseline = 'middle';
    for (let i = 0; i <= 4; i++) ctx.fillText(String(i / 4), left - 6, py(i / 4));
    ctx.textAlign = 'center';
    ctx.textBaseline = 'top';
    const horizon = data?.horizon ?? 1;
    for (let i = 0; i <= 4; i++) ctx.fillText(formatTick((horizon * i) / 4), px(i / 4), top + plotH + 6);
    ctx.textBaseline = 'bottom';
    ctx.fillText('t', left + plotW / 2, h - 1);
    ctx.textBaseline = 'middle';
    ctx.fillText('ξ', 10, top + plotH / 2);

    const rows = data?.trajectory;
    if (!rows || rows.length < 2) return;
    const m = rows[0].length;
    ctx.lineWidth = 2;
    ctx.lineJoin = 'round';
    for (let i = 0; i < m; i++) {
      ctx.strokeStyle = LINE_COLOURS[i % LINE_COLOURS.length];
      ctx.beginPath();
      rows.forEach((row, k) => {
        const x = px(k / (rows.length - 1));
        const y = py(Math.min(1, Math.max(0, row[i])));
        if (k === 0) ctx.moveTo(x, y);
        else ctx.lineTo(x, y);
      });
      ctx.stroke();
    }
  }

  new ResizeObserver(schedule).observe(canvas);
  schedule();

  return {
    /** Shows `trajectory` (rows of actuator positions at equally spaced times over [0, horizon]). */
    show(trajectory, horizon) {
      data = { trajectory, horizon };
      schedule();
    },
  };
}

function formatTick(t) {
  return Number.isInteger(t) ? String(t) : String(Number(t.toPrecision(3)));
}
