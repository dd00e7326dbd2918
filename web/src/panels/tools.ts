// The tool tabs on the right: one tab and one panel section per tool, one visible at a time,
// keyboard-reachable. A tool is a panel file that exports a `Tool`; main.ts lists them, and
// nothing else on the page names them (the URL remembers the open tab by the tool's id).

import type { App } from '../app';
import type { Defaults } from '../worker/protocol';
import { h } from './dom';

export interface Tool {
  /** The tab's id (`#panel-ID`, the URL's "tab"). */
  id: string;
  title: string;
  setup(root: HTMLElement, app: App, defaults: Defaults): void;
}

export interface Tabs {
  select(id: string): void;
  current(): string;
  onChange(f: (id: string) => void): void;
}

/** Builds a tab and a section for each tool in `root` (the first tab open), then each panel. */
export function setupTools(root: HTMLElement, tools: Tool[], app: App, defaults: Defaults): Tabs {
  const nav = root.querySelector('[role="tablist"]') ?? root;
  const listeners: ((id: string) => void)[] = [];
  let current = tools[0]?.id ?? '';
  const tabs = tools.map((t) => {
    const button = h('button', { role: 'tab', 'data-tab': t.id }, t.title);
    const section = h('section', { id: `panel-${t.id}`, class: 'tool-panel', role: 'tabpanel', 'data-tab': t.id });
    button.addEventListener('click', () => {
      select(t.id);
      for (const f of listeners) f(current);
    });
    nav.append(button);
    root.append(section);
    return { id: t.id, button, section };
  });
  const select = (id: string) => {
    if (!tabs.some((t) => t.id === id)) return;
    current = id;
    for (const t of tabs) {
      t.button.setAttribute('aria-selected', String(t.id === id));
      t.section.hidden = t.id !== id;
    }
  };
  select(current);
  tools.forEach((t, k) => t.setup(tabs[k]!.section, app, defaults));
  return { select, current: () => current, onChange: (f) => listeners.push(f) };
}
