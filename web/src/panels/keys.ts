// Every keyboard shortcut in one registry: one listener dispatches them and the help overlay
// (?) lists them, so the two can never disagree. Keys follow the three.js editor where it has
// one (W/E/R transform modes, Delete, Ctrl+Z / Ctrl+Shift+Z).

export interface Shortcut {
  /** As shown in the help, e.g. "Ctrl+Z". */
  keys: string;
  label: string;
  /** Matched against `KeyboardEvent.key` (case-insensitive) and the modifiers. */
  key: string;
  /** Matched against `KeyboardEvent.code` instead when given (numpad keys, whose `key` is the
   * same digit as the top row's). */
  code?: string;
  ctrl?: boolean;
  shift?: boolean;
  run: () => void;
}

const registry: Shortcut[] = [];

export function addShortcut(s: Shortcut): void {
  registry.push(s);
}

export function shortcuts(): readonly Shortcut[] {
  return registry;
}

/** Mouse actions, for the help overlay. */
export const MOUSE: [string, string][] = [
  ['Drag', 'orbit'],
  ['Right-drag', 'pan'],
  ['Wheel', 'zoom'],
  ['Click a model', 'select it'],
  ['Click empty space', 'deselect'],
  ['Double-click a model', 'focus on it'],
  ['Shift while dragging the gizmo', 'snap (15°, grid step, ×0.1 scale)'],
  ['Drop files', 'open them'],
];

/** Whether the key belongs to the field it was typed in. A number field holds a value of the
 * scene, not text worth a text undo: Ctrl shortcuts (undo, redo) there are the app's. */
function typing(target: EventTarget | null, ctrl: boolean): boolean {
  if (!(target instanceof HTMLElement)) return false;
  if (target instanceof HTMLInputElement) {
    if (ctrl && target.type === 'number') return false;
    return !['radio', 'checkbox', 'range', 'color', 'button'].includes(target.type);
  }
  return target instanceof HTMLTextAreaElement || target instanceof HTMLSelectElement || target.isContentEditable;
}

export function setupKeys(): void {
  document.addEventListener('keydown', (e) => {
    if (e.altKey || typing(e.target, e.ctrlKey || e.metaKey)) return;
    // A modal dialog (the help) keeps its own keys: Escape must close it, not deselect.
    if (document.querySelector('dialog[open]') && e.key !== '?') return;
    const ctrl = e.ctrlKey || e.metaKey;
    const key = e.key.toLowerCase();
    const mods = (r: Shortcut) => !!r.ctrl === ctrl && (r.shift === undefined || r.shift === e.shiftKey);
    const s = registry.find((r) => r.code === e.code && mods(r)) ?? registry.find((r) => r.code === undefined && r.key.toLowerCase() === key && mods(r));
    if (!s) return;
    e.preventDefault();
    s.run();
  });
}
