// The Compare tab (A/B): the selected model (A, typically a simplified level) against another
// (B, by default the original its chain of levels started from), overlaid: A coloured per
// vertex by its distance to B's surface, both as placed (the core's `vertexDistances`), with a
// legend in scene units and in % of B's diagonal, and B as a faint wireframe ghost; or split:
// A on the left half of the view, B on the right, with one camera (a click still picks through
// the whole view, not through its half). The colours go when A or B moves or goes, or on Clear.

import type { App } from '../app';
import type { Tool } from './tools';
import type { ModelEntry } from '../state/scene';
import type { VertexDistanceReport } from '../worker/protocol';
import { CompareView, rampGradient } from '../viewer/compare-view';
import { h } from './dom';
import { num, precise } from './format';

declare global {
  interface Window {
    /** Test hooks of the Compare panel: not an API. */
    meshscopeCompare?: { view: CompareView; last: () => VertexDistanceReport | null };
  }
}

export const compareTool: Tool = { id: 'compare', title: 'Compare', setup: setupComparePanel };

function setupComparePanel(root: HTMLElement, app: App): void {
  const view = new CompareView(app.viewer);
  const subject = h('p', { class: 'result', 'data-compare': 'subject' });
  const against = h('select', { 'data-control': 'against', 'aria-label': 'Compare against' });
  const ghost = h('input', { type: 'checkbox', checked: true, 'data-control': 'ghost', 'aria-label': 'Show B as a faint ghost' });
  const split = h('input', { type: 'checkbox', 'data-control': 'split', 'aria-label': 'Split view' });
  const run = h('button', { 'data-action': 'compare-ab', title: 'Colour A by the distance of each vertex to B' }, 'Compare');
  const clear = h('button', { 'data-action': 'clear-compare' }, 'Clear');
  const status = h('p', { class: 'result', 'data-compare': 'status', 'aria-live': 'polite' });
  const bar = h('div', { style: `height:12px;border-radius:3px;background:${rampGradient()}` });
  const ticks = h('div', { class: 'row', style: 'justify-content:space-between;font-size:11.5px' });
  const legend = h('div', { 'data-compare': 'legend', hidden: true }, bar, ticks);
  root.append(
    h('h3', {}, 'Compare (A/B)'),
    subject,
    h('label', {}, h('span', {}, 'B'), against),
    h('label', {}, ghost, 'Show B as a faint ghost (its edges)'),
    h('label', { title: 'A on the left, B on the right, one camera: they orbit together' }, split, 'Split view (A | B)'),
    h('div', { class: 'row' }, run, clear),
    status,
    legend,
    h('p', { class: 'note' }, 'Each vertex of A is coloured by its distance to the surface of B, both as placed: blue on B, red at the largest distance. One-sided: a part of B that A left out shows only where it pulls A\'s vertices away.'),
  );

  let shown: { a: number; b: number } | null = null;
  let last: VertexDistanceReport | null = null;

  /** The model a chain of levels (and copies of levels) started from. */
  const originalOf = (m: ModelEntry): number | null => {
    let cur: ModelEntry | undefined = m;
    let root: number | null = null;
    for (let hops = 0; cur?.level && cur.origin.kind !== 'loaded' && hops < 1000; hops++) {
      root = cur.origin.source;
      cur = app.scene.get(root);
    }
    return root !== null && app.scene.get(root) ? root : null;
  };

  const render = () => {
    const m = app.scene.selected;
    run.disabled = !m;
    if (!m) {
      subject.textContent = 'Select a model (A) to compare.';
      against.replaceChildren();
      return;
    }
    subject.textContent = `A: ${m.name}`;
    const orig = originalOf(m);
    const keep = against.value;
    const others = app.scene.models.filter((x) => x.id !== m.id);
    against.replaceChildren(
      ...others.map((x) => h('option', { value: x.id, selected: keep ? String(x.id) === keep : x.id === orig }, `${x.name}${x.id === orig ? ' (its original)' : ''}`)),
    );
    if (!keep && orig !== null) against.value = String(orig);
  };

  const reset = (why = '') => {
    view.clear();
    shown = null;
    last = null;
    legend.hidden = true;
    status.textContent = why;
    status.dataset.state = 'idle';
  };

  run.addEventListener('click', async () => {
    const a = app.scene.selected?.id;
    const b = Number(against.value);
    if (a === undefined || !against.value) return;
    reset();
    status.textContent = 'measuring…';
    status.dataset.state = 'running';
    try {
      const [d, buffers] = await Promise.all([app.core.call('vertexDistances', { a, b }), app.core.call('buffers', { id: a })]);
      const r = d.report;
      if (!view.show(a, buffers, d.distances, r.max)) throw new Error('the model is not drawn');
      view.setGhost(ghost.checked ? b : null);
      shown = { a, b };
      view.setSplit(split.checked ? shown : null);
      last = r;
      const pct = (x: number) => (r.diagonal > 0 ? `${num((100 * x) / r.diagonal)}%` : '—');
      ticks.replaceChildren(...[0, 0.5, 1].map((f) => h('span', { 'data-tick': f }, `${precise(f * r.max)} (${pct(f * r.max)})`)));
      legend.hidden = false;
      // One-sided and per vertex (what the colours show), so its mean is not the simplify
      // report's two-sided area mean: say which, or the two means read as a contradiction.
      status.textContent = `${app.scene.get(a)?.name}'s ${d.distances.length} vertices to ${app.scene.get(b)?.name}'s surface: max ${precise(r.max)} units (${pct(r.max)} of the diagonal), mean over the vertices ${precise(r.mean)} (${pct(r.mean)}) · ${num(r.ms)} ms`;
      status.dataset.state = 'done';
      status.dataset.max = String(r.max);
      status.dataset.maxPercent = String(r.diagonal > 0 ? (100 * r.max) / r.diagonal : 0);
    } catch (err) {
      status.textContent = `Compare failed: ${err instanceof Error ? err.message : String(err)}`;
      status.dataset.state = 'error';
    }
  });
  clear.addEventListener('click', () => reset());
  ghost.addEventListener('change', () => shown && view.setGhost(ghost.checked ? shown.b : null));
  split.addEventListener('change', () => shown && view.setSplit(split.checked ? shown : null));
  app.scene.subscribe((e) => {
    // Distances are of the scene as it stood.
    if (shown && (e.kind === 'removed' || (e.kind === 'changed' && e.patch.placement)) && (e.id === shown.a || e.id === shown.b)) reset('A or B moved or went: compare again.');
    if (e.kind === 'selected' || e.kind === 'added' || e.kind === 'removed') {
      if (e.kind === 'selected') against.value = '';
      render();
    }
  });

  window.meshscopeCompare = { view, last: () => last };
  render();
}
