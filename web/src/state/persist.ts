// The scene kept in this browser, so a reload (or a worker that died) loses nothing: the core's
// scene recipe and the bytes it names (loaded files by id, material libraries in order) in
// IndexedDB. Nothing here is ever sent anywhere; it stays in this origin's storage until
// "Clear saved scene".
//
// Bytes are copied when a file is opened, before they are transferred to the worker, and
// written under a key of their own; a load that succeeds ties its id to that
// key (`commit`). The recipe comes from the core with every reply that changed it; the record
// (`meta`) is rewritten a moment after the last change, so a drag writes once. Bytes no record
// names are deleted at the next boot, not at once: a worker that dies after "Clear saved scene"
// still finds them.
//
// Without IndexedDB (a private window that refuses it) the bytes stay in memory: crash recovery
// still works, a reload starts over.

import type { ReplayBytes } from '../worker/client';
import type { NamedBytes, SceneRecipe } from '../worker/protocol';

const DB_NAME = 'meshscope';
const BYTES = 'bytes';
const META = 'meta';
const RECORD = 'scene';
/** The quiet time before the record is rewritten (a drag changes the recipe every frame). */
const WRITE_DELAY_MS = 100;

/** What is saved: the recipe, where its bytes are, and what the page needs besides the core's
 * scene (the hash it last wrote, which models are built-in ones). */
export interface SavedScene {
  version: 1;
  recipe: SceneRecipe;
  /** Loaded entry id → key of its bytes. */
  files: Record<number, string>;
  /** The recipe's material libraries, in order: name and key of its bytes. */
  libraries: { name: string; key: string }[];
  hash: string;
  /** Model id → built-in file name (models/NAME), for the URL hash. */
  builtIn: Record<number, string>;
  savedAt: number;
}

function request<T>(r: IDBRequest<T>): Promise<T> {
  return new Promise((resolve, reject) => {
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => reject(r.error ?? new Error('IndexedDB request failed'));
  });
}

function openDb(): Promise<IDBDatabase | null> {
  if (typeof indexedDB === 'undefined') return Promise.resolve(null);
  return new Promise((resolve) => {
    let r: IDBOpenDBRequest;
    try {
      r = indexedDB.open(DB_NAME, 1);
    } catch {
      resolve(null);
      return;
    }
    r.onupgradeneeded = () => {
      r.result.createObjectStore(BYTES);
      r.result.createObjectStore(META);
    };
    r.onsuccess = () => resolve(r.result);
    r.onerror = () => resolve(null);
    r.onblocked = () => resolve(null);
  });
}

export class SceneStore {
  private readonly db = openDb();
  /** Bytes by key when there is no database. */
  private readonly memory = new Map<string, ArrayBuffer>();
  private files = new Map<number, string>();
  private libraries: { name: string; key: string }[] = [];
  private recipe: SceneRecipe | null = null;
  private hash = '';
  private builtIn: Record<number, string> = {};
  private keys = 0;
  private timer: ReturnType<typeof setTimeout> | null = null;
  private writes: Promise<void> = Promise.resolve();
  /** Files read again for `keepFile` and not yet kept. */
  private reading: Promise<void> = Promise.resolve();
  /** After "Clear saved scene": nothing is written until the page is loaded again. */
  private paused = false;
  /** This page has had a model (or restored a saved scene): from then on every change is saved. */
  private held = false;
  /** Between `adopt` and `restored`, the core's recipes predate the replay: the core's first
   * reply of a boot carries its empty scene, and taken as the user's, it would drop every saved
   * file (and delete its bytes). The latest such recipe waits here for `restored`. */
  private restoring: { recipe: SceneRecipe | null } | null = null;

  /** Keeps the material libraries sent with a file before they go to the worker (which
   * registers them even when the load then fails). */
  stageLibraries(materials: NamedBytes[]): void {
    for (const m of materials) {
      const k = this.key('mtl');
      this.put(k, m.bytes, true);
      this.libraries.push({ name: m.name, key: k });
    }
  }

  /** Keeps the bytes of loaded file `id` once `read` gives them: the app reads the file again
   * after its card is shown (the bytes the load used went to the worker), so neither the copy
   * nor the database write is on the pick's critical path. A replay waits for them. */
  keepFile(id: number, read: Promise<ArrayBuffer>): void {
    const kept = read.then(
      (bytes) => {
        const key = this.key('file');
        this.put(key, bytes, false);
        this.files.set(id, key);
        this.schedule();
      },
      // Unreadable now (the file changed or went away): the model is not saved.
      () => undefined,
    );
    this.reading = this.reading.then(() => kept);
  }

  /** The core's latest recipe: what the record saves, and what says which bytes are still needed. */
  recipeChanged(recipe: SceneRecipe): void {
    if (this.restoring) {
      this.restoring.recipe = recipe;
      return;
    }
    this.recipe = recipe;
    // A library registered by a call that trapped is not in the recipe (the core dropped it).
    this.libraries.length = Math.min(this.libraries.length, recipe.libraries.length);
    const loaded = new Set(recipe.entries.filter((e) => e.origin.kind === 'loaded').map((e) => e.id));
    const gone = [...this.files].filter(([id]) => !loaded.has(id));
    for (const [id] of gone) this.files.delete(id);
    if (this.paused) return;
    this.remove(gone.map(([, key]) => key));
    this.schedule();
  }

  /** The page's own part of the record: its URL hash and which models are built-in ones. */
  pageChanged(hash: string, builtIn: Record<number, string>): void {
    this.hash = hash;
    this.builtIn = builtIn;
    this.schedule();
  }

