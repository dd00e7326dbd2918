// Shading, framing, opening, undo/redo, view export: by buttons and by keys.

import type { Shading, ViewName } from '../viewer/viewer';
import { addShortcut } from './keys';

export interface ToolbarActions {
  setShading(s: Shading): void;
  frame(): void;
  /** The selected model, or all when none is. */
  frameSelected(): void;
  view(v: ViewName): void;
  open(): void;
}

/** Blender's numpad keys for the standard views (Ctrl: the opposite side). */
const VIEW_KEYS: [string, string, ViewName, ViewName | null][] = [
  ['1', 'Numpad1', 'front', 'back'],
  ['3', 'Numpad3', 'right', 'left'],
  ['7', 'Numpad7', 'top', 'bottom'],
  ['5', 'Numpad5', 'iso', null],
];

export function setupToolbar(root: HTMLElement, actions: ToolbarActions): { select(s: Shading): void } {
  const radios = [...root.querySelectorAll<HTMLInputElement>('input[name="shading"]')];
  const select = (s: Shading) => {
    for (const r of radios) r.checked = r.value === s;
    actions.setShading(s);
  };
  for (const r of radios) r.addEventListener('change', () => r.checked && select(r.value as Shading));
  root.querySelector('#frame')?.addEventListener('click', () => actions.frame());
  for (const b of root.querySelectorAll<HTMLButtonElement>('button[data-view]')) {
    b.addEventListener('click', () => actions.view(b.dataset.view as ViewName));
  }
  for (const [digit, code, view, opposite] of VIEW_KEYS) {
    addShortcut({ keys: `Numpad ${digit}`, key: digit, code, ctrl: false, label: `${view} view`, run: () => actions.view(view) });
    if (opposite) addShortcut({ keys: `Ctrl+Numpad ${digit}`, key: digit, code, ctrl: true, label: `${opposite} view`, run: () => actions.view(opposite) });
  }
  addShortcut({ keys: '1', key: '1', label: 'smooth shading', run: () => select('smooth') });
  addShortcut({ keys: '2', key: '2', label: 'flat shading', run: () => select('flat') });
  addShortcut({ keys: '3', key: '3', label: 'wireframe', run: () => select('wireframe') });
  addShortcut({ keys: 'F', key: 'f', label: 'frame the selected model (all when none is)', run: () => actions.frameSelected() });
  addShortcut({ keys: 'Numpad .', key: '.', code: 'NumpadDecimal', label: 'frame the selected model', run: () => actions.frameSelected() });
  addShortcut({ keys: 'Home', key: 'home', label: 'frame all models', run: () => actions.frame() });
  addShortcut({ keys: 'O', key: 'o', label: 'open OBJ files', run: () => actions.open() });
  return { select };
}
