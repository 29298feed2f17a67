// Page-wide keyboard shortcuts, and their list (which the About panel shows). They are off
// while the focus is in a text field, a text area or a select, where the keys are typing; the
// canvases with drag handles (interact.js) handle their own keys first.

import { t } from './i18n.js';

/**
 * `keys`: KeyboardEvent.key values (letters in lower case; 'Mod+…' is Ctrl or ⌘ with it),
 * `names`: how the About panel writes them, `action`: the name of the handler it calls.
 */
export const SHORTCUTS = [
  { keys: ['k', ' '], names: ['k', t('keys.space')], action: 'togglePlay', does: t('shortcut.play') },
  { keys: [',', 'ArrowLeft'], names: [',', '←'], action: 'back', does: t('shortcut.back') },
  { keys: ['.', 'ArrowRight'], names: ['.', '→'], action: 'forward', does: t('shortcut.forward') },
  { keys: ['s', 'Mod+Enter'], names: ['s', t('keys.ctrl-enter'), '⌘ + Enter'], action: 'solve', does: t('shortcut.solve') },
  { keys: ['Escape'], names: ['Escape'], action: 'cancel', does: t('shortcut.cancel') },
  { keys: ['?'], names: ['?'], action: 'help', does: t('shortcut.help') },
];

/** Keys of the map and trajectory canvases (interact.js), listed beside the page-wide ones. */
export const CANVAS_KEYS = [
  { names: ['1–8'], does: t('shortcut.pick') },
  { names: ['↑', '↓'], does: t('shortcut.move') },
];

const TEXT_ENTRY = 'textarea, select, [contenteditable]:not([contenteditable="false"])';
const NOT_TYPING = new Set(['checkbox', 'radio', 'range', 'button', 'submit', 'reset']);
// Where Space and the arrows already mean something (press a button, move a slider).
const OWN_KEYS = 'button, a[href], summary, input, [role="button"]';

const byKey = new Map(SHORTCUTS.flatMap((s) => s.keys.map((k) => [k, s.action])));

function keyOf(event) {
  const key = event.key.length === 1 ? event.key.toLowerCase() : event.key;
  if (event.ctrlKey || event.metaKey) return event.altKey ? null : `Mod+${key}`;
  return event.altKey ? null : key;
}

const typing = (el) => el.closest(TEXT_ENTRY) !== null || (el.tagName === 'INPUT' && !NOT_TYPING.has(el.type));

/**
 * Calls `actions[action]()` for a shortcut pressed anywhere in `root` (the document). An open
 * modal dialog keeps its own keys: only 'help' works there.
 */
export function attachShortcuts(root, actions) {
  root.addEventListener('keydown', (event) => {
    if (event.defaultPrevented || event.isComposing) return;
    const action = byKey.get(keyOf(event));
    if (!action) return;
    const target = event.target instanceof Element ? event.target : document.body;
    if (action !== 'cancel' && typing(target)) return;
    if (target.closest('dialog[open]') && action !== 'help') return;
    if ((event.key === ' ' || event.key.startsWith('Arrow')) && target.closest(OWN_KEYS)) return;
    event.preventDefault();
    actions[action]();
  });
}
