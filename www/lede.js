// The page's subtitle names the model of the scenario being edited: the interval or the
// square, with or without flow (the library's complete scenario has `dimension` only in 2D,
// and `advection` a number in 1D, [v_x, v_y] in 2D).

import { $ } from './format.js';
import { t } from './i18n.js';

/** The subtitle's description of the model of a complete scenario. */
export function describeModel(complete) {
  const square = (complete.dimension ?? 1) === 2;
  const v = complete.advection ?? 0;
  const flow = Array.isArray(v) ? v.some((c) => c !== 0) : v !== 0;
  if (square) {
    return t(flow ? 'lede.2d.flow' : 'lede.2d');
  }
  return t(flow ? 'lede.1d.flow' : 'page.lede-model');
}

export function setupLede(app) {
  const el = $('lede-model');
  app.store.watch(['edit'], ({ edit }) => {
    const text = describeModel(edit.complete);
    if (el.textContent !== text) el.textContent = text;
  });
}
