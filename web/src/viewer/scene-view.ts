// The scene mirror drawn: one three.js object per live model, kept in step with `SceneState`'s
// events (placement, visibility, colour, selection). A deleted model's object is parked, not
// disposed, so undo brings it back without asking the worker for its mesh again; it goes when
// the core frees the entry. A comparison (the simplify panel's "Show original") is a view-only
// override of what is drawn: it never writes to the scene.

import type * as THREE from 'three';
import type { MeshBuffers, MeshStats } from '../worker/protocol';
import type { SceneState } from '../state/scene';
import type { Placement } from '../state/placement';
import { applyPlacement, buildModelObject, cloneModelObject, setModelColor, shownColor } from './model-view';
import type { Viewer } from './viewer';

export class SceneView {
  private readonly parked = new Map<number, THREE.Object3D>();
  private readonly ready = new Map<number, THREE.Object3D>();
  private override: Map<number, boolean> | null = null;

  constructor(
    private readonly viewer: Viewer,
    private readonly scene: SceneState,
  ) {
    scene.subscribe((e) => {
      switch (e.kind) {
        case 'added': {
          const object = this.ready.get(e.model.id) ?? this.parked.get(e.model.id);
          this.ready.delete(e.model.id);
          this.parked.delete(e.model.id);
          if (!object) return;
          applyPlacement(object, e.model.placement);
          setModelColor(object, e.model.stats, shownColor(e.model.color, e.model.id));
          this.viewer.add(e.model.id, object);
          this.showVisibility(e.model.id);
          return;
        }
        case 'removed': {
          const object = this.viewer.detach(e.id);
          if (object) this.parked.set(e.id, object);
          this.viewer.frameAll();
          return;
        }
        case 'changed': {
          const m = this.scene.get(e.id);
          const object = this.viewer.object(e.id);
          if (!m || !object) return;
          if (e.patch.placement) applyPlacement(object, m.placement);
          if (e.patch.color !== undefined) setModelColor(object, m.stats, shownColor(m.color, m.id));
          if (e.patch.visible !== undefined) this.showVisibility(e.id);
          this.viewer.requestRender();
          return;
        }
        case 'selected':
          this.viewer.setSelected(e.id);
          return;
      }
    });
  }

  /** The object for a model about to be added from its buffers (a load, a simplified level). */
  prepare(id: number, buffers: MeshBuffers, stats: MeshStats, placement: Placement, color: number | null): void {
    this.ready.set(id, buildModelObject(buffers, stats, placement, shownColor(color, id), () => this.viewer.requestRender()));
  }

  /** The object for a copy of `source`: the GPU buffers are shared, the materials are not. */
  prepareCopy(id: number, source: number): boolean {
    const object = this.viewer.object(source) ?? this.parked.get(source);
    if (!object) return false;
    this.ready.set(id, cloneModelObject(object));
    return true;
  }

  /** The core freed the entry: nothing can bring it back. Shared geometry stays while another
   * object still draws it. */
  dispose(id: number): void {
    const object = this.parked.get(id) ?? this.ready.get(id);
    this.parked.delete(id);
    this.ready.delete(id);
    if (object) this.viewer.dispose(object, (g) => this.inUse(g));
  }

  /** Draws `visible` for the given models instead of their scene visibility, until `null`. */
  setOverride(override: Map<number, boolean> | null): void {
    const touched = new Set([...(this.override?.keys() ?? []), ...(override?.keys() ?? [])]);
    this.override = override;
    for (const id of touched) this.showVisibility(id);
  }

  /** Whether model `id` is drawn now (its visibility, or the override). */
  drawn(id: number): boolean {
    const m = this.scene.get(id);
    return !!m && (this.override?.get(id) ?? m.visible);
  }

  private showVisibility(id: number): void {
    if (this.viewer.object(id)) this.viewer.setVisible(id, this.drawn(id));
  }

  private inUse(geometry: THREE.BufferGeometry): boolean {
    const objects = [...this.parked.values(), ...this.ready.values(), ...this.viewer.objects()];
    let used = false;
    for (const o of objects) o.traverse((c) => (used ||= (c as THREE.Mesh).geometry === geometry));
    return used;
  }
}
