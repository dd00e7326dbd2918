// The Check panel's defects on screen: each group's triangles in its own colour (one
// `Highlights` per group, so groups never share a mesh), the focused defect in white with the
// others of its group left out so the two never fight in the depth test, and a box drawn
// through the surface around the focused defect. Defect boxes come in the model's own frame;
// the world box follows the model's object before every frame, so it stays on a model that moves.

import * as THREE from 'three';
import { Highlights } from './highlight';
import type { Viewer } from './viewer';

export const FOCUS_COLOR = 0xffffff;

export interface LocalBox {
  min: [number, number, number];
  max: [number, number, number];
}

export class DefectsView {
  private readonly groups = new Map<string, Highlights>();
  private readonly focused: Highlights;
  private readonly box = new THREE.Box3Helper(new THREE.Box3(), new THREE.Color(FOCUS_COLOR));
  private focus: { id: number; local: THREE.Box3 } | null = null;

  constructor(private readonly viewer: Viewer) {
    this.focused = new Highlights(viewer);
    const m = this.box.material as THREE.LineBasicMaterial;
    m.depthTest = false;
    m.transparent = true;
    this.box.renderOrder = 3;
    this.box.visible = false;
    viewer.addOverlay(this.box);
    viewer.onBeforeRender(() => this.follow());
  }

  /** Draws group `kind` of model `id`: `triangles` (file-order ids) in `color`. */
  setGroup(id: number, kind: string, triangles: ArrayLike<number>, color: number): void {
    let g = this.groups.get(kind);
    if (!g) this.groups.set(kind, (g = new Highlights(this.viewer)));
    g.clearAll();
    g.set(id, triangles, color);
  }

  /** Triangles drawn for group `kind` (tests and the panel's note). */
  drawn(id: number, kind: string): number {
    return this.groups.get(kind)?.count(id) ?? 0;
  }

  /** Marks one defect: its triangles in white, a box around it. */
  setFocus(id: number, triangles: ArrayLike<number>, local: LocalBox): void {
    this.focused.clearAll();
    this.focused.set(id, triangles, FOCUS_COLOR);
    this.focus = { id, local: new THREE.Box3(new THREE.Vector3(...local.min), new THREE.Vector3(...local.max)) };
    this.follow();
    this.viewer.requestRender();
  }

  /** The focused defect's box in world coordinates. */
  worldBox(): THREE.Box3 | null {
    return this.focus && this.box.visible ? this.box.box.clone() : null;
  }

  /** Frames the camera on the focused defect; a defect can be one sliver, so the framed box is
   * at least a twentieth of the model's diagonal on every side. */
  frameFocus(): void {
    const b = this.worldBox();
    const object = this.focus ? this.viewer.object(this.focus.id) : undefined;
    if (!b || !object) return;
    const pad = new THREE.Box3().setFromObject(object).getSize(new THREE.Vector3()).length() / 20;
    const size = b.getSize(new THREE.Vector3());
    const grow = new THREE.Vector3(pad - size.x, pad - size.y, pad - size.z).max(new THREE.Vector3()).multiplyScalar(0.5);
    this.viewer.frameBox(b.expandByVector(grow));
  }

  clear(): void {
    for (const g of this.groups.values()) g.clearAll();
    this.clearFocus();
  }

  clearFocus(): void {
    this.focused.clearAll();
    this.focus = null;
    this.box.visible = false;
    this.viewer.requestRender();
  }

  private follow(): void {
    const object = this.focus ? this.viewer.object(this.focus.id) : undefined;
    if (!this.focus || !object || !object.visible) {
      this.box.visible = false;
      return;
    }
    object.updateMatrixWorld(true);
    this.box.box.copy(this.focus.local).applyMatrix4(object.matrixWorld);
    this.box.visible = true;
  }
}
