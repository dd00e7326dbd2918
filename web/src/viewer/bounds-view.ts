// The bounding volumes of one model on screen: its boxes as ONE LineSegments geometry (12 edges
// per box, however many thousand boxes), its spheres as ONE InstancedMesh of a low-poly wireframe
// ball. Both hang in an overlay group whose matrix is copied from the model's object before every
// frame, so they follow its transform, hide with it, and stay out of the model's own object
// (copying, framing and the selection box never see them). Data are in model coordinates.

import * as THREE from 'three';
import type { Viewer } from './viewer';
import type { LevelData } from '../worker/protocol';

/** Corner k of a box has x = max when k&1, y when k&2, z when k&4; its 12 edges. */
const EDGES: [number, number][] = [
  [0, 1], [2, 3], [4, 5], [6, 7],
  [0, 2], [1, 3], [4, 6], [5, 7],
  [0, 4], [1, 5], [2, 6], [3, 7],
];

const BOX_COLOR = 0x4fd2ff;
const SPHERE_COLOR = 0xffa348;

/** A colour per level when every level is drawn: hue runs from red (root) to violet (leaves). */
function levelColor(level: number, deepest: number): THREE.Color {
  return new THREE.Color().setHSL((0.8 * level) / Math.max(1, deepest), 0.85, 0.6);
}

export class BoundsView {
  private readonly root = new THREE.Group();
  private boxes: THREE.LineSegments | null = null;
  private spheres: THREE.InstancedMesh | null = null;
  private modelId: number | null = null;
  private boxesOn = true;
  private spheresOn = false;
  /** The toolbar toggle: off hides everything whatever the panel shows. */
  private enabled = true;

  constructor(private readonly viewer: Viewer) {
    this.root.name = 'bounds-overlay';
    this.root.matrixAutoUpdate = false;
    this.root.visible = false;
    viewer.addOverlay(this.root);
    viewer.onBeforeRender(() => this.follow());
  }

  /** Shows `boxes` and `spheres` (one or several levels) of model `id`, replacing what was shown. */
  show(id: number, boxes: LevelData, spheres: LevelData): void {
    this.clear();
    this.modelId = id;
    const deepest = Math.max(0, ...boxes.levels, ...spheres.levels);
    const multi = boxes.levels.length > 1;
    this.boxes = buildBoxes(boxes, multi ? deepest : null);
    this.spheres = buildSpheres(spheres, multi ? deepest : null);
    this.boxes.visible = this.boxesOn;
    if (this.spheres) this.spheres.visible = this.spheresOn;
    this.root.add(this.boxes);
    if (this.spheres) this.root.add(this.spheres);
    this.viewer.requestRender();
  }

  setEnabled(on: boolean): void {
    this.enabled = on;
    this.viewer.requestRender();
  }

  get isEnabled(): boolean {
    return this.enabled;
  }

  setBoxesVisible(on: boolean): void {
    this.boxesOn = on;
    if (this.boxes) this.boxes.visible = on;
    this.viewer.requestRender();
  }

  setSpheresVisible(on: boolean): void {
    this.spheresOn = on;
    if (this.spheres) this.spheres.visible = on;
    this.viewer.requestRender();
  }

  /** Line segments in the drawn box geometry (12 per box); 0 when the boxes are off. */
  get drawnSegments(): number {
    if (!this.enabled || !this.boxes || !this.boxes.visible) return 0;
    return this.boxes.geometry.getAttribute('position').count / 2;
  }

  /** Sphere instances drawn; 0 when the spheres are off. */
  get drawnSpheres(): number {
    return this.enabled && this.spheres && this.spheres.visible ? this.spheres.count : 0;
  }

  get shownModel(): number | null {
    return this.modelId;
  }

  clear(): void {
    for (const o of [this.boxes, this.spheres]) {
      if (!o) continue;
      this.root.remove(o);
      o.geometry.dispose();
      for (const m of [o.material].flat()) m.dispose();
      if (o instanceof THREE.InstancedMesh) o.dispose();
    }
    this.boxes = null;
    this.spheres = null;
    this.modelId = null;
    this.root.visible = false;
    this.viewer.requestRender();
  }

