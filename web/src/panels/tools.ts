// The tool tabs on the right (Simplify, Bounds, Collide): one visible at a time, keyboard-
// reachable; listeners hear which tab the user opened.

export type Tab = 'simplify' | 'bounds' | 'collide';

export interface Tabs {
  select(tab: Tab): void;
  current(): Tab;
  onChange(f: (tab: Tab) => void): void;
}

export function setupTabs(root: HTMLElement): Tabs {
  const buttons = [...root.querySelectorAll<HTMLButtonElement>('[role="tab"]')];
  const panels = [...root.querySelectorAll<HTMLElement>('[role="tabpanel"][data-tab]')];
  const listeners: ((tab: Tab) => void)[] = [];
  let current: Tab = 'simplify';
  const select = (tab: Tab) => {
    current = tab;
    for (const b of buttons) b.setAttribute('aria-selected', String(b.dataset.tab === tab));
    for (const p of panels) p.hidden = p.dataset.tab !== tab;
  };
  for (const b of buttons)
    b.addEventListener('click', () => {
      select(b.dataset.tab as Tab);
      for (const f of listeners) f(current);
    });
  return { select, current: () => current, onChange: (f) => listeners.push(f) };
}
