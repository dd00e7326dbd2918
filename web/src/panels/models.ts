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
  ) {}

  addPending(name: string): PendingCard {
    const bar = h('progress', { max: 1, value: 0 });
    const stage = h('span', { class: 'stage' }, 'reading');
    const element = h('li', { class: 'card pending', 'aria-busy': 'true' }, h('header', {}, h('h3', { class: 'name' }, name)), h('p', {}, stage, ' ', bar));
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
    remove.addEventListener('click', () => this.onRemove(m.id));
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
      s.warnings.length > 0 &&
        h('details', { class: 'warnings' }, h('summary', {}, plural(s.warnings.length, 'warning')), h('ul', {}, ...s.warnings.map((w) => h('li', {}, w)))),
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
    this.place(card, replace);
  }

  showError(fileName: string, message: string, replace?: PendingCard): void {
    const dismiss = h('button', { class: 'icon dismiss', title: 'Dismiss', 'aria-label': `Dismiss error for ${fileName}` }, '×');
    const card = h(
      'li',
      { class: 'card error', role: 'alert', 'data-error-for': fileName },
      h('header', {}, h('h3', { class: 'name' }, fileName), dismiss),
      h('p', { class: 'message' }, message),
    );
    dismiss.addEventListener('click', () => card.remove());
    replace?.element.remove();
    this.messages.prepend(card);
    card.scrollIntoView({ block: 'nearest' });
  }

  removeModel(id: number): void {
    this.list.querySelector(`[data-model-id="${id}"]`)?.remove();
  }

  private place(card: HTMLElement, replace?: PendingCard): void {
    if (replace?.element.isConnected) replace.element.replaceWith(card);
    else this.list.append(card);
  }
}
