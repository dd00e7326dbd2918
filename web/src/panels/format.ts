// Number formatting for the panels. OBJ carries no unit, so lengths are in "file units".

export function count(n: number): string {
  return n.toLocaleString('en-US');
}

/** Three significant digits, switching to exponent form outside 1e-3..1e6. */
export function num(x: number): string {
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e6 || a < 1e-3) return x.toExponential(2);
  return Number(x.toPrecision(3)).toString();
}

/** Six significant digits: area and volume are what users compare against other tools. */
export function precise(x: number): string {
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1e9 || a < 1e-6) return x.toExponential(5);
  return Number(x.toPrecision(6)).toString();
}

export function size(min: readonly number[], max: readonly number[]): string {
  return [0, 1, 2].map((k) => num((max[k] ?? 0) - (min[k] ?? 0))).join(' × ') + ' units';
}

export function plural(n: number, one: string, many = `${one}s`): string {
  return `${count(n)} ${n === 1 ? one : many}`;
}
