// The model list: a card per model of the scene mirror (in id order, updated in place as the
// model changes), a card per file that failed, and a progress card while a file loads. A
// model's simplified levels stand right under its card, indented, and fold away with its
// "levels" button: grouped by the core's lineage (`original`, `level`), never by name.

import type { ModelEntry, SceneState } from '../state/scene';
import { shownColor } from '../viewer/model-view';
import type { ExportFormat } from '../worker/protocol';
import { h } from './dom';
import { exportMenu } from './export-menu';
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
  toggleVisible(id: number): void;
  copy(id: number): void;
  rename(id: number, name: string): void;
  setColor(id: number, color: number): void;
  download(id: number, placed: boolean, format: ExportFormat): void;
  /** Opens the Check tab on what prevents the model's volume. */
  inspect?(id: number): void;
}

/** What a card shows that can change; the rest (the measurements) never does. */
interface CardParts {
  element: HTMLElement;
  update(m: ModelEntry): void;
}

export class ModelsPanel {
  actions: ModelActions | null = null;
  private readonly cards = new Map<number, CardParts>();
  private readonly entries = new Map<number, ModelEntry>();
  /** Roots whose levels are folded away. */
  private readonly folded = new Set<number>();

  constructor(
    private readonly list: HTMLElement,
    /** Errors stand above the list, newest first, so a long list cannot hide them. */
    private readonly messages: HTMLElement,
  ) {
    list.addEventListener('pointerleave', () => (list.style.minHeight = ''));
  }

  /** While the pointer is over the list, the list does not get shorter. A card leaving the end
   * of a scrolled side panel would pull its scroll back and move every card above it down
   * under the pointer: a second quick × on one of them then hit the space above it (issue 16's
   * flaky "two quick ×"). The height is let go when the pointer leaves the list. */
  private holdHeight(): void {
    if (this.list.matches(':hover')) this.list.style.minHeight = `${this.list.getBoundingClientRect().height}px`;
  }

