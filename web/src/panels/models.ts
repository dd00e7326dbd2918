// The model list: a card per model with its measurements, a card per file that failed, and a
// progress card while a file loads.

import type { ModelEntry } from '../state/scene';
import { h } from './dom';
import { count, num, plural, precise, size } from './format';

export interface PendingCard {
  progress(stage: string, fraction: number): void;
  element: HTMLElement;
}

/** What a card's controls do; the app implements them (and records them for undo). */
export interface ModelActions {
  remove(id: number): void;
  select(id: number): void;
  focus(id: number): void;
  setVisible(id: number, visible: boolean): void;
  copy(id: number): void;
  rename(id: number, name: string): void;
  setColor(id: number, color: number): void;
  download(id: number, placed: boolean): void;
}

export class ModelsPanel {
  actions: ModelActions | null = null;
  private lastRemove = -Infinity;

  constructor(
    private readonly list: HTMLElement,
    /** Errors stand above the list, newest first, so a long list cannot hide them. */
    private readonly messages: HTMLElement,
  ) {}

  /** Redraws a model's card after a change (name, visibility, colour, transform). */
  updateModel(m: ModelEntry): void {
    const old = this.list.querySelector<HTMLElement>(`[data-model-id="${m.id}"]`);
    if (!old) return;
    const open = [...old.querySelectorAll('details')].map((d) => d.open);
    const selected = old.classList.contains('selected');
    const card = this.render(m);
    card.querySelectorAll('details').forEach((d, i) => (d.open = open[i] ?? false));
    card.classList.toggle('selected', selected);
    card.setAttribute('aria-selected', String(selected));
    old.replaceWith(card);
  }

  markSelected(id: number | null): void {
    for (const c of this.list.querySelectorAll<HTMLElement>('.card.model')) {
      const on = Number(c.dataset.modelId) === id;
      c.classList.toggle('selected', on);
      c.setAttribute('aria-selected', String(on));
    }
  }

  /** A card with the load's stage and progress, and a Cancel button when `onCancel` is given. */
  addPending(name: string, onCancel: (() => void) | null = null): PendingCard {
    const bar = h('progress', { max: 1, value: 0 });
    const stage = h('span', { class: 'stage' }, 'reading');
    const cancel = onCancel && h('button', { class: 'cancel', title: `Cancel loading ${name}` }, 'Cancel');
    if (cancel && onCancel) cancel.addEventListener('click', onCancel);
    const element = h(
      'li',
      { class: 'card pending', 'aria-busy': 'true', 'data-pending-for': name },
      h('header', {}, h('h3', { class: 'name' }, name), cancel),
      h('p', {}, stage, ' ', bar),
    );
    this.list.append(element);
    return {
      element,
      progress(s, f) {
        stage.textContent = s;
        bar.value = Math.min(1, Math.max(0, f));
      },
    };
  }

  showModel(m: ModelEntry, replace?: PendingCard): void {
    this.place(this.render(m), replace);
  }

