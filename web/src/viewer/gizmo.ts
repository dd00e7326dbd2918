// The move / rotate / scale gizmo on the selected model: three.js TransformControls, with the
// three.js editor's keys (W translate, E rotate, R scale). While a handle is dragged the orbit is
// off, every change moves the model live (`app.setTransformNow`: the core gets the matrix and the
// scene says "changed", so the collide panel asks again), and the end of the drag is one undo
// step. Scale stays uniform: a single-axis scale handle scales all three axes. A click that ends
// on a handle does not re-select (`viewer.gizmoClaim`).

import * as THREE from 'three';
import { TransformControls } from 'three/examples/jsm/controls/TransformControls.js';
import type { App } from '../app';
import { addShortcut } from '../panels/keys';
import type { Transform } from '../state/scene';

export type GizmoMode = 'translate' | 'rotate' | 'scale';

export class Gizmo {
  readonly controls: TransformControls;
  private attachedId: number | null = null;
  private before: Transform | null = null;
  private lastScale = 1;
  /** Set when a pointer goes down on a handle; the click that follows selects nothing. */
  private claimed = false;
  /** Live moves sent during the current drag (tests: the drag really streamed). */
  moves = 0;

  constructor(private readonly app: App) {
    const viewer = app.viewer;
    const canvas = viewer.renderer.domElement;
    this.controls = new TransformControls(viewer.threeCamera, canvas);
    this.controls.setSpace('world');
    viewer.addOverlay(this.controls.getHelper());
    // Before TransformControls sees the pointer (capture, on the same element): a new press
    // starts unclaimed; `mouseDown` (a handle was hit) claims it.
    canvas.addEventListener('pointerdown', () => (this.claimed = false), { capture: true });
    this.controls.addEventListener('mouseDown', () => (this.claimed = true));
    viewer.gizmoClaim = () => {
      const c = this.claimed;
      this.claimed = false;
      return c;
    };
    this.controls.addEventListener('change', () => viewer.requestRender());
    this.controls.addEventListener('dragging-changed', (e) => {
      const dragging = Boolean((e as unknown as { value: boolean }).value);
      viewer.orbit.enabled = !dragging;
      if (dragging) this.dragStart();
      else void this.dragEnd();
    });
    this.controls.addEventListener('objectChange', () => this.objectChanged());

    app.scene.subscribe((e) => {
      if (e.kind === 'selected' || e.kind === 'removed' || e.kind === 'added') this.follow();
      if (e.kind === 'changed' && e.id === this.attachedId) {
        const m = app.scene.get(e.id);
        if (m && !m.visible) this.follow();
      }
    });
    const key = (k: string, mode: GizmoMode) =>
      addShortcut({ keys: k.toUpperCase(), key: k, label: `gizmo: ${mode === 'translate' ? 'move' : mode}`, run: () => this.setMode(mode) });
    key('w', 'translate');
    key('e', 'rotate');
    key('r', 'scale');
    this.follow();
  }

  get mode(): GizmoMode {
    return this.controls.getMode() as GizmoMode;
  }

  setMode(mode: GizmoMode): void {
    this.controls.setMode(mode);
    this.app.viewer.requestRender();
  }

  get dragging(): boolean {
    return this.controls.dragging;
  }

  /** Attaches to the selected model when it is visible, else hides. */
  follow(): void {
    if (this.controls.dragging) return;
    const m = this.app.scene.selected;
    const object = m && m.visible ? this.app.viewer.object(m.id) : undefined;
    if (m && object) {
      if (this.attachedId !== m.id || this.controls.object !== object) this.controls.attach(object);
      this.attachedId = m.id;
    } else {
      this.controls.detach();
      this.attachedId = null;
    }
    this.app.viewer.requestRender();
  }

  private dragStart(): void {
    const m = this.attachedId === null ? undefined : this.app.scene.get(this.attachedId);
    this.before = m ? { ...m.transform, position: [...m.transform.position], rotation: [...m.transform.rotation] } : null;
    this.lastScale = m?.transform.scale ?? 1;
    this.moves = 0;
  }

  private current(): Transform | null {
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
    void this.app.setTransformNow(this.attachedId, t).catch((err: unknown) => this.app.fail('move', err));
  }

  private async dragEnd(): Promise<void> {
    const id = this.attachedId;
    const before = this.before;
    this.before = null;
    const t = this.current();
    if (id === null || !before || !t) return;
    const same = t.scale === before.scale && t.position.every((v, k) => v === before.position[k]) && t.rotation.every((v, k) => Math.abs(v - (before.rotation[k] ?? 0)) < 1e-12);
    if (same) return;
    await this.app.setTransform(id, t, 'move', before);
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
    const camera = this.app.viewer.threeCamera;
    const canvas = this.app.viewer.renderer.domElement.getBoundingClientRect();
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
