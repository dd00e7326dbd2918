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

/** "car.obj" → "car-placed.obj"; names stay readable on every OS. */
export function fileName(base: string, suffix: string, ext: string): string {
  const stem = base.replace(/\.[^.]*$/, '').replace(/[^\w.-]+/g, '_');
  return `${stem}${suffix ? `-${suffix}` : ''}.${ext}`;
}
