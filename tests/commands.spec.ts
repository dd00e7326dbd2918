// The page's commands and history on their own (Node, a fake core): what undo promises —
// every step undoes and redoes, nothing the history can still reach is freed, what it can no
// longer reach is, steps run in order and each is built from the scene the steps before left.

import { expect, test } from '@playwright/test';
import { History, type Command } from '../web/src/commands/history';
import { SceneEditor, type ModelObjects } from '../web/src/commands/editor';
import { CopyCommand, DeleteCommand } from '../web/src/commands/lifecycle';
import { LevelCommand } from '../web/src/commands/level';
import { change, toggleVisible } from '../web/src/commands/update';
import { quarterTurnX } from '../web/src/state/placement';
import { SceneState, type SceneEvent } from '../web/src/state/scene';
import type { CoreClient } from '../web/src/worker/client';
import type { MeshStats, ModelInfo, Placement, ScenePatch } from '../web/src/worker/protocol';

const AT: Placement = { position: [0, 0, 0], rotation: [0, 0, 0], scale: 1 };

/** The core's scene in a few lines: entries, tombstones, purges. */
class FakeCore {
  readonly entries = new Map<number, ModelInfo>();
  readonly purged: number[] = [];
  private next = 1;

  add(name: string, origin: ModelInfo['origin'] = { kind: 'loaded', file: name }, level: ModelInfo['level'] = null): ModelInfo {
    const id = this.next++;
    const source = origin.kind === 'loaded' ? undefined : this.entries.get(origin.source);
    const info: ModelInfo = {
      id,
      name,
      origin,
      original: source?.original ?? id,
      level,
      placement: source?.placement ?? AT,
      matrix: [],
      visible: true,
      color: source?.color ?? null,
      up: 'y',
      deleted: false,
      stats: { triangles: 100 } as MeshStats,
      warnings: [],
      fileName: name,
    };
    this.entries.set(id, info);
    return info;
  }

  private entry(id: number): ModelInfo {
    const e = this.entries.get(id);
    if (!e) throw Object.assign(new Error(`no model ${id}`), { code: 'unknown-model' });
    return e;
  }

  private set(id: number, change: Partial<ModelInfo>): { info: ModelInfo } {
    const info = { ...this.entry(id), ...change };
    this.entries.set(id, info);
    return { info };
  }

  async call(method: string, args: { id: number; patch?: ScenePatch }): Promise<unknown> {
    await Promise.resolve();
    switch (method) {
      case 'update': {
        const p = args.patch ?? {};
        const change: Partial<ModelInfo> = {};
        if (p.name != null) change.name = p.name;
        if (p.placement != null) change.placement = p.placement;
        if (p.visible != null) change.visible = p.visible;
        if (p.up != null) change.up = p.up;
        if (p.color !== undefined) change.color = p.color;
        return this.set(args.id, change);
      }
      case 'delete':
        return this.set(args.id, { deleted: true });
      case 'restore':
        if (!this.entry(args.id).deleted) throw new Error('not deleted');
        return this.set(args.id, { deleted: false });
      case 'purge':
        this.purged.push(args.id);
        return { removed: this.entries.delete(args.id) };
      case 'copy':
        return { info: this.add(`${this.entry(args.id).name} (copy)`, { kind: 'copyOf', source: args.id }, this.entry(args.id).level) };
      case 'simplify': {
        const level = { method: 'qem' as const, passes: 0, triangles: 10, originalTriangles: 100, percentOfOriginal: 10 };
        const info = this.add(`${this.entry(args.id).name} qem`, { kind: 'simplifiedFrom', source: args.id, options: {} }, level);
        return { report: { id: info.id }, info, buffers: {} };
      }
      default:
        throw new Error(`the fake core has no ${method}`);
    }
  }
}

const objects: ModelObjects = { prepare() {}, prepareCopy: () => true, dispose() {} };

function setup(...names: string[]) {
  const core = new FakeCore();
  const scene = new SceneState();
  const failures: unknown[] = [];
  const editor = new SceneEditor(core as unknown as CoreClient, scene, objects, (e) => failures.push(e));
  for (const n of names) scene.apply(core.add(n));
  const history = new History();
  const live = () => scene.models.map((m) => m.name);
  return { core, scene, editor, history, live, failures };
}

test('a model deleted, brought back and deleted again comes back again; nothing is purged while undo can reach it', async () => {
  const { core, editor, history, live } = setup('armadillo.obj', 'car.obj');
  for (let round = 0; round < 3; round++) {
    await history.run(() => new DeleteCommand(editor, 1));
    expect(live()).toEqual(['car.obj']);
    await history.undo();
    expect(live(), `undo #${round}`).toEqual(['armadillo.obj', 'car.obj']);
  }
  await history.redo();
  expect(live()).toEqual(['car.obj']);
  await history.undo();
  expect(live()).toEqual(['armadillo.obj', 'car.obj']);
  expect(core.purged).toEqual([]);
});

