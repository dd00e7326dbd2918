// Generated test meshes, so tests of size and speed need no big files in the repo.

/** A closed torus of `u × v` quads split into 2·u·v triangles, outward-facing. */
export function torusObj(u: number, v: number, R = 1, r = 0.35): string {
  const lines: string[] = [];
  for (let i = 0; i < u; i++) {
    const a = (i / u) * 2 * Math.PI;
    for (let j = 0; j < v; j++) {
      const b = (j / v) * 2 * Math.PI;
      const x = (R + r * Math.cos(b)) * Math.cos(a);
      const y = (R + r * Math.cos(b)) * Math.sin(a);
      lines.push(`v ${x.toFixed(6)} ${y.toFixed(6)} ${(r * Math.sin(b)).toFixed(6)}`);
    }
  }
  const at = (i: number, j: number) => ((i % u) * v + (j % v)) + 1;
  for (let i = 0; i < u; i++) {
    for (let j = 0; j < v; j++) {
      const [p, q, s, t] = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
      lines.push(`f ${p} ${q} ${s}`, `f ${p} ${s} ${t}`);
    }
  }
  return lines.join('\n') + '\n';
}
