// A section plane on screen: the cut models' surfaces clipped by three.js (a local clipping
// plane on each of their materials, highlights included, so the near side is gone), and per
// model the core's outline as one `LineSegments` and its cap as one mesh lying in the plane, so
// a closed model reads as solid. Outlines and caps arrive in scene coordinates (the core cut the
// model as placed): they hang in the scene, not under the model.
//
// Which side goes: the plane is `n · x = d`; what lies on its +n side is clipped, and the cap
// faces +n, towards whoever looks at the cut from the side that was taken away.
//
// The plane itself is shown as a translucent quad over what it cuts, with a handle (a ball on a
// short stem along n) at its middle: pressing the handle and dragging moves the plane along its
// normal, to where the pointer's ray passes closest to the line through the handle along n, and
// `onDrag` hears every new offset (the panel cuts there live and moves its slider and value).
// The press is the handle's alone: the orbit stays still and no click selects.

import * as THREE from 'three';
import type { SectionCut } from '../worker/protocol';
import type { Viewer } from './viewer';

export const OUTLINE_COLOR = 0xffd21f;
export const CAP_COLOR = 0xd9534f;

interface Drawn {
  lines: THREE.LineSegments;
  cap: THREE.Mesh;
}

export class SectionView {
  private readonly root = new THREE.Group();
  private readonly quad = new THREE.Mesh(
    new THREE.PlaneGeometry(1, 1),
    // Pushed back behind the cap (which lies in the same plane), so it tints only around the cut.
    new THREE.MeshBasicMaterial({ color: OUTLINE_COLOR, transparent: true, opacity: 0.12, side: THREE.DoubleSide, depthWrite: false, polygonOffset: true, polygonOffsetFactor: 2, polygonOffsetUnits: 4 }),
  );
  private readonly handle = new THREE.Group();
  private readonly ball = new THREE.Mesh(new THREE.SphereGeometry(1, 16, 12), new THREE.MeshBasicMaterial({ color: OUTLINE_COLOR }));
  /** Every new offset while the handle is dragged. */
  onDrag: ((offset: number) => void) | null = null;
  private drag: { s0: number; d0: number } | null = null;
  /** three.js keeps the side where `plane.distanceToPoint ≥ 0`: normal −n, constant d. */
  private readonly plane = new THREE.Plane(new THREE.Vector3(0, -1, 0), 0);
  private readonly planes = [this.plane];
  private cut = new Set<number>();
  private readonly drawn = new Map<number, Drawn>();
  private readonly clipped = new Set<THREE.Material>();

