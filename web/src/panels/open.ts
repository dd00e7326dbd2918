// Opening files: the picker and drag-and-drop anywhere on the page, several files at once.
// Models of every format the core reads, and the companions they name (an OBJ's .mtl and
// images, a glTF's .bin and images), picked or dropped together.

/** What the core reads as a model (by content first, then extension). */
export const MODEL_EXTENSIONS = ['obj', 'stl', 'ply', 'gltf', 'glb', '3mf'];
/** Files a model names and the core takes by name: material libraries, buffers, images. */
export const COMPANION_EXTENSIONS = ['mtl', 'bin', 'png', 'jpg', 'jpeg', 'webp'];

const extension = (name: string) => name.slice(name.lastIndexOf('.') + 1).toLowerCase();

/** Files opened together, sorted: models, companions, and the rest (each an error card). */
export function sortFiles(files: File[]): { models: File[]; companions: File[]; other: File[] } {
  const out = { models: [] as File[], companions: [] as File[], other: [] as File[] };
  for (const f of files) {
    const ext = extension(f.name);
    if (MODEL_EXTENSIONS.includes(ext)) out.models.push(f);
    else if (COMPANION_EXTENSIONS.includes(ext)) out.companions.push(f);
    else out.other.push(f);
  }
  return out;
}

export function setupOpen(input: HTMLInputElement, button: HTMLElement, overlay: HTMLElement, onFiles: (files: File[]) => void): void {
  input.accept = [...MODEL_EXTENSIONS, ...COMPANION_EXTENSIONS].map((e) => `.${e}`).join(',');
  button.title = `Open models (O): ${MODEL_EXTENSIONS.map((e) => `.${e}`).join(' ')}, with their .mtl, .bin and images; or drop them anywhere`;
  button.addEventListener('click', () => input.click());
  input.addEventListener('change', () => {
    const files = [...(input.files ?? [])];
    input.value = '';
    if (files.length > 0) onFiles(files);
  });

  const hasFiles = (e: DragEvent) => e.dataTransfer?.types.includes('Files') ?? false;
  let depth = 0;
  document.addEventListener('dragenter', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    depth++;
    overlay.hidden = false;
  });
  document.addEventListener('dragover', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
  });
  document.addEventListener('dragleave', () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) overlay.hidden = true;
  });
  document.addEventListener('drop', (e) => {
    e.preventDefault();
    depth = 0;
    overlay.hidden = true;
    const files = [...(e.dataTransfer?.files ?? [])];
    if (files.length > 0) onFiles(files);
  });
}