  /** Cards follow the scene: one per live model. */
  bind(scene: SceneState): void {
    scene.subscribe((e) => {
      if (e.kind === 'added') this.showModel(e.model);
      if (e.kind === 'removed') this.removeModel(e.id);
      if (e.kind === 'changed') {
        const m = scene.get(e.id);
        if (m) this.cards.get(e.id)?.update(m);
      }
      if (e.kind === 'selected') this.markSelected(e.id);
    });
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

  /** A card for a model, in id order among the others (a level under its original's), and
   * scrolled into view: a file opened at the bottom of a long list is seen arriving. */
  showModel(m: ModelEntry): void {
    this.removeModel(m.id);
    const card = this.render(m);
    this.cards.set(m.id, card);
    this.entries.set(m.id, m);
    this.layout();
    card.element.scrollIntoView({ block: 'nearest' });
  }

  /** The group a level belongs to: its lineage root, while that root has a card. */
  private groupOf(id: number): number | null {
    const m = this.entries.get(id);
    return m && m.level !== null && m.original !== id && this.cards.has(m.original) ? m.original : null;
  }

  /** Puts every model card in its place: roots and ungrouped models in id order, each followed
   * by its levels; each root's button counts its levels and folds them. */
  private layout(): void {
    const ids = [...this.cards.keys()].sort((a, b) => a - b);
    const levels = new Map<number, number[]>();
    for (const id of ids) {
      const g = this.groupOf(id);
      if (g !== null) levels.set(g, [...(levels.get(g) ?? []), id]);
    }
    // A card already in its place stays put: insertBefore takes a card out of the document
    // even to put it back where it was, and Chromium drops a click whose press was on it (a
    // removal answered between a quick second ×'s press and release lost that click).
    let next = this.list.firstElementChild;
    const place = (el: HTMLElement) => {
      if (el === next) next = el.nextElementSibling;
      else this.list.insertBefore(el, next);
    };
    for (const id of ids) {
      if (this.groupOf(id) !== null) continue;
      const root = this.cards.get(id);
      if (!root) continue;
      place(root.element);
      const mine = levels.get(id) ?? [];
      const toggle = root.element.querySelector<HTMLButtonElement>('button.levels-toggle');
      if (toggle) {
        toggle.hidden = mine.length === 0;
        const open = !this.folded.has(id);
        toggle.textContent = `${open ? '▾' : '▸'} ${plural(mine.length, 'level')}`;
        toggle.setAttribute('aria-expanded', String(open));
      }
      for (const l of mine) {
        const el = this.cards.get(l)?.element;
        if (!el) continue;
        el.classList.add('level');
        el.dataset.levelOf = String(id);
        el.hidden = this.folded.has(id);
        place(el);
      }
    }
    for (const id of ids) {
      if (this.groupOf(id) !== null) continue;
      const el = this.cards.get(id)?.element;
      if (el?.classList.contains('level')) {
        el.classList.remove('level');
        delete el.dataset.levelOf;
        el.hidden = false;
      }
    }
  }

  private toggleLevels(id: number): void {
    this.holdHeight();
    if (this.folded.has(id)) this.folded.delete(id);
    else this.folded.add(id);
    this.layout();
  }

  private render(model: ModelEntry): CardParts {
    let m = model;
    const s = m.stats;
    const a = this.actions;
    const button = (cls: string, text: string, f: (e: MouseEvent) => void) => {
      const b = h('button', { class: `icon ${cls}` }, text);
      b.addEventListener('click', (e) => {
        e.stopPropagation();
        f(e);
      });
      return b;
    };
    // The card below moves up under the pointer as this one goes: the second click of a
    // double click (detail 2) must not remove it too. A click elsewhere is a click.
    const remove = button('remove', '×', (e) => e.detail < 2 && a?.remove(m.id));
    const eye = button('visibility', '', () => a?.toggleVisible(m.id));
    const swatch = h('input', { type: 'color', class: 'swatch', title: 'Colour' });
    swatch.addEventListener('click', (e) => e.stopPropagation());
    swatch.addEventListener('change', () => a?.setColor(m.id, parseInt(swatch.value.slice(1), 16)));
    const title = h('h3', { class: 'name' });
    title.addEventListener('dblclick', (e) => {
      e.stopPropagation();
      const input = h('input', { type: 'text', class: 'rename', value: m.name, 'aria-label': 'New name' });
      // Once: putting the title back takes the focus away, and that blur must not finish again.
      let finished = false;
      const finish = (save: boolean) => {
        if (finished) return;
        finished = true;
        input.replaceWith(title);
        if (save) a?.rename(m.id, input.value);
      };
      input.addEventListener('keydown', (k) => {
        k.stopPropagation();
        if (k.key === 'Enter') finish(true);
        if (k.key === 'Escape') finish(false);
      });
      input.addEventListener('blur', () => finish(true));
      title.replaceWith(input);
      input.select();
    });
    const levelsToggle = button('levels-toggle', '', () => this.toggleLevels(m.id));
    levelsToggle.hidden = true;
    levelsToggle.title = 'Show or fold the simplified levels of this model';
    const copyButton = button('copy', 'Copy', () => a?.copy(m.id));
    const exporter = exportMenu((format, placed) => a?.download(m.id, placed, format));
    const tools = h('div', { class: 'card-actions' }, copyButton, exporter.element, levelsToggle);
    const scale = h('p', { class: 'note', 'data-stat': 'scale' });
    const volume =
      s.volume !== null
        ? `${precise(s.volume)} units³${s.volume < 0 ? ' (negative: faces point inward)' : ''}`
        : `none — ${s.volumeReason ?? 'not closed'}`;
    const stat = (label: string, key: string, value: string) => [h('dt', {}, label), h('dd', { 'data-stat': key }, value)];
    const card = h(
      'li',
      { class: 'card model', 'data-model-id': m.id, 'data-triangles': s.triangles, 'data-vertices': s.vertices },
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
      scale,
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
    if (s.volume === null && a?.inspect) {
      const why = h('a', { href: '#', 'data-action': 'volume-blockers', title: 'Which defects prevent a volume, in the Check tab' }, 'what prevents it');
      why.addEventListener('click', (e) => {
        e.preventDefault();
        e.stopPropagation();
        a.inspect?.(m.id);
      });
      card.querySelector('[data-stat="volume"]')?.after(h('dt', {}), h('dd', { 'data-stat': 'volume-blockers' }, why));
    }
    card.addEventListener('click', (e) => {
      if (!(e.target instanceof HTMLElement && e.target.closest('button, summary, details, input'))) a?.select(m.id);
    });
    card.addEventListener('dblclick', (e) => {
      if (!(e.target instanceof HTMLElement && e.target.closest('button, summary, details, input, h3'))) a?.focus(m.id);
    });
    const update = (next: ModelEntry) => {
      m = next;
      card.classList.toggle('hidden-model', !m.visible);
      title.textContent = m.name;
      title.title = `${m.name} (double-click to rename)`;
      const hex = `#${shownColor(m.color, m.id).toString(16).padStart(6, '0')}`;
      if (swatch.value !== hex) swatch.value = hex;
      swatch.setAttribute('aria-label', `Colour of ${m.name}`);
      eye.textContent = m.visible ? '◉' : '○';
      eye.title = m.visible ? 'Hide (H)' : 'Show (H)';
      eye.setAttribute('aria-label', `${m.visible ? 'Hide' : 'Show'} ${m.name}`);
      remove.title = `Remove ${m.name} (Delete)`;
      remove.setAttribute('aria-label', `Remove ${m.name}`);
      copyButton.title = 'Copy (Ctrl+D)';
      copyButton.setAttribute('aria-label', `Copy ${m.name}`);
      exporter.update(m.name);
      scale.textContent = `shown at ×${num(m.placement.scale)}`;
    };
    update(m);
    return { element: card, update };
  }

  /** One compact line per error (click to read all of it); the list scrolls within a fixed
   * height, so a batch of bad files never pushes the models out of sight. */
  showError(fileName: string, message: string, replace?: { element: HTMLElement }): void {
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
    const had = this.cards.has(id);
    if (had) this.holdHeight();
    this.cards.get(id)?.element.remove();
    this.cards.delete(id);
    this.entries.delete(id);
    this.folded.delete(id);
    if (had) this.layout();
  }
}
