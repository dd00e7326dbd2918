// The Check tab: every defect of the selected model, grouped and counted (boundary loops,
// non-manifold edges and vertices, inconsistently oriented edges, degenerate triangles,
// self-intersecting pairs), each group drawn on the model in its colour; Previous / Next walk one
// group defect by defect, drawing the current one in white inside a box and framing the camera
// on it. The volume line says which groups prevent a volume (the core's `blockedBy`) and jumps to
// them. The core finds everything (`check`); the panel only lists and draws.
//
// A model's mesh never changes under its id, so a report is kept per id until the model goes.
// The check runs by itself when the tab is open on a model that has none yet.

import type { App } from '../app';
import type { Tool } from './tools';
import { CoreError } from '../worker/client';
import type { CheckReport, Defect, DefectKind } from '../worker/protocol';
import { DefectsView } from '../viewer/defects-view';
import { h } from './dom';
import { count, num, plural } from './format';

const KINDS: { kind: DefectKind; title: string; color: number }[] = [
  { kind: 'boundaryLoop', title: 'Boundary loops', color: 0xff8a00 },
  { kind: 'nonManifoldEdge', title: 'Non-manifold edges', color: 0xff2040 },
  { kind: 'nonManifoldVertex', title: 'Non-manifold vertices', color: 0xffe000 },
  { kind: 'inconsistentEdge', title: 'Inconsistent edges', color: 0x00c8ff },
  { kind: 'degenerateTriangle', title: 'Degenerate triangles', color: 0xa050ff },
  { kind: 'selfIntersection', title: 'Self-intersections', color: 0xff40b0 },
];
const titleOf = (k: DefectKind) => KINDS.find((x) => x.kind === k)?.title.toLowerCase() ?? k;
const hex = (c: number) => `#${c.toString(16).padStart(6, '0')}`;

/** One line about one defect. */
function describe(kind: DefectKind, d: Defect): string {
  switch (kind) {
    case 'boundaryLoop':
      return `${plural(d.vertices.length, 'edge')} around a hole${d.closed ? '' : ' (open chain: it ends at a non-manifold edge)'}`;
    case 'nonManifoldEdge':
      return `edge ${d.vertices[0]}–${d.vertices[1]}: ${d.detail} triangles`;
    case 'nonManifoldVertex':
      return `vertex ${d.vertices[0]}: ${d.detail} separate fans`;
    case 'inconsistentEdge':
      return `edge ${d.vertices[0]}–${d.vertices[1]}: its ${d.detail} triangles disagree on its direction`;
    case 'degenerateTriangle':
      return `triangle ${d.triangles[0]}: ${d.detail === 1 ? 'a repeated vertex' : 'zero area (collinear corners)'}`;
    case 'selfIntersection':
      return `triangles ${d.triangles[0]} × ${d.triangles[1]}`;
  }
}

declare global {
  interface Window {
    /** Test hooks of the Check panel: not an API. */
    meshscopeCheck?: {
      view: DefectsView;
      report: (id: number) => CheckReport | undefined;
      focused: () => { kind: DefectKind; index: number; box: { min: number[]; max: number[] } } | null;
    };
  }
}

/** Asked from elsewhere (the volume line of a card, once the Check tab is open): select the
 * model and walk the first group that prevents its volume. */
let openBlockers: ((id: number) => void) | null = null;
export function showVolumeBlockers(id: number): void {
  openBlockers?.(id);
}

export const checkTool: Tool = { id: 'check', title: 'Check', setup: setupCheckPanel };

