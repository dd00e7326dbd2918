// The selected model's placement: numeric position / rotation / scale, its size as placed (and
// "set size", "same size for all"), align to local axes, and which axis is up. Every change is
// one undoable step through the app.

import type { App, SizeMode } from '../app';
import { sizeOf } from '../app';
import type { Transform } from '../state/scene';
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

  root.append(
    h('h3', {}, 'Placement'),
    h('div', { class: 'vec-fields' }, ...pos.map((f) => f.row)),
    h('div', { class: 'vec-fields' }, ...rot.map((f) => f.row)),
    scale.row,
    h('div', { class: 'row' }, h('span', {}, 'Up:'), h('label', {}, upY, 'Y'), h('label', {}, upZ, 'Z')),
    placed,
    h('div', { class: 'row' }, sizeValue, sizeMode, apply),
    h('div', { class: 'row' }, same, align),
  );

  let refreshSeq = 0;
  const refresh = async () => {
    const m = app.scene.selected;
    root.hidden = !m;
    if (!m) return;
    const t = m.transform;
    // A field the user is typing in keeps what they typed.
    const show = (i: HTMLInputElement, v: number) => {
      if (document.activeElement !== i) i.value = fmt(v);
    };
    pos.forEach((f, k) => show(f.input, t.position[k] ?? 0));
    rot.forEach((f, k) => show(f.input, (t.rotation[k] ?? 0) * DEG));
    show(scale.input, t.scale);
    upY.checked = m.up === 'y';
    upZ.checked = m.up === 'z';
    const seq = ++refreshSeq;
    try {
      const box = await app.core.call('placedBox', { id: m.id });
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

  const edited = () => {
    const m = app.scene.selected;
    if (!m) return;
    const read = (i: HTMLInputElement, fallback: number) => (Number.isFinite(i.valueAsNumber) ? i.valueAsNumber : fallback);
    const t: Transform = {
      position: [0, 1, 2].map((k) => read(pos[k]!.input, m.transform.position[k] ?? 0)) as Transform['position'],
      rotation: [0, 1, 2].map((k) => read(rot[k]!.input, (m.transform.rotation[k] ?? 0) * DEG) / DEG) as Transform['rotation'],
      scale: read(scale.input, m.transform.scale),
    };
    if (!(t.scale > 0)) {
      scale.input.value = fmt(m.transform.scale);
      return;
    }
    void app.setTransform(m.id, t, 'move');
  };
  for (const f of [...pos, ...rot, scale]) f.input.addEventListener('change', edited);
  apply.addEventListener('click', () => {
    const m = app.scene.selected;
    if (m) void app.setSize(m.id, sizeValue.valueAsNumber, sizeMode.value as SizeMode);
  });
  sizeValue.addEventListener('keydown', (e) => {
    if (e.key === 'Enter') apply.click();
  });
  sizeMode.addEventListener('change', () => void refresh());
  same.addEventListener('click', () => {
    const m = app.scene.selected;
    if (m) void app.sameSizeForAll(m.id, sizeMode.value as SizeMode);
  });
  align.addEventListener('click', () => {
    const m = app.scene.selected;
    if (m) void app.align(m.id);
  });
  for (const r of [upY, upZ]) {
    r.addEventListener('change', () => {
      const m = app.scene.selected;
      if (m && r.checked) void app.setUp(m.id, r.value as 'y' | 'z');
    });
  }
  app.scene.subscribe((e) => {
    if (e.kind === 'selected' || e.kind === 'removed' || (e.kind === 'changed' && e.id === app.scene.selected?.id)) void refresh();
  });
  void refresh();
}

/** Up to 6 significant digits, without trailing zeros: what a user types back. */
function fmt(x: number): string {
  if (x === 0) return '0';
  return Number(x.toPrecision(6)).toString();
}
