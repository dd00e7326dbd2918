// Reading the core's `Defaults` (one table for every default and limit, read once at boot). The
// option types in it leave their fields optional — `{}` from JavaScript means "the defaults" —
// so the table's type does too, though the core fills every one. A missing value is the core
// breaking its own table: it fails loudly here rather than the page writing a default of its own.

export function given<T>(value: T | null | undefined, what: string): T {
  if (value === undefined || value === null) throw new Error(`the core's defaults have no ${what}`);
  return value;
}
