// The Measure tab: point to point on the surface (two clicks, picked through the core's BVHs),
// the distance in scene units and, when both points lie on one model, in that model's file
// units (the placed scale taken out); the angle between two picked faces; and the clearance
// between the selected model and another (the minimum distance, the closest point on each
// drawn) — the number a CAD user wants when collide says 0 pairs.
//
// While the tab is open in a picking mode, a click on the view places a point instead of
// selecting (main.ts asks `takeCanvasClick` first).

import type { App } from '../app';
import type { Tool } from './tools';
import type { ClearanceReport } from '../worker/protocol';
import { MeasureView, type Vec3 } from '../viewer/measure-view';
import { h } from './dom';
import { num, precise } from './format';

type Mode = 'distance' | 'angle' | 'clearance';

interface Picked {
  id: number;
  triangle: number;
  point: Vec3;
  normal: Vec3 | null;
}

declare global {
  interface Window {
    /** Test hooks of the Measure panel: not an API. */
    meshscopeMeasure?: { view: MeasureView; picks: () => Picked[]; clearance: () => ClearanceReport | null };
  }
}

let clickTaker: ((ndcX: number, ndcY: number) => boolean) | null = null;
/** A click on the view at normalised device coordinates: true when the Measure tab took it. */
export function takeCanvasClick(ndcX: number, ndcY: number): boolean {
  return clickTaker?.(ndcX, ndcY) ?? false;
}

export const measureTool: Tool = { id: 'measure', title: 'Measure', setup: setupMeasurePanel };

const sub = (a: Vec3, b: Vec3): Vec3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const dot = (a: Vec3, b: Vec3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];

