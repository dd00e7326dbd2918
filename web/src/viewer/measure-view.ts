// Measurements on screen: picked points as small balls, the segment between two points (or the
// two closest points of a clearance) as a line, a picked face drawn over its triangle. Marker
// balls are sized from the camera's distance when drawn, so they read at any model size. Also
// the one piece of geometry the Measure panel needs from what is drawn: a picked triangle's
// normal as placed (the core picks the triangle; its corners are the drawn geometry's).

import * as THREE from 'three';
import type { Viewer } from './viewer';

export type Vec3 = [number, number, number];

const POINT_COLOR = 0x40e0ff;
const LINE_COLOR = 0xffffff;
const FACE_COLOR = 0x40e0ff;

/** A model object's shaded mesh: it holds it first (model-view.ts), highlights after it. */
export function shadedMesh(object: THREE.Object3D | undefined): THREE.Mesh | null {
  return object?.children.find((c): c is THREE.Mesh => c instanceof THREE.Mesh && !c.userData.highlight) ?? null;
}

export class MeasureView {
  private readonly root = new THREE.Group();
  private readonly ball = new THREE.SphereGeometry(1, 16, 12);
  private points = 0;
  private lines = 0;

  constructor(private readonly viewer: Viewer) {
    this.root.name = 'measure-overlay';
    viewer.addOverlay(this.root);
  }

  /** Model `id`'s triangle `t` as placed: its corners and unit normal (scene coordinates). */
  triangle(id: number, t: number): { corners: [THREE.Vector3, THREE.Vector3, THREE.Vector3]; normal: Vec3 } | null {
    const mesh = shadedMesh(this.viewer.object(id));
    const index = mesh?.geometry.getIndex();
    if (!mesh || !index || 3 * t + 2 >= index.count) return null;
    mesh.updateMatrixWorld(true);
    const pos = mesh.geometry.getAttribute('position');
    const corners = [0, 1, 2].map((k) => new THREE.Vector3().fromBufferAttribute(pos, index.getX(3 * t + k)).applyMatrix4(mesh.matrixWorld)) as [THREE.Vector3, THREE.Vector3, THREE.Vector3];
    const n = new THREE.Vector3().subVectors(corners[1], corners[0]).cross(new THREE.Vector3().subVectors(corners[2], corners[0]));
    if (n.lengthSq() === 0) return null;
    return { corners, normal: n.normalize().toArray() as Vec3 };
  }

  clear(): void {
    for (const o of [...this.root.children]) {
      this.root.remove(o);
      if (o instanceof THREE.Mesh || o instanceof THREE.Line) {
        if (o.geometry !== this.ball) o.geometry.dispose();
        (o.material as THREE.Material).dispose();
      }
    }
    this.points = 0;
    this.lines = 0;
    this.viewer.requestRender();
  }

  point(p: Vec3): void {
    const r = this.viewer.threeCamera.position.distanceTo(new THREE.Vector3(...p)) / 150;
    const m = new THREE.Mesh(this.ball, new THREE.MeshBasicMaterial({ color: POINT_COLOR, depthTest: false }));
    m.position.set(...p);
    m.scale.setScalar(r);
    m.renderOrder = 4;
    this.root.add(m);
    this.points++;
    this.viewer.requestRender();
  }

  line(a: Vec3, b: Vec3): void {
    const g = new THREE.BufferGeometry().setFromPoints([new THREE.Vector3(...a), new THREE.Vector3(...b)]);
    const l = new THREE.Line(g, new THREE.LineBasicMaterial({ color: LINE_COLOR, depthTest: false }));
    l.renderOrder = 4;
    this.root.add(l);
    this.lines++;
    this.viewer.requestRender();
  }

  /** A picked face, drawn over the model (its corners as placed now). */
  face(corners: [THREE.Vector3, THREE.Vector3, THREE.Vector3]): void {
    const g = new THREE.BufferGeometry().setFromPoints(corners);
    const m = new THREE.Mesh(g, new THREE.MeshBasicMaterial({ color: FACE_COLOR, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: -2, polygonOffsetUnits: -4 }));
    m.renderOrder = 3;
    this.root.add(m);
    this.viewer.requestRender();
  }

  /** What is drawn (tests). */
  counts(): { points: number; lines: number } {
    return { points: this.points, lines: this.lines };
  }
}