  /** Before each frame: take the model's world matrix and visibility. */
  private follow(): void {
    const object = this.modelId === null ? undefined : this.viewer.object(this.modelId);
    if (!object) {
      this.root.visible = false;
      return;
    }
    object.updateMatrixWorld();
    this.root.matrix.copy(object.matrixWorld);
    this.root.matrixWorldNeedsUpdate = true;
    this.root.visible = object.visible && this.enabled;
  }
}

function buildBoxes(d: LevelData, deepest: number | null): THREE.LineSegments {
  const n = Math.floor(d.data.length / 6);
  const positions = new Float32Array(n * 24 * 3);
  const colors = deepest === null ? null : new Float32Array(n * 24 * 3);
  const corner = new Float32Array(24);
  let box = 0;
  let out = 0;
  d.levels.forEach((level, k) => {
    const c = deepest === null ? null : levelColor(level, deepest);
    for (let j = 0; j < (d.counts[k] ?? 0); j++, box++) {
      const b = d.data.subarray(box * 6, box * 6 + 6);
      for (let i = 0; i < 8; i++) {
        corner[i * 3] = i & 1 ? b[3]! : b[0]!;
        corner[i * 3 + 1] = i & 2 ? b[4]! : b[1]!;
        corner[i * 3 + 2] = i & 4 ? b[5]! : b[2]!;
      }
      for (const [a, e] of EDGES) {
        for (const v of [a, e]) {
          positions[out] = corner[v * 3]!;
          positions[out + 1] = corner[v * 3 + 1]!;
          positions[out + 2] = corner[v * 3 + 2]!;
          if (colors && c) colors.set([c.r, c.g, c.b], out);
          out += 3;
        }
      }
    }
  });
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
  if (colors) geometry.setAttribute('color', new THREE.BufferAttribute(colors, 3));
  geometry.computeBoundingSphere();
  const material = new THREE.LineBasicMaterial({
    color: colors ? 0xffffff : BOX_COLOR,
    vertexColors: colors !== null,
    transparent: true,
    opacity: 0.85,
  });
  const lines = new THREE.LineSegments(geometry, material);
  lines.name = 'bounds-boxes';
  lines.renderOrder = 2;
  return lines;
}

function buildSpheres(d: LevelData, deepest: number | null): THREE.InstancedMesh | null {
  const n = Math.floor(d.data.length / 4);
  if (n === 0) return null;
  // Fewer facets when there are thousands of balls: the picture is the same, the GPU is not.
  const geometry = new THREE.IcosahedronGeometry(1, n > 512 ? 1 : 2);
  const material = new THREE.MeshBasicMaterial({ color: 0xffffff, wireframe: true, transparent: true, opacity: 0.4, depthWrite: false });
  const mesh = new THREE.InstancedMesh(geometry, material, n);
  mesh.name = 'bounds-spheres';
  mesh.frustumCulled = false;
  mesh.renderOrder = 3;
  const m = new THREE.Matrix4();
  const q = new THREE.Quaternion();
  const p = new THREE.Vector3();
  const s = new THREE.Vector3();
  const single = new THREE.Color(SPHERE_COLOR);
  let i = 0;
  d.levels.forEach((level, k) => {
    const c = deepest === null ? single : levelColor(level, deepest);
    for (let j = 0; j < (d.counts[k] ?? 0); j++, i++) {
      const r = Math.max(d.data[i * 4 + 3]!, 0);
      p.set(d.data[i * 4]!, d.data[i * 4 + 1]!, d.data[i * 4 + 2]!);
      s.set(r, r, r);
      mesh.setMatrixAt(i, m.compose(p, q, s));
      mesh.setColorAt(i, c);
    }
  });
  mesh.instanceMatrix.needsUpdate = true;
  if (mesh.instanceColor) mesh.instanceColor.needsUpdate = true;
  return mesh;
}
