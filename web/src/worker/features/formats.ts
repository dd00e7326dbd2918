// Worker side of the formats feature (messages in protocol/formats.ts), over the WASM Workspace.

import type { FormatsMethods, NamedBytes, TextureBytes } from '../protocol';
import type { Env, Handlers } from '../core';

/** A copy out of WASM memory as its own ArrayBuffer, so it can be transferred. */
function own(bytes: Uint8Array): ArrayBuffer {
  return bytes.slice().buffer;
}

export function formatsHandlers(env: Env): Handlers<keyof FormatsMethods> {
  return {
    exportFiles({ id, options }) {
      const files: NamedBytes[] = env.ws().exportFiles(id, options).map((f) => ({ name: f.name, bytes: own(f.bytes) }));
      return [{ files }, files.map((f) => f.bytes)];
    },
    textures({ id }) {
      const images: TextureBytes[] = env.ws().textures(id).map((t) => ({ name: t.name, mime: t.mime, bytes: own(t.bytes) }));
      return [{ images }, images.map((t) => t.bytes)];
    },
  };
}