  constructor(private readonly viewer: Viewer) {
    viewer.renderer.localClippingEnabled = true;
    this.root.name = 'section-overlay';
    viewer.addOverlay(this.root);
    viewer.onBeforeRender(() => this.clipMaterials());
    const stem = new THREE.Line(new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(0, 0, -3), new THREE.Vector3(0, 0, 3)]), new THREE.LineBasicMaterial({ color: OUTLINE_COLOR }));
    this.handle.add(this.ball, stem);
    this.quad.name = 'section-quad';
    this.handle.name = 'section-handle';
    this.quad.renderOrder = 3;
    this.quad.visible = this.handle.visible = false;
    this.root.add(this.quad, this.handle);
    this.listen(viewer.renderer.domElement);
  }

  /** Shows the quad over the boxes of models `ids` as drawn, in the current plane (none: hides
   * it). */
  setExtent(ids: number[]): void {
    const box = new THREE.Box3();
    for (const id of ids) {
      const b = this.boxOf(id);
      if (b) box.union(b);
    }
    const on = !box.isEmpty();
    this.quad.visible = this.handle.visible = on;
    if (on) {
      const n = this.plane.normal.clone().negate();
      const centre = box.getCenter(new THREE.Vector3());
      const size = box.getSize(new THREE.Vector3()).length() * 1.1;
      // The box's middle dropped onto the plane.
      centre.addScaledVector(n, this.plane.constant - n.dot(centre));
      const turn = new THREE.Quaternion().setFromUnitVectors(new THREE.Vector3(0, 0, 1), n);
      this.quad.position.copy(centre);
      this.quad.quaternion.copy(turn);
      this.quad.scale.setScalar(size);
      this.handle.position.copy(centre);
      this.handle.quaternion.copy(turn);
      this.handle.scale.setScalar(size * 0.025);
    }
    this.viewer.requestRender();
  }

  /** The handle's middle on the canvas in CSS pixels from its top left (null: not shown). */
  handleScreen(): { x: number; y: number } | null {
    if (!this.handle.visible) return null;
    const c = this.handle.getWorldPosition(new THREE.Vector3()).project(this.viewer.threeCamera);
    const r = this.viewer.renderer.domElement.getBoundingClientRect();
    return { x: ((c.x + 1) / 2) * r.width, y: ((1 - c.y) / 2) * r.height };
  }

  private listen(canvas: HTMLCanvasElement): void {
    const ray = (e: PointerEvent) => {
      const r = canvas.getBoundingClientRect();
      const caster = new THREE.Raycaster();
      caster.setFromCamera(new THREE.Vector2(((e.clientX - r.left) / r.width) * 2 - 1, -((e.clientY - r.top) / r.height) * 2 + 1), this.viewer.threeCamera);
      return caster;
    };
    // Where along the handle's normal line the pointer's ray passes closest (null when the
    // ray runs along it).
    const along = (e: PointerEvent): number | null => {
      const { origin, direction } = ray(e).ray;
      const n = this.plane.normal.clone().negate();
      const w = this.handle.position.clone().sub(origin);
      const b = n.dot(direction);
      const den = 1 - b * b;
      if (den < 1e-9) return null;
      return (b * direction.dot(w) - n.dot(w)) / den;
    };
    canvas.addEventListener(
      'pointerdown',
      (e) => {
        if (e.button !== 0 || !this.handle.visible || ray(e).intersectObject(this.ball).length === 0) return;
        const s0 = along(e);
        if (s0 === null) return;
        this.drag = { s0, d0: this.plane.constant };
        this.viewer.orbit.enabled = false;
        canvas.setPointerCapture(e.pointerId);
        e.stopImmediatePropagation();
      },
      { capture: true },
    );
    canvas.addEventListener(
      'pointermove',
      (e) => {
        if (!this.drag) return;
        const s = along(e);
        if (s !== null) this.onDrag?.(this.drag.d0 + s - this.drag.s0);
        e.stopImmediatePropagation();
      },
      { capture: true },
    );
    const end = (e: PointerEvent) => {
      if (!this.drag) return;
      this.drag = null;
      this.viewer.orbit.enabled = true;
      if (canvas.hasPointerCapture(e.pointerId)) canvas.releasePointerCapture(e.pointerId);
      e.stopImmediatePropagation();
    };
    canvas.addEventListener('pointerup', end, { capture: true });
    canvas.addEventListener('pointercancel', end, { capture: true });
  }

  /** The plane `normal · x = offset` (normal of unit length), scene coordinates. */
  setPlane(normal: [number, number, number], offset: number): void {
    this.plane.normal.set(-normal[0], -normal[1], -normal[2]);
    this.plane.constant = offset;
    // The quad and handle follow the plane along its normal (their extent is set apart).
    if (this.quad.visible) {
      const n = this.plane.normal.clone().negate();
      for (const o of [this.quad, this.handle]) o.position.addScaledVector(n, offset - n.dot(o.position));
    }
    this.viewer.requestRender();
  }

  /** The models clipped by the plane; the outline and cap of any other are dropped. */
  setCut(ids: Iterable<number>): void {
    this.cut = new Set(ids);
    for (const id of [...this.drawn.keys()]) if (!this.cut.has(id)) this.drop(id);
    this.clipMaterials();
    this.viewer.requestRender();
  }

  /** Draws one model's section (replacing its last one). */
  show(s: SectionCut): void {
    if (!this.cut.has(s.id)) return;
    this.drop(s.id);
    const lineGeometry = new THREE.BufferGeometry();
    lineGeometry.setAttribute('position', new THREE.BufferAttribute(s.lines, 3));
    const lines = new THREE.LineSegments(lineGeometry, new THREE.LineBasicMaterial({ color: OUTLINE_COLOR }));
    lines.renderOrder = 2;
    const capGeometry = new THREE.BufferGeometry();
    capGeometry.setAttribute('position', new THREE.BufferAttribute(s.capPositions, 3));
    capGeometry.setIndex(new THREE.BufferAttribute(s.capIndices, 1));
    capGeometry.computeVertexNormals();
    const cap = new THREE.Mesh(
      capGeometry,
      // Pushed back a little so the outline on its rim wins the depth test.
      new THREE.MeshBasicMaterial({ color: CAP_COLOR, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: 1, polygonOffsetUnits: 1 }),
    );
    this.root.add(lines, cap);
    this.drawn.set(s.id, { lines, cap });
    this.viewer.requestRender();
  }

  /** Outline segments and cap triangles drawn for model `id` (tests, the panel). */
  counts(id: number): { segments: number; capTriangles: number } {
    const d = this.drawn.get(id);
    if (!d) return { segments: 0, capTriangles: 0 };
    return { segments: d.lines.geometry.getAttribute('position').count / 2, capTriangles: (d.cap.geometry.getIndex()?.count ?? 0) / 3 };
  }

  /** Whether model `id`'s surfaces are drawn clipped now. */
  isClipped(id: number): boolean {
    let all = true;
    let any = false;
    this.viewer.object(id)?.traverse((o) => {
      if (!(o instanceof THREE.Mesh)) return;
      for (const m of [o.material].flat()) {
        any = true;
        all &&= m.clippingPlanes === this.planes;
      }
    });
    return any && all;
  }

  /** Model `id`'s box as drawn (scene coordinates), or null when it is not drawn. */
  boxOf(id: number): THREE.Box3 | null {
    const object = this.viewer.object(id);
    return object ? new THREE.Box3().setFromObject(object) : null;
  }

  /** Where the camera looks (unit vector, scene coordinates). */
  viewDirection(): [number, number, number] {
    return this.viewer.threeCamera.getWorldDirection(new THREE.Vector3()).toArray() as [number, number, number];
  }

  clear(): void {
    this.setCut([]);
    this.setExtent([]);
  }

  private drop(id: number): void {
    const d = this.drawn.get(id);
    if (!d) return;
    this.root.remove(d.lines, d.cap);
    for (const o of [d.lines, d.cap]) {
      o.geometry.dispose();
      (o.material as THREE.Material).dispose();
    }
    this.drawn.delete(id);
  }

  /** Every material under a cut model gets the plane (a highlight added since included); the
   * materials of models no longer cut lose it. */
  private clipMaterials(): void {
    const now = new Set<THREE.Material>();
    for (const id of this.cut) {
      const object = this.viewer.object(id);
      object?.traverse((o) => {
        if (o instanceof THREE.Mesh) for (const m of [o.material].flat()) now.add(m);
      });
    }
    for (const m of this.clipped) if (!now.has(m)) m.clippingPlanes = null;
    for (const m of now) if (m.clippingPlanes !== this.planes) m.clippingPlanes = this.planes;
    this.clipped.clear();
    for (const m of now) this.clipped.add(m);
  }
}
