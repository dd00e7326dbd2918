// A section plane on screen: the cut models' surfaces clipped by three.js (a local clipping
// plane on each of their materials, highlights included, so the near side is gone), and per
// model the core's outline as one `LineSegments` and its cap as one mesh lying in the plane, so
// a closed model reads as solid. Outlines and caps arrive in scene coordinates (the core cut the
// model as placed): they hang in the scene, not under the model.
//
// Which side goes: the plane is `n · x = d`; what lies on its +n side is clipped, and the cap
// faces +n, towards whoever looks at the cut from the side that was taken away.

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
  }

  /** The plane `normal · x = offset` (normal of unit length), scene coordinates. */
  setPlane(normal: [number, number, number], offset: number): void {
    this.plane.normal.set(-normal[0], -normal[1], -normal[2]);
    this.plane.constant = offset;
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
