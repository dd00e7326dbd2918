// Saving results: the browser's download of a Blob built in the page (nothing leaves it).

export function download(name: string, data: Blob): void {
  const url = URL.createObjectURL(data);
  const a = document.createElement('a');
  a.href = url;
  a.download = name;
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/** A model's download name (the core's `ModelInfo.fileName`, from lineage: "cow-qem-10pct.obj")
 * with a suffix and maybe another extension: ("car.obj", "placed") → "car-placed.obj",
 * ("car.obj", "bounds", "json") → "car-bounds.json". Names stay readable on every OS. */
export function fileName(modelFile: string, suffix: string, ext?: string): string {
  const dot = modelFile.lastIndexOf('.');
  const stem = (dot > 0 ? modelFile.slice(0, dot) : modelFile).replace(/[^\w.-]+/g, '_');
  return `${stem}${suffix ? `-${suffix}` : ''}.${ext ?? (dot > 0 ? modelFile.slice(dot + 1) : 'obj')}`;
}
