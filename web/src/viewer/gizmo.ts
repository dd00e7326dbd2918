// The move / rotate / scale gizmo on one model: three.js TransformControls in the three.js
// editor's modes (translate, rotate, scale), held on a pivot object rather than on the model.
// The pivot stands at the model's box centre (or, as an option, its file origin); the model's
// placement is composed from the pivot's (pivot.ts), so a scan far from its origin turns in
// place and never jumps when the pivot changes. The app says which model it sits on and hears
// about drags through two callbacks: `preview` for every change while a handle is dragged (the
// model moves live), `commit` once at the end with where it started and where it stopped (one
// undo step).
//
// Scale stays uniform by design, so scale mode shows only the centre handle, and its factor
// comes from the pointer's travel in pixels (2× per SCALE_DOUBLING px, right or up grows),
// not from TransformControls' ratio of distances to the pivot, which explodes near the centre.
// Holding Shift while dragging snaps: 15°, the grid's step, ×0.1 of the starting scale.
// A click that ends on a handle does not re-select (`consumeClick`).

import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import type { Placement } from '../state/placement';
import type { Vec3Tuple } from '../worker/protocol';
import { pivotPoint, placementAt, worldOf, type PivotMode } from './pivot';
import type { Viewer } from './viewer';

export type GizmoMode = 'translate' | 'rotate' | 'scale';

/** Pointer travel that doubles (or halves) the scale. */
const SCALE_DOUBLING = 160;
const SNAP_ANGLE = THREE.MathUtils.degToRad(15);
const SNAP_SCALE = 0.1;

export interface GizmoCallbacks {
  /** Where model `id` stands now (the undo step goes back exactly there). */
  placement(id: number): Placement | undefined;
  /** Model `id`'s box in its file's coordinates (the default pivot is its centre). */
  bbox(id: number): { min: number[]; max: number[] } | undefined;
  preview(id: number, placement: Placement): void;
  commit(id: number, before: Placement, after: Placement): void;
}

/** The parts of TransformControls' gizmo we adjust (not in its typings). */
interface GizmoParts {
  gizmo: Record<GizmoMode, THREE.Object3D>;
  picker: Record<GizmoMode, THREE.Object3D>;
  helper: Record<GizmoMode, THREE.Object3D>;
}

