// Shading and framing, by buttons and by keys (1/2/3, F), and the file-open key (O).

import type { Shading } from '../viewer/viewer';

export interface ToolbarActions {
  setShading(s: Shading): void;
  frame(): void;
  open(): void;
}

export function setupToolbar(root: HTMLElement, actions: ToolbarActions): void {
  const radios = [...root.querySelectorAll<HTMLInputElement>('input[name="shading"]')];
  const select = (s: Shading) => {
    for (const r of radios) r.checked = r.value === s;
    actions.setShading(s);
  };
  for (const r of radios) r.addEventListener('change', () => r.checked && select(r.value as Shading));
  root.querySelector('#frame')?.addEventListener('click', () => actions.frame());

  const keys: Record<string, () => void> = {
    '1': () => select('smooth'),
    '2': () => select('flat'),
    '3': () => select('wireframe'),
    f: () => actions.frame(),
    o: () => actions.open(),
  };
  document.addEventListener('keydown', (e) => {
    if (e.ctrlKey || e.metaKey || e.altKey) return;
    if (e.target instanceof HTMLInputElement && e.target.type !== 'radio') return;
    const action = keys[e.key.toLowerCase()];
    if (action) {
      e.preventDefault();
      action();
    }
  });
}
