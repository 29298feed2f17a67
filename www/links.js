// The share link in the address bar, the full explorer's link (in the embed view), the JSON
// box and the preset select: they follow every valid edit (the store's `edit`) and the open
// lesson step (`lesson`). Opening a link (its scenario, its flags) and refusing one the page
// cannot use, with the banner saying why. The projector mode and the embed view are the
// store's `present` and `embed`.

import { FOLLOW_QUIET_MS } from './app.js';
import { $ } from './format.js';
import { language, languageChosen, libraryMessage, t } from './i18n.js';
import { stepName, stepNamed } from './lessons.js';
import { LinkError, PRESETS, decodeLink, diffFromDefaults, encodeLink, hasEmbedFlag, hasPresentFlag, oversize, presetIndex, sizeMessage, withFlags } from './scenario.js';

/** Returns {openLink(fallback), setPresent(on)}: see below. */
export function setupLinks(app) {
  const { store } = app;
  const ui = { preset: $('preset'), caption: $('preset-caption'), openFull: $('open-full'), json: $('scenario-json'), jsonError: $('json-error') };
  let linkSeq = 0;
  let shown = null; // the last valid scenario and problem, for a link rewritten by a flag

  // The select names the preset the shown scenario is (after any edit or link), or none.
  function showPreset(index) {
    ui.preset.value = index < 0 ? '' : String(index);
    ui.caption.textContent = index < 0 ? t('preset.edited') : PRESETS[index].caption;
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
      ui.jsonError.textContent = t('json.too-large', { size: sizeMessage(size) });
      ui.jsonError.hidden = false;
      return;
    }
    app.loadScenario(text, app.editor.knownIc, { cold: true, errorAt: ui.jsonError });
  });
  $('copy-link').addEventListener('click', async () => {
    try {
      await navigator.clipboard.writeText(location.href);
      app.setProgress(t('link.copied'), 'done');
    } catch {
      app.setProgress(t('link.copy-this', { href: location.href }));
    }
  });

  // The link: the scenario (what differs from the defaults), then the flags. A lesson step
  // whose scenario is shown unchanged is named by the step alone (#lesson=3, #lesson=2d-1).
  async function writeLink() {
    if (!shown) return;
    const seq = ++linkSeq;
    const { diff, knownIc } = shown;
    const { lesson, present, embed } = store.get(); // lesson: the open step {lesson, step}, which the link names
    const step = lesson === null ? null : app.lessons.stepAt(lesson);
    const asStep = step && JSON.stringify(step.scenario) === JSON.stringify(diff) && step.knownIc === knownIc;
    const hash = asStep ? '' : await encodeLink(diff, knownIc);
    if (seq !== linkSeq) return;
    const base = `${location.pathname}${location.search}`;
    const flags = [lesson === null ? '' : `lesson=${stepName(lesson)}`, present ? 'present' : '', languageChosen() ? `lang=${language()}` : ''];
    const full = withFlags(hash, flags);
    ui.openFull.href = `${base}${full ? `#${full}` : ''}`;
    const hashShown = withFlags(hash, [...flags, embed ? 'embed' : '']);
    const url = `${base}${hashShown ? `#${hashShown}` : ''}`;
    if (url !== `${base}${location.hash}`) history.replaceState(null, '', url);
  }
  // While a start is dragged (up to 20 re-solves a second), the link and the JSON box wait
  // for the drag's last edit, or FOLLOW_QUIET_MS without one (a cancelled pointer):
  // compressing the link took a sixth of the page's script time during a drag.
  let followTimer = 0;
  store.watch(['edit'], ({ edit: { complete, knownIc }, following }) => {
    clearTimeout(followTimer);
    if (following) {
      followTimer = setTimeout(() => showScenario(complete, knownIc), FOLLOW_QUIET_MS);
      return;
    }
    showScenario(complete, knownIc);
  });
  function showScenario(complete, knownIc) {
    const diff = diffFromDefaults(complete);
    if (document.activeElement !== ui.json) ui.json.value = JSON.stringify(diff, null, 1);
    showPreset(presetIndex(diff, knownIc));
    shown = { diff, knownIc };
    writeLink();
  }
  store.watch(['lesson', 'present'], writeLink);

  // The projector mode (a link's &present flag, or the Present button).
  function setPresent(on) {
    store.set({ present: on });
  }
  setPresent(hasPresentFlag(location.hash));

  // The embed view (a link's &embed flag): the views without the editor, for an iframe.
  function setEmbed(on) {
    store.set({ embed: on });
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
      const why = e instanceof LinkError ? e.message : t('link.undecodable');
      app.banner.show(t('link.refused', { why, fallback }));
      return false;
    }
    if (!link) return false;
    if (link.present !== store.get().present) setPresent(link.present);
    // A lesson step: its own scenario, unless the link carries an edit of it.
    const at = link.lesson === null ? null : stepNamed(link.lesson);
    if (at) {
      if (link.text === null) return app.lessons.open(at);
      app.lessons.open(at, { load: false });
    }
    const unknown = link.unknown.length ? t(link.unknown.length === 1 ? 'link.unknown.one' : 'link.unknown.other', { parts: quoted(link.unknown) }) : '';
    if (link.text === null) {
      if (unknown) app.banner.show(t('link.no-scenario', { unknown, fallback }));
      return false;
    }
    const v = await app.pool.validate(link.text, link.knownIc).catch(() => ({ ok: false, message: t('link.solver-stopped') }));
    if (!v.ok) {
      app.banner.show(t('link.invalid', { message: libraryMessage(v.message), fallback }));
      return false;
    }
    if (unknown) app.banner.show(t(link.unknown.length === 1 ? 'link.loaded-unknown.one' : 'link.loaded-unknown.other', { unknown }));
    else app.banner.hide();
    return app.loadScenario(link.text, link.knownIc, { cold: true });
  }
  return { openLink, setPresent };
}

// '"a"', '"a", "b"', '"a", "b" and 3 more': names from a link, for a message (shown as text).
function quoted(names) {
  const shown = names.slice(0, 2).map((n) => `"${n}"`).join(', ');
  return names.length > 2 ? t('link.names.more', { names: shown, n: names.length - 2 }) : shown;
}
