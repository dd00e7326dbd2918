// The selected model's placement: numeric position / rotation / scale, its size as placed (and
// "set size", "same size for all"), align to local axes, and which axis is up. Every change is
// one command; a field shows the model's value unless the user is typing in it, and leaving a
// field that still holds the model's value records nothing.

import type { App } from '../app';
import { change } from '../commands/update';
import { align as alignCommand, sameSizeForAll, setSize, setUp } from '../commands/placement';
import { sizeOf, type Placement, type SizeMode } from '../state/placement';
import { aboutPivot, type PivotMode } from '../viewer/pivot';
import { h } from './dom';
import { num } from './format';

const DEG = 180 / Math.PI;

export function setupTransformPanel(root: HTMLElement, app: App): void {
  const field = (label: string, key: string, step: string) => {
    const input = h('input', { type: 'number', step, 'data-field': key, 'aria-label': label });
    return { input, row: h('label', {}, h('span', { class: 'field-label' }, label), input) };
  };
  const pos = (['x', 'y', 'z'] as const).map((a) => field(`Position ${a}`, `position-${a}`, 'any'));
  const rot = (['x', 'y', 'z'] as const).map((a) => field(`Rotation ${a} (°)`, `rotation-${a}`, 'any'));
  const scale = field('Scale', 'scale', 'any');
  const sizeValue = h('input', { type: 'number', step: 'any', min: '0', 'data-field': 'size', 'aria-label': 'Size' });
  const sizeMode = h('select', { 'aria-label': 'Size measure' }, h('option', { value: 'diagonal' }, 'box diagonal'), h('option', { value: 'longest' }, 'longest side'));
  const apply = h('button', { title: 'Scale the model uniformly to this size' }, 'Set size');
  const same = h('button', { title: "Give every model the selected one's size" }, 'Same size for all');
  const align = h('button', { title: 'Centre on the area-weighted centroid and turn onto the principal axes (largest along x)' }, 'Align to local axes');
  const upY = h('input', { type: 'radio', name: 'up-axis', value: 'y', 'aria-label': 'Y up' });
  const upZ = h('input', { type: 'radio', name: 'up-axis', value: 'z', 'aria-label': 'Z up' });
  const placed = h('p', { class: 'result', 'data-stat': 'placed-size' });
  const heading = h('h3', { 'data-stat': 'placement-of' }, 'Placement');
  const pivot = h(
    'select',
    { 'aria-label': 'Pivot', title: 'What the gizmo and the rotation and scale fields turn about' },
    h('option', { value: 'centre' }, 'box centre'),
    h('option', { value: 'origin' }, 'file origin'),
  );
  pivot.addEventListener('change', () => app.gizmo.setPivot(pivot.value as PivotMode));

  root.append(
    heading,
    h('div', { class: 'vec-fields' }, ...pos.map((f) => f.row)),
    h('div', { class: 'vec-fields' }, ...rot.map((f) => f.row)),
    scale.row,
    h('label', { class: 'row' }, h('span', {}, 'Pivot:'), pivot),
    h('div', { class: 'row' }, h('span', {}, 'Up:'), h('label', {}, upY, 'Y'), h('label', {}, upZ, 'Z')),
    placed,
    h('div', { class: 'row' }, sizeValue, sizeMode, apply),
    h('div', { class: 'row' }, same, align),
  );

  // What each field shows of a placement (rotation in degrees) and how a typed value goes back.
  // A turn or a scale keeps the gizmo's pivot where it is (the box centre by default), as a
  // drag on the gizmo does; a typed position moves the file origin.
  const turned = (p: Placement, next: Placement): Placement => {
    const m = app.scene.selected;
    return m ? aboutPivot(p, next, app.gizmo.pivotLocal(m.id)) : next;
  };
  const fields: { input: HTMLInputElement; get: (p: Placement) => number; set: (p: Placement, v: number) => Placement }[] = [
    ...pos.map((f, k) => ({
      input: f.input,
      get: (p: Placement) => p.position[k] ?? 0,
      set: (p: Placement, v: number): Placement => ({ ...p, position: p.position.map((x, j) => (j === k ? v : x)) as Placement['position'] }),
    })),
    ...rot.map((f, k) => ({
      input: f.input,
      get: (p: Placement) => (p.rotation[k] ?? 0) * DEG,
      set: (p: Placement, v: number): Placement => turned(p, { ...p, rotation: p.rotation.map((x, j) => (j === k ? v / DEG : x)) as Placement['rotation'] }),
    })),
    { input: scale.input, get: (p: Placement) => p.scale, set: (p: Placement, v: number): Placement => turned(p, { ...p, scale: v }) },
  ];
  /** Fields the user has typed in since they last showed the model's value. */
  const typed = new Set<HTMLInputElement>();
  /** Focused fields a refresh did not rewrite: they show the model's value when left, unless
   * typed in meanwhile. */
  const stale = new Set<HTMLInputElement>();

  let refreshSeq = 0;
  /** `all`: every field not typed in shows the model's value, the focused one too (another
   * model selected, an undo or redo). */
  const refresh = async (all = false) => {
    const m = app.scene.selected;
    root.hidden = !m;
    if (!m) return;
    heading.textContent = `Placement — ${m.name}`;
    heading.title = `The placement of ${m.name} in the scene`;
    // A field the user is typing in keeps what they typed. So does the focused one: writing its
    // value drops the selection the user (or a test's fill) made to type over, and the next
    // key lands after the old value — "1.67796" and a typed "0" gave 1.677960, and the car
    // stayed at x 1.67796 (collide.spec, when an earlier field's edit landed between the
    // select and the typing).
    for (const f of fields) {
      if (typed.has(f.input)) continue;
      if (!all && document.activeElement === f.input) {
        stale.add(f.input);
        continue;
      }
      stale.delete(f.input);
      f.input.value = fmt(f.get(m.placement));
    }
    upY.checked = m.up === 'y';
    upZ.checked = m.up === 'z';
    const seq = ++refreshSeq;
    try {
      const box = await app.editor.placedBox(m.id);
      if (seq !== refreshSeq) return;
      const d = [0, 1, 2].map((k) => (box.max[k] ?? 0) - (box.min[k] ?? 0));
      const diag = sizeOf(box, 'diagonal');
      placed.textContent = `As placed: ${d.map(num).join(' × ')} (diagonal ${num(diag)})`;
      placed.dataset.diagonal = String(diag);
      placed.dataset.longest = String(Math.max(...d));
      if (document.activeElement !== sizeValue) sizeValue.value = fmt(sizeOf(box, sizeMode.value as SizeMode));
    } catch {
      // The model went away while we asked; the next event redraws.
    }
  };

  // Only the field that changed moves the model: the others keep the exact values, not the six
  // digits they show.
  for (const f of fields) {
    f.input.addEventListener('input', () => {
      typed.add(f.input);
      stale.delete(f.input);
    });
    f.input.addEventListener('blur', () => {
      const m = app.scene.selected;
      if (stale.delete(f.input) && m && !typed.has(f.input)) f.input.value = fmt(f.get(m.placement));
    });
    f.input.addEventListener('change', () => {
      typed.delete(f.input);
      const m = app.scene.selected;
      if (!m) return;
      const v = f.input.valueAsNumber;
      if (!Number.isFinite(v) || (f.input === scale.input && !(v > 0))) {
        f.input.value = fmt(f.get(m.placement));
        return;
      }
      // Built when its turn comes: an edit of another field just before may still be on its way,
      // and may move this one (a scale about the pivot moves the position), so "unchanged" is
      // judged then too — judged now, a typed x equal to the old x was dropped, and the pending
      // scale's x stayed (collide.spec found it under load).
      const id = m.id;
      const text = f.input.value;
      void app.run(() => {
        const now = app.scene.get(id);
        if (!now) return null;
        if (text === fmt(f.get(now.placement))) {
          if (!typed.has(f.input) && app.scene.selected?.id === id) f.input.value = text;
          return null;
        }
        return change(app.editor, 'move', id, { placement: f.set(now.placement, v) });
      }, m.name);
    });
  }
  // Undo and redo (Ctrl+Z works in these fields too) put the model's values back in every field.
  app.history.subscribe((step) => {
    if (step !== 'undo' && step !== 'redo') return;
    typed.clear();
    void refresh(true);
  });
  apply.addEventListener('click', () => {
    const m = app.scene.selected;
    if (m) void app.run(() => setSize(app.editor, m.id, sizeValue.valueAsNumber, sizeMode.value as SizeMode), m.name);
  });
  sizeValue.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') apply.click();
  });
  sizeMode.addEventListener('change', () => void refresh());
  same.addEventListener('click', () => {
    const m = app.scene.selected;
    if (m) void app.run(() => sameSizeForAll(app.editor, m.id, sizeMode.value as SizeMode), m.name);
  });
  align.addEventListener('click', () => {
    const m = app.scene.selected;
    if (m) void app.run(() => alignCommand(app.editor, m.id), m.name);
  });
  for (const r of [upY, upZ]) {
    r.addEventListener('change', () => {
      const m = app.scene.selected;
      if (m && r.checked) void app.run(() => setUp(app.editor, m.id, r.value as 'y' | 'z'), m.name);
    });
  }
  app.scene.subscribe((e) => {
    if (e.kind === 'selected') typed.clear();
    if (e.kind === 'selected' || e.kind === 'removed' || (e.kind === 'changed' && e.id === app.scene.selected?.id)) void refresh(e.kind === 'selected');
  });
  void refresh();
}

/** Up to 6 significant digits, without trailing zeros: what a user types back. */
function fmt(x: number): string {
  if (x === 0) return '0';
  return Number(x.toPrecision(6)).toString();
}