function setupMeasurePanel(root: HTMLElement, app: App): void {
  const view = new MeasureView(app.viewer);
  const mode = h('select', { 'data-control': 'mode', 'aria-label': 'What to measure' },
    h('option', { value: 'distance' }, 'distance: click two points'),
    h('option', { value: 'angle' }, 'angle: click two faces'),
    h('option', { value: 'clearance' }, 'clearance: selected model to another'));
  const other = h('select', { 'data-control': 'other', 'aria-label': 'The other model' });
  const otherRow = h('label', { hidden: true }, h('span', {}, 'to'), other);
  const measure = h('button', { 'data-action': 'clearance', hidden: true }, 'Measure clearance');
  const clear = h('button', { 'data-action': 'clear-measure' }, 'Clear');
  const result = h('p', { class: 'result', 'data-measure': 'result', 'aria-live': 'polite' });
  const hint = h('p', { class: 'note', 'data-measure': 'hint' });
  root.append(h('h3', {}, 'Measure'), h('label', {}, h('span', {}, 'Measure'), mode), otherRow, h('div', { class: 'row' }, measure, clear), hint, result);

  let picks: Picked[] = [];
  let clearance: ClearanceReport | null = null;
  const visible = () => !root.hidden && root.offsetParent !== null;

  const nameOf = (id: number) => app.scene.get(id)?.name ?? `#${id}`;

  const reset = () => {
    picks = [];
    clearance = null;
    view.clear();
    result.textContent = '';
    result.dataset.state = 'idle';
    for (const k of ['distance', 'fileDistance', 'angle', 'clearance']) delete result.dataset[k];
  };

  const syncMode = () => {
    const m = mode.value as Mode;
    otherRow.hidden = m !== 'clearance';
    measure.hidden = m !== 'clearance';
    hint.textContent =
      m === 'distance' ? 'Click two points on the surface (a third click starts again).' : m === 'angle' ? 'Click two faces: the angle between their normals.' : 'The minimum distance between the selected model and the other, as placed.';
    const sel = app.scene.selected?.id;
    const choices = app.scene.models.filter((x) => x.id !== sel && app.views.drawn(x.id));
    const keep = other.value;
    other.replaceChildren(...choices.map((x) => h('option', { value: x.id, selected: String(x.id) === keep }, x.name)));
  };

  const showDistance = () => {
    const [a, b] = picks;
    if (!a || !b) return;
    view.line(a.point, b.point);
    const d = Math.hypot(...sub(b.point, a.point));
    result.dataset.distance = String(d);
    let text = `${precise(d)} scene units`;
    if (a.id === b.id) {
      const s = app.scene.get(a.id)?.placement.scale ?? 1;
      result.dataset.fileDistance = String(d / s);
      text += ` = ${precise(d / s)} file units of ${nameOf(a.id)} (placed ×${num(s)})`;
    } else text += ` (${nameOf(a.id)} to ${nameOf(b.id)})`;
    result.textContent = text;
    result.dataset.state = 'done';
  };

  const showAngle = () => {
    const [a, b] = picks;
    if (!a?.normal || !b?.normal) return;
    const c = Math.max(-1, Math.min(1, dot(a.normal, b.normal)));
    const deg = (Math.acos(c) * 180) / Math.PI;
    result.dataset.angle = String(deg);
    result.textContent = `${precise(deg)}° between the face normals (${precise(180 - deg)}° between the faces' planes, the other way round)`;
    result.dataset.state = 'done';
  };

  clickTaker = (x, y) => {
    const m = mode.value as Mode;
    if (!visible() || m === 'clearance') return false;
    void pick(x, y, m);
    return true;
  };

  const pick = async (x: number, y: number, m: Mode) => {
    const ray = app.viewer.rayAt(x, y);
    // In a split view, the model drawn on the pointer's side (drawn there even when hidden).
    const ids = ray.only !== null ? (app.scene.get(ray.only) ? [ray.only] : []) : app.scene.models.filter((e) => app.views.drawn(e.id)).map((e) => e.id);
    if (ids.length === 0) return;
    const hit = await app.core.call('pick', { ids, origin: ray.origin, dir: ray.direction });
    if (!hit) return;
    if (picks.length >= 2 || clearance) reset();
    const point: Vec3 = [0, 1, 2].map((k) => ray.origin[k]! + hit.t * ray.direction[k]!) as Vec3;
    const tri = view.triangle(hit.id, hit.triangle);
    picks.push({ id: hit.id, triangle: hit.triangle, point, normal: tri?.normal ?? null });
    view.point(point);
    if (m === 'angle' && tri) view.face(tri.corners);
    if (picks.length === 2) (m === 'distance' ? showDistance : showAngle)();
    else {
      result.textContent = m === 'distance' ? 'One point: click the second.' : 'One face: click the second.';
      result.dataset.state = 'picking';
    }
  };

  measure.addEventListener('click', async () => {
    const a = app.scene.selected?.id;
    const b = Number(other.value);
    if (a === undefined || !other.value) {
      result.textContent = 'Select a model and choose another to measure to.';
      return;
    }
    reset();
    result.dataset.state = 'running';
    try {
      const r = await app.core.call('clearance', { a, b });
      clearance = r;
      const c = r.clearance;
      if (!c) {
        result.textContent = 'A model without triangles has no clearance.';
        result.dataset.state = 'done';
        return;
      }
      view.point(c.pointA);
      view.point(c.pointB);
      view.line(c.pointA, c.pointB);
      result.dataset.clearance = String(c.distance);
      result.textContent = c.touching
        ? `${nameOf(a)} and ${nameOf(b)} touch or intersect (clearance 0): see the Collide tab for the pairs.`
        : `Clearance ${precise(c.distance)} scene units between ${nameOf(a)} (triangle ${c.triangleA}) and ${nameOf(b)} (triangle ${c.triangleB}) · ${num(r.ms)} ms`;
      result.dataset.state = 'done';
    } catch (err) {
      result.textContent = `Clearance failed: ${err instanceof Error ? err.message : String(err)}`;
      result.dataset.state = 'error';
    }
  });
  clear.addEventListener('click', reset);
  mode.addEventListener('change', () => {
    reset();
    syncMode();
  });
  app.scene.subscribe((e) => {
    // A measurement is of the scene as it stood: a move or a removal ends it.
    if (e.kind === 'changed' || e.kind === 'removed') reset();
    syncMode();
  });

  window.meshscopeMeasure = { view, picks: () => picks, clearance: () => clearance };
  syncMode();
  reset();
}
