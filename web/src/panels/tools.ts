// The tool tabs on the right (Simplify, Bounds, Collide): one visible at a time, keyboard-
// reachable, and told when the selected model changes.

export type Tab = 'simplify' | 'bounds' | 'collide';

export function setupTabs(root: HTMLElement, onChange: (tab: Tab) => void = () => {}): { select(tab: Tab): void; current(): Tab } {
  const buttons = [...root.querySelectorAll<HTMLButtonElement>('[role="tab"]')];
  const panels = [...root.querySelectorAll<HTMLElement>('[role="tabpanel"][data-tab]')];
  let current: Tab = 'simplify';
  const select = (tab: Tab) => {
    current = tab;
    for (const b of buttons) b.setAttribute('aria-selected', String(b.dataset.tab === tab));
    for (const p of panels) p.hidden = p.dataset.tab !== tab;
    onChange(tab);
  };
  for (const b of buttons) b.addEventListener('click', () => select(b.dataset.tab as Tab));
  return { select, current: () => current };
}
