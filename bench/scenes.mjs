// The two shared collision scenes every collide bench runs (collide.bench, build-ab, query-ab):
// B scaled about its origin, then moved (issue 14's scenes), the pair count each must give, and
// MeshLib as quoted in issue 14 (native, TBB, this machine kind, another day; printed only when
// it cannot be timed here): both trees, first query, warm query, ms.

/** @type {{ a: string, b: string, scale: number, move: [number, number, number], want: number, meshlib: { build: number, first: number, warm: number } }[]} */
export const SCENES = [
  { a: 'armadillo.obj', b: 'car.obj', scale: 0.02, move: [0, -0.3, 0], want: 1220, meshlib: { build: 8.8, first: 2.2, warm: 1.7 } },
  { a: 'armadillo-100k.obj', b: 'stanford-bunny.obj', scale: 400, move: [0, 20, 0], want: 2548, meshlib: { build: 42, first: 6.7, warm: 5.2 } },
];