  /** The saved scene, if there is one, after deleting the bytes it does not name. Nothing of
   * it is taken over until `adopt`: a boot that opens a shared link instead saves its own. */
  async read(): Promise<SavedScene | null> {
    const db = await this.db;
    if (!db) return null;
    try {
      const saved = (await request(db.transaction(META).objectStore(META).get(RECORD))) as SavedScene | undefined;
      const keep = new Set(saved ? [...Object.values(saved.files), ...saved.libraries.map((l) => l.key)] : []);
      const all = (await request(db.transaction(BYTES).objectStore(BYTES).getAllKeys())) as string[];
      this.remove(all.filter((k) => !keep.has(k)));
      return saved && saved.version === 1 ? saved : null;
    } catch {
      return null;
    }
  }

  /** The boot restores `saved`: its bytes' keys are taken over (later saves name them too),
   * and the core's recipes wait until `restored`. */
  adopt(saved: SavedScene): void {
    this.files = new Map(Object.entries(saved.files).map(([id, key]) => [Number(id), key]));
    this.libraries = saved.libraries.slice();
    this.recipe = saved.recipe;
    this.hash = saved.hash;
    this.builtIn = saved.builtIn;
    this.held = true;
    this.restoring = { recipe: null };
  }

  /** The replay is done (`ok`) or failed: from here the core's recipe is the scene again. After a
   * failed replay the saved record stays as it was until the user changes something. */
  restored(ok: boolean): void {
    const latest = this.restoring?.recipe;
    this.restoring = null;
    if (ok && latest) this.recipeChanged(latest);
  }

  /** What a replay of `recipe` reads: the bytes of its loaded entries and libraries (a file
   * whose bytes are missing is left out, and the replay reports it lost). */
  async bytes(recipe: SceneRecipe): Promise<ReplayBytes> {
    await this.reading;
    const files: ReplayBytes['files'] = [];
    for (const e of recipe.entries) {
      const key = e.origin.kind === 'loaded' ? this.files.get(e.id) : undefined;
      const bytes = key && (await this.get(key));
      if (bytes) files.push({ id: e.id, bytes });
    }
    const libraries: NamedBytes[] = [];
    for (const l of this.libraries.slice(0, recipe.libraries.length)) {
      const bytes = await this.get(l.key);
      if (!bytes) break;
      libraries.push({ name: l.name, bytes });
    }
    return { files, libraries };
  }

  /** Forgets the saved record (a reload then starts with the default scene) and saves nothing
   * more from this page. */
  async clear(): Promise<void> {
    this.paused = true;
    if (this.timer) clearTimeout(this.timer);
    this.timer = null;
    await this.writes;
    const db = await this.db;
    if (db) await request(db.transaction(META, 'readwrite').objectStore(META).delete(RECORD)).catch(() => undefined);
  }

  /** Resolves once every write asked for so far is done (tests, and before a reload). */
  async idle(): Promise<void> {
    await this.reading;
    if (this.timer) {
      clearTimeout(this.timer);
      this.timer = null;
      this.write();
    }
    await this.writes;
  }

  private key(kind: string): string {
    return `${kind}-${Date.now().toString(36)}-${(this.keys++).toString(36)}`;
  }

  private schedule(): void {
    // A page that never held a model (`?scene=empty` before anything is opened) saves nothing:
    // it would replace the saved scene with an empty one, and the next plain visit would open
    // empty. Once it has held one, an emptied scene is the user's and is kept.
    if (this.recipe && this.recipe.entries.length > 0) this.held = true;
    if (this.paused || !this.recipe || !this.held) return;
    if (this.timer) clearTimeout(this.timer);
    this.timer = setTimeout(() => {
      this.timer = null;
      this.write();
    }, WRITE_DELAY_MS);
  }

  private write(): void {
    const recipe = this.recipe;
    if (this.paused || !recipe) return;
    const record: SavedScene = {
      version: 1,
      recipe,
      files: Object.fromEntries(this.files),
      libraries: this.libraries.slice(0, recipe.libraries.length),
      hash: this.hash,
      builtIn: this.builtIn,
      savedAt: Date.now(),
    };
    this.writes = this.writes.then(async () => {
      const db = await this.db;
      if (db) await request(db.transaction(META, 'readwrite').objectStore(META).put(record, RECORD)).catch(() => undefined);
    });
  }

  /** `copy`: the caller transfers `bytes` to the worker right after, so they are copied now. */
  private put(key: string, bytes: ArrayBuffer, copy: boolean): void {
    const kept = copy ? bytes.slice(0) : bytes;
    this.writes = this.writes.then(async () => {
      const db = await this.db;
      if (!db) this.memory.set(key, kept);
      else await request(db.transaction(BYTES, 'readwrite').objectStore(BYTES).put(kept, key)).catch(() => undefined);
    });
  }

  private async get(key: string): Promise<ArrayBuffer | undefined> {
    const db = await this.db;
    if (!db) return this.memory.get(key);
    await this.writes;
    return (await request(db.transaction(BYTES).objectStore(BYTES).get(key)).catch(() => undefined)) as ArrayBuffer | undefined;
  }

  private remove(keys: string[]): void {
    if (keys.length === 0) return;
    for (const k of keys) this.memory.delete(k);
    this.writes = this.writes.then(async () => {
      const db = await this.db;
      if (!db) return;
      const store = db.transaction(BYTES, 'readwrite').objectStore(BYTES);
      await Promise.all(keys.map((k) => request(store.delete(k)).catch(() => undefined)));
    });
  }
}