test('what the history can no longer reach is purged: a delete that falls off the stack, an undone copy cut off by a new step', async () => {
  const { core, editor, history, live } = setup('a.obj', 'b.obj');
  const copy = (await history.run(() => new CopyCommand(editor, 1)))!;
  expect(live()).toEqual(['a.obj', 'b.obj', 'a.obj (copy)']);
  await history.undo();
  await history.redo();
  expect(core.purged).toEqual([]);
  await history.undo();
  await history.run(() => change(editor, 'move', 2, { placement: { ...AT, position: [1, 0, 0] } }));
  expect(core.purged).toEqual([copy.copy]);
  expect(history.canRedo).toBe(false);

  await history.run(() => new DeleteCommand(editor, 2));
  for (let k = 0; k < 100; k++) await history.run(() => change(editor, 'move', 1, { placement: { ...AT, position: [k + 1, 0, 0] } }));
  await expect.poll(() => core.purged).toEqual([copy.copy, 2]);
});

test('steps run in order, each built from the scene the one before left: two quick toggles hide, then show', async () => {
  const { scene, editor, history } = setup('a.obj');
  const first = history.run(() => toggleVisible(editor, 1));
  const second = history.run(() => toggleVisible(editor, 1));
  expect((await first)?.label).toBe('hide a.obj');
  expect((await second)?.label).toBe('show a.obj');
  expect(scene.get(1)?.visible).toBe(true);
  // A step that changes nothing is not a step.
  expect(await history.run(() => change(editor, 'move', 1, { placement: AT }))).toBeNull();
  await history.undo();
  await history.undo();
  expect(history.canUndo).toBe(false);
});

test('a failing step is not recorded; a failing undo stays undoable', async () => {
  const { core, editor, history } = setup('a.obj');
  const failing: Command = { label: 'boom', do: () => Promise.reject(new Error('boom')), undo: () => Promise.resolve() };
  await expect(history.run(() => failing)).rejects.toThrow('boom');
  expect(history.canUndo).toBe(false);
  await history.run(() => new DeleteCommand(editor, 1));
  core.entries.delete(1);
  await expect(history.undo()).rejects.toThrow();
  expect(history.nextUndo).toBe('delete a.obj');
});

test('a level shows alone of its lineage and undo gives the source back, shown and selected; an undone level cut off is purged', async () => {
  const { core, scene, editor, history } = setup('spot.obj', 'other.obj');
  const lineage = (id: number) => scene.models.filter((m) => m.original === scene.get(id)?.original).map((m) => m.id);
  const level = (source: number) => new LevelCommand(editor, 'simplify', source, {}, {}, lineage);
  const a = (await history.run(() => level(1)))!;
  const b = (await history.run(() => level(a.level!)))!;
  const shown = () => scene.models.filter((m) => m.visible).map((m) => m.id);
  expect(shown()).toEqual([2, b.level]);
  expect(scene.selected?.id).toBe(b.level);
  await history.undo();
  expect(shown()).toEqual([2, a.level]);
  expect(scene.selected?.id).toBe(a.level);
  await history.undo();
  expect(shown()).toEqual([1, 2]);
  expect(scene.selected?.id).toBe(1);
  await history.redo();
  expect(shown()).toEqual([2, a.level]);
  await history.run(() => change(editor, 'rename', 2, { name: 'renamed' }));
  expect(core.purged).toEqual([b.level]);
});

test('the mirror keeps id order, says only what changed, and drops a deleted entry', () => {
  const scene = new SceneState();
  const events: SceneEvent[] = [];
  scene.subscribe((e) => events.push(e));
  const core = new FakeCore();
  const [a, b] = [core.add('a'), core.add('b')];
  scene.apply(b);
  scene.apply(a);
  expect(scene.models.map((m) => m.id)).toEqual([a.id, b.id]);
  events.length = 0;
  scene.apply({ ...a, visible: false, name: 'a2' });
  scene.apply({ ...a, visible: false, name: 'a2' });
  expect(events).toEqual([{ kind: 'changed', id: a.id, patch: { name: 'a2', visible: false } }]);
  scene.apply({ ...b, deleted: true });
  expect(scene.models.map((m) => m.id)).toEqual([a.id]);
  expect(scene.selected?.id).toBe(a.id);
});

test('a quarter turn about x goes on top of the current rotation, and the opposite turn takes it back', () => {
  const p: Placement = { position: [1, 2, 3], rotation: [0.3, -0.7, 1.1], scale: 2 };
  const back = quarterTurnX(quarterTurnX(p, -1), 1);
  for (let k = 0; k < 3; k++) expect(back.rotation[k]).toBeCloseTo(p.rotation[k]!, 12);
  expect(back.position).toEqual(p.position);
  // From no rotation, Z-up is −90° about x exactly.
  const z = quarterTurnX(AT, -1);
  expect(z.rotation[0]).toBeCloseTo(-Math.PI / 2, 12);
  expect(Math.abs(z.rotation[1]) + Math.abs(z.rotation[2])).toBeLessThan(1e-12);
});
