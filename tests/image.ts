// Pixel checks on screenshots, so a blank or frozen canvas cannot pass.

import { PNG } from 'pngjs';

export interface ImageSummary {
  width: number;
  height: number;
  /** Distinct RGB colours. */
  colours: number;
  /** Share of pixels that differ from the top-left pixel (the background). */
  nonBackground: number;
}

export function summarize(png: Buffer): ImageSummary {
  const img = PNG.sync.read(png);
  const seen = new Set<number>();
  const d = img.data;
  const bg = ((d[0] ?? 0) << 16) | ((d[1] ?? 0) << 8) | (d[2] ?? 0);
  let other = 0;
  for (let i = 0; i < d.length; i += 4) {
    const c = ((d[i] ?? 0) << 16) | ((d[i + 1] ?? 0) << 8) | (d[i + 2] ?? 0);
    seen.add(c);
    if (c !== bg) other++;
  }
  return { width: img.width, height: img.height, colours: seen.size, nonBackground: other / (img.width * img.height) };
}

/** Share of pixels whose colour differs by more than `tolerance` (per channel) between two
 * screenshots of the same size. */
export function difference(a: Buffer, b: Buffer, tolerance = 8): number {
  const x = PNG.sync.read(a);
  const y = PNG.sync.read(b);
  if (x.width !== y.width || x.height !== y.height) throw new Error('screenshots differ in size');
  let changed = 0;
  for (let i = 0; i < x.data.length; i += 4) {
    for (let k = 0; k < 3; k++) {
      if (Math.abs((x.data[i + k] ?? 0) - (y.data[i + k] ?? 0)) > tolerance) {
        changed++;
        break;
      }
    }
  }
  return changed / (x.width * x.height);
}
