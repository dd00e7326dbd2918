// The Section tab: a plane through the selected model or every visible model — an axis plane
// (x, y or z) or a free plane facing the camera — moved by a slider across what it cuts, a
// typed offset, or by dragging the handle of the plane drawn in the view along its normal. The cut models lose what lies in front of the plane, the core's outline and
// cap are drawn in the plane, and the panel gives the outline's length and enclosed area per
// model and in total. The cut stays when another tab opens (the Collide tab's highlights are
// clipped with it, so an interference shows in section) until "Cut" is unticked.
//
// Each model's section is asked on its own latest-wins channel, so a slider drag never queues.

import type { App } from '../app';
import type { Tool } from './tools';
import type { SectionCut, Vec3Tuple } from '../worker/protocol';
import { SectionView, CAP_COLOR, OUTLINE_COLOR } from '../viewer/section-view';
import { h } from './dom';
import { count, num, precise } from './format';

type Axis = 'x' | 'y' | 'z' | 'view';
const hex = (c: number) => `#${c.toString(16).padStart(6, '0')}`;

declare global {
  interface Window {
    /** Test hooks of the Section panel: not an API. */
    meshscopeSection?: { view: SectionView; cuts: () => SectionCut[]; plane: () => { normal: Vec3Tuple; offset: number } | null };
  }
}

export const sectionTool: Tool = { id: 'section', title: 'Section', setup: setupSectionPanel };