function setupCheckPanel(root: HTMLElement, app: App): void {
  const view = new DefectsView(app.viewer);
  const reports = new Map<number, CheckReport>();
  let busy: { id: number; abort: AbortController } | null = null;
  let failure: { id: number; text: string } | null = null;
  let current: DefectKind | null = null;
  let index = -1;
  let drawnFor: number | null = null;
  /** Groups the user turned off: not drawn (they still count, and can still be walked). */
  const hiddenKinds = new Set<DefectKind>();
  /** A card asked for this model's volume blockers before its report was in. */
  let wantBlockers: number | null = null;

  const subject = h('p', { class: 'result', 'data-check': 'subject' });
  const run = h('button', { 'data-action': 'check', title: 'Find every defect of the selected model again' }, 'Check');
  const cancel = h('button', { 'data-action': 'cancel-check', hidden: true }, 'Cancel');
  const status = h('p', { class: 'result', 'data-check': 'status', 'aria-live': 'polite' });
  const volume = h('p', { class: 'note', 'data-check': 'volume' });
  const list = h('table', { 'data-check': 'groups' });
  const prev = h('button', { 'data-action': 'previous', title: 'Previous defect of the chosen group' }, '◀ Previous');
  const next = h('button', { 'data-action': 'next', title: 'Next defect of the chosen group' }, 'Next ▶');
  const where = h('p', { class: 'note', 'data-check': 'focused' });
  const empty = h('p', { class: 'result' }, 'Select a model to check it.');
  const body = h('div', {}, subject, h('div', { class: 'row' }, run, cancel), status, volume, list, h('div', { class: 'row' }, prev, next), where);
  root.append(
    h('h3', {}, 'Check'),
    empty,
    body,
    h('p', { class: 'note' }, 'Every group is drawn on the model in its colour; pick a group, then Previous / Next frame its defects one by one (white, in a box). Self-intersections are exact: pairs sharing a vertex or an edge count only where they overlap beyond it.'),
  );

  const visible = () => !root.hidden && root.offsetParent !== null;
  const selected = () => app.scene.selected;

  const group = (r: CheckReport, k: DefectKind): Defect[] => r.defects.groups.find((g) => g.kind === k)?.items ?? [];

  /** Draws every group of the report on its model (the current group's focused item apart). */
  const draw = (r: CheckReport) => {
    const focusedItem = current && index >= 0 ? group(r, current)[index] : undefined;
    const skip = new Set(focusedItem?.triangles ?? []);
    for (const { kind, color } of KINDS) {
      const tris = new Set<number>();
      if (!hiddenKinds.has(kind)) for (const d of group(r, kind)) for (const t of d.triangles) if (!(kind === current && skip.has(t))) tris.add(t);
      view.setGroup(r.id, kind, Uint32Array.from(tris), color);
    }
    if (focusedItem) view.setFocus(r.id, focusedItem.triangles, focusedItem.bbox);
    else view.clearFocus();
    drawnFor = r.id;
  };

  /** The checkbox that draws a group or not (a click on it does not walk the group). */
  const toggle = (r: CheckReport, kind: DefectKind, title: string) => {
    const box = h('input', { type: 'checkbox', checked: !hiddenKinds.has(kind), 'data-control': 'show', 'aria-label': `Draw ${title.toLowerCase()}` });
    box.addEventListener('click', (e) => e.stopPropagation());
    box.addEventListener('change', () => {
      if (box.checked) hiddenKinds.delete(kind);
      else hiddenKinds.add(kind);
      draw(r);
      render();
    });
    return box;
  };

  const render = () => {
    const m = selected();
    empty.hidden = !!m;
    body.hidden = !m;
    const r = m ? reports.get(m.id) : undefined;
    if (!m) {
      if (drawnFor !== null) view.clear();
      drawnFor = null;
      return;
    }
    subject.textContent = `${m.name}: ${count(m.stats.triangles)} triangles`;
    run.disabled = busy !== null;
    cancel.hidden = !(busy && app.core.canCancel);
    const failed = failure?.id === m.id ? failure.text : null;
    if (busy?.id === m.id) {
      status.textContent = 'checking…';
      status.dataset.state = 'running';
    } else if (failed) {
      status.textContent = failed;
      status.dataset.state = 'error';
    } else if (r) {
      const total = KINDS.reduce((s, k) => s + group(r, k.kind).length, 0);
      status.textContent = `${total === 0 ? 'no defects' : plural(total, 'defect')} · self-intersections in ${num(r.ms)} ms${r.buildMs > 0 ? ` (tree ${num(r.buildMs)} ms)` : ''} · the rest ${num(r.defectsMs)} ms`;
      status.dataset.state = 'done';
    } else {
      status.textContent = '';
      delete status.dataset.state;
    }
    if (!r) {
      list.replaceChildren();
      volume.textContent = '';
      where.textContent = '';
      prev.disabled = next.disabled = true;
      if (drawnFor !== null) view.clear();
      drawnFor = null;
      return;
    }
    // The volume line: the core's value, or its reason and the groups that cause it.
    volume.replaceChildren();
    const v = r.defects.volume;
    if (v.volume !== null) volume.append(`Volume ${num(v.volume)} units³ (file units): every edge is walked equally often each way.`);
    else {
      volume.append(`No volume: ${v.reason ?? 'not closed'}. Prevented by `);
      v.blockedBy.forEach((k, i) => {
        const a = h('a', { href: '#', 'data-blocker': k }, `${titleOf(k)} (${count(group(r, k).length)})`);
        a.addEventListener('click', (e) => {
          e.preventDefault();
          choose(k);
        });
        volume.append(i > 0 ? ' and ' : '', a);
      });
      if (v.blockedBy.length === 0) volume.append('nothing the check lists');
      volume.append('.');
    }
    volume.dataset.blockedBy = v.blockedBy.join(' ');
    list.replaceChildren(
      h('tr', {}, h('th', { style: 'text-align:left' }, 'Defect'), h('th', {}, 'Count'), h('th', {}, 'Triangles drawn')),
      ...KINDS.map(({ kind, title, color }) => {
        const items = group(r, kind);
        // An edge with three uses can never be walked equally each way, so the core counts
        // odd non-manifold edges here too; most tools count only the flipped two-triangle edges.
        const two = kind === 'inconsistentEdge' ? items.filter((d) => d.detail === 2).length : null;
        const tr = h(
          'tr',
          { 'data-kind': kind, 'data-count': items.length, ...(two === null ? {} : { 'data-two': two }), class: kind === current ? 'selected' : '', title: items.length ? 'Walk this group with Previous / Next' : 'None' },
          h('td', { style: 'text-align:left' }, toggle(r, kind, title), h('span', { class: 'swatch', style: `display:inline-block;background:${hex(color)}` }), ' ', title),
          h('td', { 'data-stat': 'count', title: two === null ? '' : `${count(two)} between two triangles that disagree, ${count(items.length - two)} non-manifold edges with unbalanced uses` }, count(items.length) + (two !== null && two !== items.length ? ` (${count(two)} two-triangle)` : '')),
          h('td', { 'data-stat': 'drawn' }, count(view.drawn(r.id, kind) + (kind === current && index >= 0 ? (items[index]?.triangles.length ?? 0) : 0))),
        );
        if (kind === current) tr.style.fontWeight = '600';
        if (items.length) {
          tr.style.cursor = 'pointer';
          tr.addEventListener('click', () => choose(kind));
        }
        return tr;
      }),
    );
    const items = current ? group(r, current) : [];
    prev.disabled = next.disabled = items.length === 0;
    const d = current && index >= 0 ? items[index] : undefined;
    where.textContent = d && current ? `${titleOf(current)} ${index + 1} of ${count(items.length)}: ${describe(current, d)}` : current ? `${titleOf(current)}: press Next to walk them.` : 'Pick a group to walk it.';
    where.dataset.kind = current ?? '';
    where.dataset.index = String(d ? index : -1);
  };

  const check = async (id: number) => {
    if (busy) return;
    const abort = new AbortController();
    busy = { id, abort };
    failure = null;
    render();
    try {
      const r = await app.core.call('check', { id }, { signal: abort.signal });
      if (app.scene.get(id)) reports.set(id, r);
    } catch (err) {
      const text = err instanceof CoreError && err.cancelled ? 'Cancelled.' : `Check failed: ${err instanceof Error ? err.message : String(err)}`;
      failure = { id, text };
    } finally {
      busy = null;
    }
    const m = selected();
    const r = m ? reports.get(m.id) : undefined;
    if (m?.id === id && r) {
      current = null;
      index = -1;
      draw(r);
      // Opened from a card's volume line: straight to what prevents the volume.
      const blocker = r.defects.volume.blockedBy[0];
      if (wantBlockers === id && blocker) choose(blocker);
    }
    if (wantBlockers === id) wantBlockers = null;
    render();
  };

  /** Makes `kind` the walked group (its first defect focused when `first`). */
  const choose = (kind: DefectKind, first = true) => {
    const m = selected();
    const r = m ? reports.get(m.id) : undefined;
    if (!r) return;
    current = kind;
    index = -1;
    if (first && group(r, kind).length > 0) step(1);
    else {
      draw(r);
      render();
    }
  };

  /** The next (+1) or previous (−1) defect of the current group, framed. */
  const step = (by: 1 | -1) => {
    const m = selected();
    const r = m ? reports.get(m.id) : undefined;
    if (!r || !current) return;
    const items = group(r, current);
    if (items.length === 0) return;
    index = index < 0 ? (by > 0 ? 0 : items.length - 1) : (index + by + items.length) % items.length;
    draw(r);
    view.frameFocus();
    render();
  };

  const maybeRun = () => {
    const m = selected();
    if (m && visible() && !reports.has(m.id) && !busy && failure?.id !== m.id) void check(m.id);
  };

  run.addEventListener('click', () => {
    const m = selected();
    if (!m) return;
    reports.delete(m.id);
    failure = null;
    void check(m.id);
  });
  cancel.addEventListener('click', () => busy?.abort.abort());
  prev.addEventListener('click', () => step(-1));
  next.addEventListener('click', () => step(1));

  app.scene.subscribe((e) => {
    if (e.kind === 'removed') {
      reports.delete(e.id);
      if (drawnFor === e.id) {
        view.clear();
        drawnFor = null;
      }
    }
    if (e.kind === 'selected' || e.kind === 'added' || e.kind === 'removed') {
      const m = selected();
      if (m?.id !== drawnFor) {
        current = null;
        index = -1;
        view.clear();
        drawnFor = null;
        const r = m ? reports.get(m.id) : undefined;
        if (r) draw(r);
      }
      maybeRun();
    }
    render();
  });
  // The tab opening is a change of `hidden` on this panel.
  new MutationObserver(() => {
    maybeRun();
    render();
  }).observe(root, { attributes: true, attributeFilter: ['hidden'] });

  openBlockers = (id) => {
    app.scene.select(id);
    const first = reports.get(id)?.defects.volume.blockedBy[0];
    if (first) choose(first);
    else {
      wantBlockers = id;
      maybeRun();
    }
  };

  window.meshscopeCheck = {
    view,
    report: (id) => reports.get(id),
    focused: () => {
      const m = selected();
      const r = m ? reports.get(m.id) : undefined;
      const d = r && current && index >= 0 ? group(r, current)[index] : undefined;
      const b = view.worldBox();
      return d && current && b ? { kind: current, index, box: { min: b.min.toArray(), max: b.max.toArray() } } : null;
    },
  };
  render();
}
