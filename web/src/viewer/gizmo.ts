// The move / rotate / scale gizmo on one model: three.js TransformControls in the three.js
// editor's modes (translate, rotate, scale). The app says which object it sits on and hears
// about drags through two callbacks: `preview` for every change while a handle is dragged (the
// model moves live), `commit` once at the end with where it started and where it stopped (one
// undo step). Scale stays uniform: a single-axis scale handle scales all three axes. A click
// that ends on a handle does not re-select (`consumeClick`).

import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import type { Placement } from '../state/placement';
import type { Viewer } from './viewer';

export type GizmoMode = 'translate' | 'rotate' | 'scale';

export interface GizmoCallbacks {
  /** Where model `id` stands now (the undo step goes back exactly there). */
  placement(id: number): Placement | undefined;
  preview(id: number, placement: Placement): void;
  commit(id: number, before: Placement, after: Placement): void;
}

export class Gizmo {
  readonly controls: TransformControls;
  private attachedId: number | null = null;
  private before: Placement | null = null;
  private lastScale = 1;
  /** Set when a pointer goes down on a handle; the click that follows selects nothing. */
  private claimed = false;
  /** Live moves sent during the current drag (tests: the drag really streamed). */
  moves = 0;

  constructor(
    private readonly viewer: Viewer,
    private readonly callbacks: GizmoCallbacks,
  ) {
    const canvas = viewer.renderer.domElement;
    this.controls = new TransformControls(viewer.threeCamera, canvas);
    this.controls.setSpace('world');
    viewer.addOverlay(this.controls.getHelper());
    // Before TransformControls sees the pointer (capture, on the same element): a new press
    // starts unclaimed; `mouseDown` (a handle was hit) claims it.
    canvas.addEventListener('pointerdown', () => (this.claimed = false), { capture: true });
    this.controls.addEventListener('mouseDown', () => (this.claimed = true));
    this.controls.addEventListener('change', () => viewer.requestRender());
    this.controls.addEventListener('dragging-changed', (e) => {
      const dragging = Boolean((e as unknown as { value: boolean }).value);
      viewer.orbit.enabled = !dragging;
      if (dragging) this.dragStart();
      else this.dragEnd();
    });
    this.controls.addEventListener('objectChange', () => this.objectChanged());
  }

  /** Whether the click now ending began on a handle (then it selects nothing). */
  consumeClick(): boolean {
    const c = this.claimed;
    this.claimed = false;
    return c;
  }

  /** Puts the gizmo on model `id`'s object, or takes it off (null). A drag in progress keeps
   * its object. */
  attach(id: number | null, object: THREE.Object3D | undefined): void {
    if (this.controls.dragging) return;
    if (id !== null && object) {
      if (this.attachedId !== id || this.controls.object !== object) this.controls.attach(object);
      this.attachedId = id;
    } else {
      this.controls.detach();
      this.attachedId = null;
    }
    this.viewer.requestRender();
  }

  get mode(): GizmoMode {
    return this.controls.getMode() as GizmoMode;
  }

  setMode(mode: GizmoMode): void {
    this.controls.setMode(mode);
    this.viewer.requestRender();
  }

  get dragging(): boolean {
    return this.controls.dragging;
  }

  private dragStart(): void {
    this.before = (this.attachedId === null ? undefined : this.callbacks.placement(this.attachedId)) ?? null;
    this.lastScale = this.before?.scale ?? 1;
    this.moves = 0;
  }

  /** The attached object's placement, read back from three.js. */
  private current(): Placement | null {
    const object = this.controls.object;
    if (!object) return null;
    const e = new THREE.Euler().setFromQuaternion(object.quaternion, 'ZYX');
    return { position: [object.position.x, object.position.y, object.position.z], rotation: [e.x, e.y, e.z], scale: object.scale.x };
  }

  private objectChanged(): void {
    const object = this.controls.object;
    if (!object || this.attachedId === null) return;
    if (this.mode === 'scale') {
      // Uniform: the axis the user pulled (the one farthest from the last scale) sets all three.
      const s = object.scale;
      const pick = [s.x, s.y, s.z].reduce((best, v) => (Math.abs(v - this.lastScale) > Math.abs(best - this.lastScale) ? v : best), s.x);
      const uniform = Math.max(Math.abs(pick), 1e-9);
      s.setScalar(uniform);
      this.lastScale = uniform;
    }
    const t = this.current();
    if (!t) return;
    this.moves++;
    this.callbacks.preview(this.attachedId, t);
  }

  private dragEnd(): void {
    const id = this.attachedId;
    const before = this.before;
    this.before = null;
    const t = this.current();
    if (id === null || !before || !t) return;
    const same = t.scale === before.scale && t.position.every((v, k) => v === before.position[k]) && t.rotation.every((v, k) => Math.abs(v - (before.rotation[k] ?? 0)) < 1e-12);
    if (same) return;
    this.callbacks.commit(id, before, t);
  }

  /** Test hook: where the given handle of the current mode lands on the canvas (CSS px from its
   * top left), or null when there is no gizmo. */
  handlePoint(axis: 'X' | 'Y' | 'Z' | 'XYZ'): { x: number; y: number } | null {
    const object = this.controls.object;
    if (!object) return null;
    const helper = this.controls.getHelper();
    helper.updateMatrixWorld(true);
    const gizmo = (helper as unknown as { picker?: Record<string, THREE.Object3D> }).picker ?? (this.controls as unknown as { _gizmo?: { picker?: Record<string, THREE.Object3D> } })._gizmo?.picker;
    const group = gizmo?.[this.mode];
    const camera = this.viewer.threeCamera;
    const canvas = this.viewer.renderer.domElement.getBoundingClientRect();
    const toScreen = (p: THREE.Vector3) => {
      const c = p.clone().project(camera);
      return { x: ((c.x + 1) / 2) * canvas.width, y: ((1 - c.y) / 2) * canvas.height };
    };
    const handle = group?.children.find((c) => c.name === axis);
    if (handle) {
      const box = new THREE.Box3().setFromObject(handle);
      if (!box.isEmpty()) return toScreen(box.getCenter(new THREE.Vector3()));
    }
    return null;
  }
}
