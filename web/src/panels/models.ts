// The model list: a card per model with its measurements, a card per file that failed, and a
// progress card while a file loads.

import type { ModelEntry } from '../state/scene';
import { h } from './dom';
import { count, num, plural, precise, size } from './format';

export interface PendingCard {
  progress(stage: string, fraction: number): void;
  element: HTMLElement;
}

export class ModelsPanel {
  constructor(
    private readonly list: HTMLElement,
    /** Errors stand above the list, newest first, so a long list cannot hide them. */
    private readonly messages: HTMLElement,
    private readonly onRemove: (id: number) => void,
    private readonly onSelect: (id: number) => void = () => {},
  ) {}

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
    const s = m.stats;
    const swatch = `#${m.color.toString(16).padStart(6, '0')}`;
    const remove = h('button', { class: 'icon remove', title: `Remove ${m.name}`, 'aria-label': `Remove ${m.name}` }, '×');
    remove.addEventListener('click', (e) => {
      e.stopPropagation();
      this.onRemove(m.id);
    });
    const volume =
      s.volume !== null
        ? `${precise(s.volume)} units³${s.volume < 0 ? ' (negative: faces point inward)' : ''}`
        : `none — ${s.volumeReason ?? 'not closed'}`;
    const stat = (label: string, key: string, value: string) => [h('dt', {}, label), h('dd', { 'data-stat': key }, value)];
    const card = h(
      'li',
      { class: 'card model', 'data-model-id': m.id, 'data-triangles': s.triangles, 'data-vertices': s.vertices },
      h('header', {}, h('span', { class: 'swatch', style: `background:${swatch}` }), h('h3', { class: 'name', title: m.name }, m.name), remove),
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
        ...stat('Edges', 'edges', `${count(s.boundaryEdges)} boundary · ${count(s.nonManifoldEdges)} non-manifold`),
        ...stat('Degenerate', 'degenerate', plural(s.degenerateTriangles, 'triangle')),
      ),
      h('p', { class: 'note' }, `shown at ×${num(m.transform.scale)}`),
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
      if (!(e.target instanceof HTMLElement && e.target.closest('button, summary, details'))) this.onSelect(m.id);
    });
    this.place(card, replace);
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
