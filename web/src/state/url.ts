// The scene as a URL: which built-in models, where they stand, and the panels' settings,
// round-trip through the hash (`#state=…`), so a view of the built-in models can be shared and
// reloaded. Panels add their own settings with `persist`, and say when one changed: the hash is
// rewritten then, not at the next scene change. Uploaded files cannot be in a URL (they never
// leave the tab); a shared view lists only built-in models.

import type { Placement } from './placement';

export interface ModelState {
  /** A built-in model's file name (models/NAME), as the scene calls it. */
  file: string;
  name: string;
  placement: Placement;
  up: 'y' | 'z';
  visible: boolean;
  color: number | null;
}

export interface SceneHash {
  models: ModelState[];
  selected: number | null;
  settings: Record<string, unknown>;
}

const providers = new Map<string, { get: () => unknown; set: (v: unknown) => void }>();
let onChange: () => void = () => {};

/** A panel setting that belongs in the shared URL. `set` is called once on load if present;
 * the function returned is to be called whenever the setting changes. */
export function persist(key: string, get: () => unknown, set: (v: unknown) => void): () => void {
  providers.set(key, { get, set });
  if (pending && key in pending.settings) set(pending.settings[key]);
  return () => onChange();
}

/** Who rewrites the hash when a setting changes (main.ts). */
export function onSettingChange(f: () => void): void {
  onChange = f;
}

let pending: SceneHash | null = null;

export function readHash(): SceneHash | null {
  const m = /[#&]state=([^&]*)/.exec(location.hash);
  if (!m?.[1]) return null;
  try {
    const v = JSON.parse(decodeURIComponent(m[1])) as SceneHash;
    if (!Array.isArray(v.models)) return null;
    pending = { models: v.models, selected: v.selected ?? null, settings: v.settings ?? {} };
    return pending;
  } catch {
    return null;
  }
}

/** Settings from the hash, for panels that register after the load. */
export function pendingSetting(key: string): unknown {
  return pending?.settings[key];
}

export function writeHash(models: ModelState[], selected: number | null): void {
  const settings: Record<string, unknown> = {};
  for (const [k, p] of providers) settings[k] = p.get();
  const state: SceneHash = { models, selected, settings };
  const hash = `#state=${encodeURIComponent(JSON.stringify(state))}`;
  if (location.hash !== hash) history.replaceState(null, '', hash);
}
