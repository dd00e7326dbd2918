// Shading, framing, opening, undo/redo, view export: by buttons and by keys.

import type { Shading } from '../viewer/viewer';
import { addShortcut } from './keys';

export interface ToolbarActions {
  setShading(s: Shading): void;
  frame(): void;
  open(): void;
}

export function setupToolbar(root: HTMLElement, actions: ToolbarActions): { select(s: Shading): void } {
  const radios = [...root.querySelectorAll<HTMLInputElement>('input[name="shading"]')];
  const select = (s: Shading) => {
    for (const r of radios) r.checked = r.value === s;
    actions.setShading(s);
  };
  for (const r of radios) r.addEventListener('change', () => r.checked && select(r.value as Shading));
  root.querySelector('#frame')?.addEventListener('click', () => actions.frame());
  addShortcut({ keys: '1', key: '1', label: 'smooth shading', run: () => select('smooth') });
  addShortcut({ keys: '2', key: '2', label: 'flat shading', run: () => select('flat') });
  addShortcut({ keys: '3', key: '3', label: 'wireframe', run: () => select('wireframe') });
  addShortcut({ keys: 'F', key: 'f', label: 'frame all models', run: () => actions.frame() });
  addShortcut({ keys: 'O', key: 'o', label: 'open OBJ files', run: () => actions.open() });
  return { select };
}