  private render(m: ModelEntry): HTMLElement {
    const s = m.stats;
    const a = this.actions;
    const hex = `#${m.color.toString(16).padStart(6, '0')}`;
    const button = (cls: string, label: string, title: string, text: string, f: () => void) => {
      const b = h('button', { class: `icon ${cls}`, title, 'aria-label': label }, text);
      b.addEventListener('click', (e) => {
        e.stopPropagation();
        f();
      });
      return b;
    };
    // The card below moves up under the pointer as this one goes: the second click of a
    // double click must not remove it too.
    const remove = button('remove', `Remove ${m.name}`, `Remove ${m.name} (Delete)`, '×', () => {
      if (performance.now() - this.lastRemove < 600) return;
      this.lastRemove = performance.now();
      a?.remove(m.id);
    });
    const eye = button('visibility', m.visible ? `Hide ${m.name}` : `Show ${m.name}`, m.visible ? 'Hide (H)' : 'Show (H)', m.visible ? '◉' : '○', () =>
      a?.setVisible(m.id, !m.visible),
    );
    const swatch = h('input', { type: 'color', class: 'swatch', value: hex, title: 'Colour', 'aria-label': `Colour of ${m.name}` });
    swatch.addEventListener('click', (e) => e.stopPropagation());
    swatch.addEventListener('change', () => a?.setColor(m.id, parseInt(swatch.value.slice(1), 16)));
    const title = h('h3', { class: 'name', title: `${m.name} (double-click to rename)` }, m.name);
    title.addEventListener('dblclick', (e) => {
      e.stopPropagation();
      const input = h('input', { type: 'text', class: 'rename', value: m.name, 'aria-label': 'New name' });
      const done = (save: boolean) => {
        if (save) a?.rename(m.id, input.value);
        input.replaceWith(title);
      };
      input.addEventListener('keydown', (k) => {
        k.stopPropagation();
        if (k.key === 'Enter') done(true);
        if (k.key === 'Escape') done(false);
      });
      input.addEventListener('blur', () => input.isConnected && done(true));
      title.replaceWith(input);
      input.select();
    });
    const tools = h(
      'div',
      { class: 'card-actions' },
      button('copy', `Copy ${m.name}`, 'Copy (Ctrl+D)', 'Copy', () => a?.copy(m.id)),
      button('download', `Download ${m.name} as OBJ`, 'Download OBJ, as placed in the scene', 'OBJ', () => a?.download(m.id, true)),
      button('download-file', `Download ${m.name} as OBJ in file coordinates`, 'Download OBJ in its own file coordinates', 'OBJ (file)', () =>
        a?.download(m.id, false),
      ),
    );
    const volume =
      s.volume !== null
        ? `${precise(s.volume)} units³${s.volume < 0 ? ' (negative: faces point inward)' : ''}`
        : `none — ${s.volumeReason ?? 'not closed'}`;
    const stat = (label: string, key: string, value: string) => [h('dt', {}, label), h('dd', { 'data-stat': key }, value)];
    const card = h(
      'li',
      { class: `card model${m.visible ? '' : ' hidden-model'}`, 'data-model-id': m.id, 'data-triangles': s.triangles, 'data-vertices': s.vertices },
      h('header', {}, swatch, title, eye, remove),
      h(
        'dl',
        { class: 'stats' },
        ...stat('Triangles', 'triangles', count(s.triangles)),
        ...stat('Vertices', 'vertices', count(s.vertices)),
        ...stat('Parts', 'parts', count(s.parts)),
        ...stat('Size', 'size', size(s.bbox.min, s.bbox.max)),
        ...stat('Area', 'area', `${precise(s.area)} units²`),
        ...stat('Volume', 'volume', volume),
        ...stat('Closed', 'closed', s.closed ? 'yes' : 'no'),
        ...stat(
          'Edges',
          'edges',
          `${count(s.boundaryEdges)} boundary · ${count(s.nonManifoldEdges)} non-manifold` +
            (s.inconsistentEdges > 0 ? ` · ${count(s.inconsistentEdges)} inconsistently oriented` : ''),
        ),
        ...stat(
          'Degenerate',
          'degenerate',
          plural(s.degenerateTriangles, 'triangle') + (s.collapsedTriangles > 0 ? ` (${count(s.collapsedTriangles)} with a repeated vertex)` : ''),
        ),
      ),
      h('p', { class: 'note', 'data-stat': 'scale' }, `shown at ×${num(m.transform.scale)}`),
      tools,
      m.warnings.length > 0 &&
        h('details', { class: 'warnings' }, h('summary', {}, plural(m.warnings.length, 'warning')), h('ul', {}, ...m.warnings.map((w) => h('li', {}, w)))),
      s.parts > 1 &&
        h(
          'details',
          { class: 'parts' },
          h('summary', {}, plural(s.parts, 'part')),
          h(
            'ul',
            {},
            ...s.partList.map((p) => h('li', {}, `${p.name ?? '(unnamed)'} — ${plural(p.triangles, 'triangle')}`)),
          ),
        ),
    );
    card.addEventListener('click', (e) => {
      if (!(e.target instanceof HTMLElement && e.target.closest('button, summary, details, input'))) a?.select(m.id);
    });
    card.addEventListener('dblclick', (e) => {
      if (!(e.target instanceof HTMLElement && e.target.closest('button, summary, details, input, h3'))) a?.focus(m.id);
    });
    return card;
  }

  /** One compact line per error (click to read all of it); the list scrolls within a fixed
   * height, so a batch of bad files never pushes the models out of sight. */
  showError(fileName: string, message: string, replace?: PendingCard): void {
    const dismiss = h('button', { class: 'icon dismiss', title: 'Dismiss', 'aria-label': `Dismiss error for ${fileName}` }, '×');
    const text = h('p', { class: 'message', title: message }, message);
    const card = h(
      'li',
      { class: 'card error', role: 'alert', 'data-error-for': fileName },
      h('header', {}, h('h3', { class: 'name', title: fileName }, fileName), dismiss),
      text,
    );
    text.addEventListener('click', () => card.classList.toggle('expanded'));
    dismiss.addEventListener('click', () => {
      card.remove();
      this.updateDismissAll();
    });
    replace?.element.remove();
    this.errorList().prepend(card);
    this.updateDismissAll();
  }

  private errorList(): HTMLElement {
    let list = this.messages.querySelector<HTMLElement>('ul.errors');
    if (!list) {
      const all = h('button', { class: 'dismiss-all', hidden: true }, 'Dismiss all');
      all.addEventListener('click', () => {
        list?.replaceChildren();
        this.updateDismissAll();
      });
      list = h('ul', { class: 'errors' });
      this.messages.append(h('div', { class: 'errors-bar' }, h('span', { class: 'count' }), all), list);
    }
    return list;
  }

  private updateDismissAll(): void {
    const n = this.messages.querySelectorAll('.card.error').length;
    const bar = this.messages.querySelector<HTMLElement>('.errors-bar');
    if (!bar) return;
    bar.hidden = n === 0;
    const all = bar.querySelector<HTMLButtonElement>('.dismiss-all');
    if (all) all.hidden = n < 2;
    const label = bar.querySelector('.count');
    if (label) label.textContent = n > 1 ? plural(n, 'error') : '';
  }

  removeModel(id: number): void {
    this.list.querySelector(`[data-model-id="${id}"]`)?.remove();
  }

  private place(card: HTMLElement, replace?: PendingCard): void {
    if (replace?.element.isConnected) replace.element.replaceWith(card);
    else this.list.append(card);
  }
}