function setupSectionPanel(root: HTMLElement, app: App): void {
  const view = new SectionView(app.viewer);
  const on = h('input', { type: 'checkbox', 'data-control': 'on', 'aria-label': 'Cut the models' });
  const scope = h('select', { 'data-control': 'scope', 'aria-label': 'What the plane cuts' },
    h('option', { value: 'scene' }, 'every visible model'), h('option', { value: 'selected' }, 'the selected model'));
  const axis = h('select', { 'data-control': 'axis', 'aria-label': 'Plane' },
    h('option', { value: 'x' }, 'x (normal +x)'), h('option', { value: 'y', selected: true }, 'y (normal +y)'), h('option', { value: 'z' }, 'z (normal +z)'),
    h('option', { value: 'view' }, 'facing the camera'));
  const fromView = h('button', { 'data-action': 'from-view', title: 'Turn the free plane to face the camera as it looks now', hidden: true }, 'Face the camera');
  const flip = h('input', { type: 'checkbox', 'data-control': 'flip', 'aria-label': 'Keep the other side' });
  const slider = h('input', { type: 'range', min: 0, max: 1, step: 0.001, value: 0.5, 'data-control': 'position', 'aria-label': 'Plane position across what it cuts' });
  const offset = h('input', { type: 'number', step: 'any', 'data-control': 'offset', 'aria-label': 'Plane offset (scene units)' });
  const summary = h('p', { class: 'result', 'data-section': 'summary', 'aria-live': 'polite' }, 'Tick "Cut" to cut.');
  const list = h('ul', { class: 'note', 'data-section': 'models' });
  const legend = h('p', { class: 'note' },
    h('span', { class: 'swatch', style: `display:inline-block;background:${hex(OUTLINE_COLOR)}` }), ' outline  ',
    h('span', { class: 'swatch', style: `display:inline-block;background:${hex(CAP_COLOR)}` }), ' cap (the enclosed region)');
  root.append(
    h('h3', {}, 'Section'),
    h('label', {}, on, 'Cut'),
    h('label', {}, h('span', {}, 'Cut'), scope),
    h('label', {}, h('span', {}, 'Plane'), axis, fromView),
    h('div', { class: 'row' }, slider, offset),
    h('label', {}, flip, 'Keep the other side'),
    summary,
    list,
    legend,
    h('p', { class: 'note' }, 'What lies in front of the plane is taken away; the cut stays while other tabs are open (so a collision can be seen in section). Lengths and areas are in scene units, and in file units for a model cut alone.'),
  );

  let free: Vec3Tuple = [0, 0, 1];
  const cuts = new Map<number, SectionCut>();
  let plane: { normal: Vec3Tuple; offset: number } | null = null;

  const targets = () => {
    if (!on.checked) return [];
    const sel = app.scene.selected;
    if (scope.value === 'selected') return sel && app.views.drawn(sel.id) ? [sel] : [];
    return app.scene.models.filter((m) => app.views.drawn(m.id));
  };

  const normal = (): Vec3Tuple => {
    const n: Vec3Tuple = axis.value === 'x' ? [1, 0, 0] : axis.value === 'z' ? [0, 0, 1] : axis.value === 'y' ? [0, 1, 0] : free;
    return flip.checked ? [-n[0], -n[1], -n[2]] : n;
  };

  /** The span of n · x over the corners of what is cut, scene units. */
  const range = (n: Vec3Tuple, ids: number[]): [number, number] => {
    let lo = Infinity;
    let hi = -Infinity;
    for (const id of ids) {
      const b = view.boxOf(id);
      if (!b) continue;
      for (let k = 0; k < 8; k++) {
        const p = [k & 1 ? b.max.x : b.min.x, k & 2 ? b.max.y : b.min.y, k & 4 ? b.max.z : b.min.z];
        const d = n[0] * p[0]! + n[1] * p[1]! + n[2] * p[2]!;
        lo = Math.min(lo, d);
        hi = Math.max(hi, d);
      }
    }
    return lo <= hi ? [lo, hi] : [0, 0];
  };

  const render = () => {
    const ms = targets();
    if (!plane || ms.length === 0) {
      summary.textContent = on.checked ? 'Nothing to cut: no visible model.' : 'Tick "Cut" to cut.';
      summary.dataset.state = 'idle';
      list.replaceChildren();
      return;
    }
    const got = ms.map((m) => cuts.get(m.id)).filter((c): c is SectionCut => c !== undefined);
    const length = got.reduce((s, c) => s + c.length, 0);
    const area = got.reduce((s, c) => s + c.area, 0);
    const loops = got.reduce((s, c) => s + c.loops, 0);
    const open = got.reduce((s, c) => s + c.openPolylines, 0);
    summary.textContent =
      `${count(got.length)} of ${count(ms.length)} cut · outline ${precise(length)} units, area ${precise(area)} units² ` +
      `(${count(loops)} closed loop${loops === 1 ? '' : 's'}${open ? `, ${count(open)} open: the surface has holes there` : ''})`;
    summary.dataset.state = got.length === ms.length ? 'done' : 'running';
    summary.dataset.length = String(length);
    summary.dataset.area = String(area);
    list.replaceChildren(
      ...got.map((c) => {
        const m = app.scene.get(c.id);
        const s = m?.placement.scale ?? 1;
        const drawn = view.counts(c.id);
        return h(
          'li',
          { 'data-model-id': c.id, 'data-length': c.length, 'data-area': c.area, 'data-file-length': c.length / s, 'data-file-area': c.area / (s * s), 'data-segments': drawn.segments, 'data-cap-triangles': drawn.capTriangles },
          `${m?.name ?? `#${c.id}`}: ${precise(c.length)} / ${precise(c.area)} units² (file units ${precise(c.length / s)} / ${precise(c.area / (s * s))}) · ${count(c.cutTriangles)} triangles cut in ${num(c.ms)} ms`,
        );
      }),
    );
  };

  /** Asks every cut model's section; `keep`: the plane stays where it stands (a model moved),
   * else it goes where the slider says across what is cut now. */
  const request = (keep: boolean) => {
    const ms = targets();
    view.setCut(ms.map((m) => m.id));
    for (const id of [...cuts.keys()]) if (!ms.some((m) => m.id === id)) cuts.delete(id);
    if (ms.length === 0) {
      plane = null;
      dragTo = null;
      view.setExtent([]);
      render();
      return;
    }
    const n = normal();
    const [lo, hi] = range(n, ms.map((m) => m.id));
    const same = plane !== null && plane.normal.every((x, k) => x === n[k]);
    const typed = document.activeElement === offset && Number.isFinite(offset.valueAsNumber);
    // From the slider: rounded to a millionth of the span (the middle of a centred model is 0,
    // not 6e-17).
    const q = hi > lo ? 10 ** Math.floor(Math.log10((hi - lo) / 1e6)) : 1;
    const d =
      dragTo !== null ? dragTo : keep && same && plane ? plane.offset : typed ? offset.valueAsNumber : Math.round((lo + Number(slider.value) * (hi - lo)) / q) * q;
    // A drag of the handle moves the slider with it (pinned at its ends past what is cut).
    if (dragTo !== null && hi > lo) slider.value = String((d - lo) / (hi - lo));
    dragTo = null;
    if (document.activeElement !== offset) offset.value = String(Number(d.toPrecision(6)));
    plane = { normal: n, offset: d };
    view.setPlane(n, d);
    view.setExtent(ms.map((m) => m.id));
    for (const m of ms) {
      void app.core.latest(`section-${m.id}`, 'section', { id: m.id, plane: { normal: n, offset: d } }).then(
        (r) => {
          if (r.dropped || !plane || r.result.id !== m.id || !targets().some((t) => t.id === m.id)) return;
          cuts.set(m.id, r.result);
          view.show(r.result);
          render();
        },
        (err: unknown) => {
          summary.textContent = `Section failed: ${err instanceof Error ? err.message : String(err)}`;
          summary.dataset.state = 'error';
        },
      );
    }
    render();
  };

  /** Where the handle was dragged to, for the next request. */
  let dragTo: number | null = null;
  view.onDrag = (d) => {
    if (!plane) return;
    dragTo = d;
    schedule(true);
  };

  let pending: boolean | null = null;
  const schedule = (keep = false) => {
    if (pending !== null) {
      pending &&= keep;
      return;
    }
    pending = keep;
    queueMicrotask(() => {
      const k = pending ?? false;
      pending = null;
      request(k);
    });
  };

  const takeView = () => {
    const d = view.viewDirection();
    // The plane faces the camera: its +n side (the one taken away) is the camera's side.
    free = [-d[0], -d[1], -d[2]];
  };

  on.addEventListener('change', () => schedule());
  scope.addEventListener('change', () => schedule());
  flip.addEventListener('change', () => schedule());
  axis.addEventListener('change', () => {
    fromView.hidden = axis.value !== 'view';
    if (axis.value === 'view') takeView();
    schedule();
  });
  fromView.addEventListener('click', () => {
    takeView();
    schedule();
  });
  slider.addEventListener('input', () => schedule());
  offset.addEventListener('change', () => {
    const n = normal();
    const [lo, hi] = range(n, targets().map((m) => m.id));
    if (hi > lo && Number.isFinite(offset.valueAsNumber)) slider.value = String((offset.valueAsNumber - lo) / (hi - lo));
    schedule();
  });
  app.scene.subscribe((e) => {
    if (!on.checked) return;
    if (e.kind === 'selected' && scope.value !== 'selected') return;
    // A moved model is cut again where the plane stands.
    schedule(true);
  });

  window.meshscopeSection = { view, cuts: () => [...cuts.values()], plane: () => plane };
  render();
}
