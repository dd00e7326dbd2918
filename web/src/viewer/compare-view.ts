// An A/B comparison on screen: model A drawn over by a copy of its mesh coloured per vertex by
// its distance to B's surface (blue at 0 through green and yellow to red at the largest), and
// optionally B as a faint wireframe ghost where it stands, or a split view (A left, B right,
// through one camera, so both halves orbit together). The coloured copy is built from the
// core's own positions and triangles (not from A's draw buffers, which may split vertices for
// textures), and hangs under A's object so it follows every move; the ghost copies B's matrix.

import * as THREE from 'three';
import type { MeshBuffers } from '../worker/protocol';
import { shadedMesh } from './measure-view';
import type { Viewer } from './viewer';

/** The ramp: 0 → blue, 1 → red, through cyan, green and yellow. */
export function rampColor(f: number): THREE.Color {
  const x = Math.max(0, Math.min(1, f));
  return new THREE.Color().setHSL((2 / 3) * (1 - x), 0.9, 0.5);
}

/** CSS stops for a legend drawn with the same ramp. */
export function rampGradient(): string {
  const stops = [0, 0.25, 0.5, 0.75, 1].map((f) => `#${rampColor(f).getHexString()} ${f * 100}%`);
  return `linear-gradient(to right, ${stops.join(', ')})`;
}

export class CompareView {
  private overlay: { id: number; mesh: THREE.Mesh; parent: THREE.Object3D; vertices: number } | null = null;
  private ghost: { id: number; object: THREE.Mesh } | null = null;
  private split: { a: number; b: number } | null = null;
  private frames = 0;

  constructor(private readonly viewer: Viewer) {
    viewer.onBeforeRender(() => this.followGhost());
  }

  /** Colours model `id` by `distances` (one per core vertex) over `0…max`. */
  show(id: number, buffers: MeshBuffers, distances: Float32Array, max: number): boolean {
    this.clearOverlay();
    const object = this.viewer.object(id);
    // Drawn vertices are split where UVs or normals differ: each one takes its core vertex's
    // distance through `vertexMap` (identity when the buffers are not split).
    const map = buffers.vertexMap;
    const drawn = buffers.positions.length / 3;
    if (!object || (map ? map.length !== drawn : distances.length !== drawn)) return false;
    const colors = new Float32Array(buffers.positions.length);
    for (let i = 0; i < drawn; i++) {
      const d = distances[map ? map[i]! : i];
      if (d === undefined) return false;
      const c = rampColor(max > 0 ? d / max : 0);
      colors.set([c.r, c.g, c.b], 3 * i);
    }
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(buffers.positions, 3));
    g.setAttribute('normal', new THREE.BufferAttribute(buffers.normals, 3));
    g.setAttribute('color', new THREE.BufferAttribute(colors, 3));
    g.setIndex(new THREE.BufferAttribute(buffers.indices, 1));
    const mesh = new THREE.Mesh(
      g,
      new THREE.MeshBasicMaterial({ vertexColors: true, side: THREE.DoubleSide, polygonOffset: true, polygonOffsetFactor: -1, polygonOffsetUnits: -2 }),
    );
    mesh.userData.highlight = true;
    mesh.renderOrder = 1;
    const base = shadedMesh(object) ?? object;
    const parent = base.parent ?? object;
    mesh.position.copy(base.position);
    mesh.quaternion.copy(base.quaternion);
    mesh.scale.copy(base.scale);
    parent.add(mesh);
    this.overlay = { id, mesh, parent, vertices: map ? new Set(map).size : drawn };
    this.viewer.requestRender();
    return true;
  }

  /** B as a faint wireframe where it stands (null: none). */
  setGhost(id: number | null): void {
    if (this.ghost) {
      this.viewer.removeOverlay(this.ghost.object);
      (this.ghost.object.material as THREE.Material).dispose();
      this.ghost = null;
    }
    const source = id === null ? null : shadedMesh(this.viewer.object(id));
    if (id === null || !source) return;
    const object = new THREE.Mesh(source.geometry, new THREE.MeshBasicMaterial({ color: 0xffffff, wireframe: true, transparent: true, opacity: 0.18, depthWrite: false }));
    object.matrixAutoUpdate = false;
    object.visible = this.split === null;
    this.ghost = { id, object };
    this.followGhost();
    this.viewer.addOverlay(object);
  }

  /** A split view: A alone on the left half, B alone on the right, one camera for both (so
   * they orbit together); null: one view. The ghost is for the overlay, not drawn meanwhile. */
  setSplit(pair: { a: number; b: number } | null): void {
    this.split = pair;
    if (this.ghost) this.ghost.object.visible = pair === null;
    this.viewer.setFrameDrawer(pair ? (r, scene, camera) => this.drawSplit(r, scene, camera) : null);
    this.viewer.setSplitPicking(pair ? { left: pair.a, right: pair.b } : null);
  }

  /** The split pair (A left, B right), or null. */
  get splitPair(): { a: number; b: number } | null {
    return this.split;
  }

  /** Frames drawn split so far (tests). */
  get splitFrames(): number {
    return this.frames;
  }

  private drawSplit(r: THREE.WebGLRenderer, scene: THREE.Scene, camera: THREE.PerspectiveCamera): void {
    if (!this.split) return;
    const a = this.viewer.object(this.split.a);
    const b = this.viewer.object(this.split.b);
    const shown = [a?.visible ?? false, b?.visible ?? false];
    const size = r.getSize(new THREE.Vector2());
    const w = Math.floor(size.x / 2);
    const aspect = camera.aspect;
    camera.aspect = w / size.y;
    camera.updateProjectionMatrix();
    r.setScissorTest(true);
    for (const [k, on, off] of [[0, a, b], [1, b, a]] as const) {
      if (on) on.visible = true;
      if (off) off.visible = false;
      r.setViewport(k * w, 0, w, size.y);
      r.setScissor(k * w, 0, w, size.y);
      r.render(scene, camera);
    }
    r.setScissorTest(false);
    r.setViewport(0, 0, size.x, size.y);
    camera.aspect = aspect;
    camera.updateProjectionMatrix();
    if (a) a.visible = shown[0]!;
    if (b) b.visible = shown[1]!;
    this.frames++;
  }

  /** Vertices coloured now (tests). */
  /** Core vertices coloured on model `id` (a split vertex counts once). */
  colored(id: number): number {
    return this.overlay?.id === id ? this.overlay.vertices : 0;
  }

  clear(): void {
    this.clearOverlay();
    this.setGhost(null);
    this.setSplit(null);
  }

  private clearOverlay(): void {
    if (!this.overlay) return;
    this.overlay.parent.remove(this.overlay.mesh);
    this.overlay.mesh.geometry.dispose();
    (this.overlay.mesh.material as THREE.Material).dispose();
    this.overlay = null;
    this.viewer.requestRender();
  }

  private followGhost(): void {
    if (!this.ghost) return;
    const source = this.viewer.object(this.ghost.id);
    if (!source) return;
    source.updateMatrixWorld(true);
    const mesh = shadedMesh(source) ?? source;
    this.ghost.object.matrix.copy(mesh.matrixWorld);
    this.ghost.object.matrixWorldNeedsUpdate = true;
  }
}
