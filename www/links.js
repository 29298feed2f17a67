// The share link in the address bar, the full explorer's link (in the embed view), the JSON
// box and the preset select: they follow every valid edit ('scenario'). Opening a link (its
// scenario, its flags) and refusing one the page cannot use, with the banner saying why.

import { $ } from './format.js';
import { LinkError, PRESETS, decodeLink, diffFromDefaults, encodeLink, hasEmbedFlag, oversize, presetIndex, sizeMessage, withEmbed } from './scenario.js';

/** Returns {openLink(fallback)}: see below. */
export function setupLinks(app) {
  const ui = { preset: $('preset'), caption: $('preset-caption'), openFull: $('open-full'), json: $('scenario-json'), jsonError: $('json-error') };
  let linkSeq = 0;
  let embed = false;

  // The select names the preset the shown scenario is (after any edit or link), or none.
  function showPreset(index) {
    ui.preset.value = index < 0 ? '' : String(index);
    ui.caption.textContent = index < 0 ? 'Edited: not one of the presets.' : PRESETS[index].caption;
  }
  PRESETS.forEach((preset, i) => ui.preset.append(new Option(preset.name, String(i))));
  ui.preset.addEventListener('change', () => {
    const i = Number(ui.preset.value); // the "your own scenario" entry cannot be chosen
    showPreset(i);
    app.loadScenario(JSON.stringify(PRESETS[i].scenario), PRESETS[i].knownIc, { cold: true });
  });
  app.formatKnown.then(() => showPreset(presetIndex({}, false)));

  $('load-json').addEventListener('click', () => {
    ui.jsonError.hidden = true;
    const text = ui.json.value.trim() || '{}';
    const size = oversize(text);
    if (size !== null) {
      ui.jsonError.textContent = `The scenario is too large (${sizeMessage(size)}). Nothing was loaded.`;
      ui.jsonError.hidden = false;
      return;
    }
    app.loadScenario(text, app.editor.knownIc, { cold: true, errorAt: ui.jsonError });
  });
  $('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      app.setProgress('Link copied.', 'done');
    } catch {
      app.setProgress(`Copy this link: ${location.href}`);
    }
  });

  app.on('scenario', async (complete, knownIc) => {
    const seq = ++linkSeq;
    const diff = diffFromDefaults(complete);
    if (document.activeElement !== ui.json) ui.json.value = JSON.stringify(diff, null, 1);
    showPreset(presetIndex(diff, knownIc));
    const hash = await encodeLink(diff, knownIc);
    if (seq !== linkSeq) return;
    const base = `${location.pathname}${location.search}`;
    ui.openFull.href = `${base}${hash ? `#${hash}` : ''}`;
    const shown = embed ? withEmbed(hash) : hash;
    const url = `${base}${shown ? `#${shown}` : ''}`;
    if (url !== `${base}${location.hash}`) history.replaceState(null, '', url);
  });

  // The embed view (a link's &embed flag): the views without the editor, for an iframe.
  function setEmbed(on) {
    embed = on;
    document.body.toggleAttribute('data-embed', on);
    ui.openFull.hidden = !on;
  }
  setEmbed(hasEmbedFlag(location.hash)); // at once, so an iframe never shows the editor

  /**
   * Loads the scenario in the address bar's hash. Returns true when it was loaded; otherwise
   * (no scenario in the hash, or a refused one, whose reason the banner gives) the page keeps
   * `fallback` (what it shows, or the paper example on start-up).
   */
  async function openLink(fallback) {
    const hash = location.hash;
    setEmbed(hasEmbedFlag(hash));
    let link;
    try {
      link = await decodeLink(hash);
    } catch (e) {
      const why = e instanceof LinkError ? e.message : 'its data could not be decoded';
      app.banner.show(`The link was not loaded: ${why}. Showing ${fallback}.`);
      return false;
    }
    if (!link) return false;
    const unknown = link.unknown.length ? `this page does not know ${link.unknown.length === 1 ? 'this part' : 'these parts'} of it: ${quoted(link.unknown)}` : '';
    if (link.text === null) {
      if (unknown) app.banner.show(`The link holds no scenario (it has no z= or j= part; ${unknown}). Showing ${fallback}.`);
      return false;
    }
    const v = await app.pool.validate(link.text, link.knownIc).catch(() => ({ ok: false, message: 'the solver stopped' }));
    if (!v.ok) {
      app.banner.show(`The scenario in the link is not valid (${v.message}). Showing ${fallback}.`);
      return false;
    }
    if (unknown) app.banner.show(`The link's scenario is loaded, but ${unknown} (ignored; a newer release may use ${link.unknown.length === 1 ? 'it' : 'them'}).`);
    else app.banner.hide();
    return app.loadScenario(link.text, link.knownIc, { cold: true });
  }
  return { openLink };
}

// '"a"', '"a", "b"', '"a", "b" and 3 more': names from a link, for a message (shown as text).
function quoted(names) {
  const shown = names.slice(0, 2).map((n) => `"${n}"`).join(', ');
  return names.length > 2 ? `${shown} and ${names.length - 2} more` : shown;
}
