// The formats feature's messages: a model or level written in any format the core writes (OBJ
// with its MTL and images, binary STL, PLY, GLB), and the texture images its materials name.
// Bytes cross as transferred ArrayBuffers.

import type { ExportFormat, ExportOptions } from '../../wasm/meshscope';
import type { NamedBytes } from './index';

export type { ExportFormat, ExportOptions } from '../../wasm/meshscope';

/** A texture image by the name its material gives it (`MaterialStats.maps[].file`). */
export interface TextureBytes extends NamedBytes {
  mime: string;
}

export interface FormatsMethods {
  /** The files of entry `id` in `options.format`: the model file first, then (OBJ) its MTL
   * and the texture images the core has, each under its download name. */
  exportFiles: { args: { id: number; options: ExportOptions }; result: { files: NamedBytes[] } };
  /** The texture images entry `id`'s materials name that the core has (a GLB's own, or files
   * opened with the model); a missing one is a warning on the card, not an error. */
  textures: { args: { id: number }; result: { images: TextureBytes[] } };
}
