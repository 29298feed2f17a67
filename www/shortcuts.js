// Page-wide keyboard shortcuts, and their list (which the About panel shows). They are off
// while the focus is in a text field, a text area or a select, where the keys are typing; the
// canvases with drag handles (interact.js) handle their own keys first.

/**
 * `keys`: KeyboardEvent.key values (letters in lower case; 'Mod+…' is Ctrl or ⌘ with it),
 * `names`: how the About panel writes them, `action`: the name of the handler it calls.
 */
export const SHORTCUTS = [
  { keys: ['k', ' '], names: ['k', 'Space'], action: 'togglePlay', does: 'play or pause the time player' },
  { keys: [',', 'ArrowLeft'], names: [',', '←'], action: 'back', does: 'step the time back one interval' },
  { keys: ['.', 'ArrowRight'], names: ['.', '→'], action: 'forward', does: 'step the time forward one interval' },
  { keys: ['s', 'Mod+Enter'], names: ['s', 'Ctrl + Enter', '⌘ + Enter'], action: 'solve', does: 'solve from the nine starts (Solve (multistart))' },
  { keys: ['Escape'], names: ['Escape'], action: 'cancel', does: 'cancel the running solve (also in a text field)' },
  { keys: ['?'], names: ['?'], action: 'help', does: 'open this panel at the shortcuts' },
];

/** Keys of the map and trajectory canvases (interact.js), listed beside the page-wide ones. */
export const CANVAS_KEYS = [
  { names: ['1–8'], does: 'pick the actuator the arrows move' },
  { names: ['↑', '↓'], does: 'move its start by 0.01 (Shift 0.1, Alt 0.001) and re-solve' },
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
