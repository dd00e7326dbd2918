// A model card's downloads: a format menu (OBJ with its MTL and images, binary STL, PLY, GLB
// with its textures embedded) and two buttons, as placed in the scene or in the file's own
// coordinates. The core writes the files; the page only saves them.

import type { ExportFormat } from '../worker/protocol';
import { h } from './dom';

const FORMATS: { format: ExportFormat; label: string; note: string }[] = [
  { format: 'obj', label: 'OBJ', note: 'OBJ, with its MTL and texture images when it has them' },
  { format: 'glb', label: 'GLB', note: 'GLB, textures embedded' },
  { format: 'ply', label: 'PLY', note: 'binary PLY, with UVs and vertex colours' },
  { format: 'stl', label: 'STL', note: 'binary STL, positions only' },
];

export interface ExportMenu {
  element: HTMLElement;
  /** Labels that name the model (it can be renamed). */
  update(name: string): void;
}

/** The menu of one card; `save(format, placed)` downloads. */
export function exportMenu(save: (format: ExportFormat, placed: boolean) => void): ExportMenu {
  const select = h('select', { class: 'export-format' }, ...FORMATS.map((f) => h('option', { value: f.format }, f.label)));
  const placed = h('button', { class: 'icon download' });
  const inFile = h('button', { class: 'icon download-file' });
  let name = '';
  const chosen = () => FORMATS.find((f) => f.format === select.value) ?? FORMATS[0]!;
  const label = () => {
    const f = chosen();
    placed.textContent = f.label;
    inFile.textContent = `${f.label} (file)`;
    select.title = `Download format: ${f.note}`;
    select.setAttribute('aria-label', `Download format for ${name}`);
    placed.title = `Download ${f.label}, as placed in the scene`;
    placed.setAttribute('aria-label', `Download ${name} as ${f.label}`);
    inFile.title = `Download ${f.label} in its own file coordinates`;
    inFile.setAttribute('aria-label', `Download ${name} as ${f.label} in file coordinates`);
  };
  for (const [b, where] of [[placed, true], [inFile, false]] as const) {
    b.addEventListener('click', (e) => {
      e.stopPropagation();
      save(chosen().format, where);
    });
  }
  select.addEventListener('click', (e) => e.stopPropagation());
  select.addEventListener('change', label);
  const element = h('span', { class: 'export-menu' }, select, placed, inFile);
  return {
    element,
    update(next) {
      name = next;
      label();
    },
  };
}