export class Gizmo {
  readonly controls: TransformControls;
  /** What TransformControls moves; the model follows it. */
  private readonly pivot = new THREE.Object3D();
  private pivotMode: PivotMode = 'centre';
  /** The pivot in the attached model's file coordinates. */
  private local: Vec3Tuple = [0, 0, 0];
  private attachedId: number | null = null;
  private model: THREE.Object3D | undefined;
  private before: Placement | null = null;
  private startPointer: [number, number] = [0, 0];
  private pointer: [number, number] = [0, 0];
  private snapping = false;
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
    this.pivot.name = 'gizmo-pivot';
    viewer.addOverlay(this.pivot);
    viewer.addChrome(this.controls.getHelper());
    this.uniformScaleOnly();
    // Before TransformControls sees the pointer (capture, on the same element): a new press
    // starts unclaimed; `mouseDown` (a handle was hit) claims it.
    canvas.addEventListener(
      'pointerdown',
      (e) => {
        this.claimed = false;
        this.pointer = [e.clientX, e.clientY];
        this.setSnapping(e.shiftKey);
      },
      { capture: true },
    );
    canvas.addEventListener(
      'pointermove',
      (e) => {
        this.pointer = [e.clientX, e.clientY];
        this.setSnapping(e.shiftKey);
      },
      { capture: true },
    );
    this.controls.addEventListener('mouseDown', () => (this.claimed = true));
    this.controls.addEventListener('change', () => viewer.requestRender());
    this.controls.addEventListener('dragging-changed', (e) => {
      const dragging = Boolean((e as unknown as { value: boolean }).value);
      viewer.orbit.enabled = !dragging;
      if (dragging) this.dragStart();
      else this.dragEnd();
    });
    this.controls.addEventListener('objectChange', () => this.objectChanged());
    // Anything that moved the model (undo, a typed value, a level replacing it) moves the pivot.
    viewer.onBeforeRender(() => {
      if (!this.controls.dragging) this.syncPivot();
    });
  }

  /** Only the centre (uniform) handle in scale mode: the others would scale one axis. */
  private uniformScaleOnly(): void {
    const parts = (this.controls as unknown as { _gizmo?: GizmoParts })._gizmo;
    if (!parts) return;
    for (const group of [parts.gizmo.scale, parts.picker.scale, parts.helper.scale]) {
      for (const child of [...group.children]) if (child.name !== 'XYZ') group.remove(child);
    }
  }

  /** Snaps apply while Shift is held (checked at every pointer event of a drag). */
  private setSnapping(on: boolean): void {
    if (on === this.snapping) return;
    this.snapping = on;
    this.controls.setRotationSnap(on ? SNAP_ANGLE : null);
    this.controls.setTranslationSnap(on ? this.viewer.gridStep() : null);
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
      this.attachedId = id;
      this.model = object;
      this.syncPivot();
      if (this.controls.object !== this.pivot) this.controls.attach(this.pivot);
    } else {
      this.controls.detach();
      this.attachedId = null;
      this.model = undefined;
    }
    this.viewer.requestRender();
  }

  /** The model object the gizmo moves (TransformControls holds the pivot, not this). */
  get target(): THREE.Object3D | undefined {
    return this.controls.object ? this.model : undefined;
  }

  get pivotChoice(): PivotMode {
    return this.pivotMode;
  }

  /** Box centre (default) or file origin; the model stays where it is. */
  setPivot(mode: PivotMode): void {
    this.pivotMode = mode;
    this.syncPivot();
    this.viewer.requestRender();
  }

  /** The attached model's pivot in its file coordinates (the placement panel turns about it). */
  pivotLocal(id: number): Vec3Tuple {
    const bbox = this.callbacks.bbox(id);
    return bbox ? pivotPoint(this.pivotMode, bbox) : [0, 0, 0];
  }

  /** Test hook: the pivot's world position, or null without a gizmo. */
  pivotWorld(): Vec3Tuple | null {
    return this.controls.object ? (this.pivot.position.toArray() as Vec3Tuple) : null;
  }

  private syncPivot(): void {
    const id = this.attachedId;
    const p = id === null ? undefined : this.callbacks.placement(id);
    if (id === null || !p) return;
    this.local = this.pivotLocal(id);
    this.pivot.position.copy(worldOf(p, this.local));
    this.pivot.rotation.set(p.rotation[0], p.rotation[1], p.rotation[2], 'ZYX');
    this.pivot.scale.setScalar(p.scale);
    this.pivot.updateMatrixWorld(true);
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
    this.startPointer = [...this.pointer];
    this.moves = 0;
  }

  /** The placement the pivot now says, with scale from the pointer's travel in scale mode. */
  private current(): Placement | null {
    if (!this.controls.object || !this.before) return null;
    let scale = this.before.scale;
    if (this.mode === 'scale') {
      const travel = this.pointer[0] - this.startPointer[0] - (this.pointer[1] - this.startPointer[1]);
      let factor = 2 ** (travel / SCALE_DOUBLING);
      if (this.snapping) factor = Math.max(SNAP_SCALE, Math.round(factor / SNAP_SCALE) * SNAP_SCALE);
      scale = this.before.scale * factor;
      this.pivot.scale.setScalar(scale);
    }
    return placementAt(this.pivot.position, this.pivot.quaternion, scale, this.local);
  }

  private objectChanged(): void {
    if (this.attachedId === null || !this.model) return;
    const t = this.current();
    if (!t) return;
    // Drawn at once; the core's answer to `preview` will say the same.
    this.model.position.set(...t.position);
    this.model.rotation.set(t.rotation[0], t.rotation[1], t.rotation[2], 'ZYX');
    this.model.scale.setScalar(t.scale);
    this.model.updateMatrixWorld(true);
    this.moves++;
    this.callbacks.preview(this.attachedId, t);
  }

  private dragEnd(): void {
    const id = this.attachedId;
    const t = this.current();
    const before = this.before;
    this.before = null;
    if (id === null || !before || !t) return;
    const same = t.scale === before.scale && t.position.every((v, k) => Math.abs(v - (before.position[k] ?? 0)) < 1e-12) && t.rotation.every((v, k) => Math.abs(v - (before.rotation[k] ?? 0)) < 1e-12);
    if (same) return;
    this.callbacks.commit(id, before, t);
  }

  /** Test hook: where the given handle of the current mode lands on the canvas (CSS px from its
   * top left), or null when there is no gizmo. A ring (rotate mode) gives a point on it. */
  handlePoint(axis: 'X' | 'Y' | 'Z' | 'XYZ'): { x: number; y: number } | null {
    if (!this.controls.object) return null;
    const helper = this.controls.getHelper();
    helper.updateMatrixWorld(true);
    const parts = (this.controls as unknown as { _gizmo?: GizmoParts })._gizmo;
    const group = parts?.picker[this.mode];
    const camera = this.viewer.threeCamera;
    const canvas = this.viewer.renderer.domElement.getBoundingClientRect();
    const toScreen = (p: THREE.Vector3) => {
      const c = p.clone().project(camera);
      return { x: ((c.x + 1) / 2) * canvas.width, y: ((1 - c.y) / 2) * canvas.height };
    };
    const handle = group?.children.find((c) => c.name === axis);
    if (!handle) return null;
    if (this.mode === 'rotate' && handle instanceof THREE.Mesh) {
      // The ring's upper-right point on screen (away from where the other rings cross it), on
      // the tube's centre line: the picker torus has radius 0.5 and tube 0.1.
      const pos = (handle.geometry as THREE.BufferGeometry).getAttribute('position');
      const centre = new THREE.Vector3().setFromMatrixPosition(handle.matrixWorld);
      const mid = toScreen(centre);
      const score = (v: THREE.Vector3) => {
        const p = toScreen(v);
        return p.x - mid.x + (mid.y - p.y);
      };
      let best: THREE.Vector3 | null = null;
      for (let i = 0; i < pos.count; i++) {
        const v = new THREE.Vector3().fromBufferAttribute(pos, i).applyMatrix4(handle.matrixWorld);
        if (!best || score(v) > score(best)) best = v;
      }
      return best ? toScreen(best.sub(centre).multiplyScalar(0.5 / 0.6).add(centre)) : null;
    }
    const box = new THREE.Box3().setFromObject(handle);
    return box.isEmpty() ? null : toScreen(box.getCenter(new THREE.Vector3()));
  }
}
