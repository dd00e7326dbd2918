// Colliding triangles drawn over a model's shading: per model, a second mesh that shares the
// model's geometry attributes (no copy of the positions) with an index of its own holding only the
// highlighted triangles, unlit in one flat colour, pulled towards the camera by a polygon offset
// so it wins the depth test against the shaded surface it lies on. It hangs under the model's
// object, so it follows every move, hide and removal of the model.
//
// Live collision updates it on every drag step, so nothing is rebuilt per update: the mesh, its
// material (disposing it would free the shader program and make the next step compile it again,
// the largest cost a step had) and its index buffer are kept per model; an update writes the new
// triangle list into the index array, uploads only the range that differs from the last one and
// sets the draw range. The buffer is reallocated only when a list outgrows it (capacity doubles).

import * as THREE from 'three';
import type { Viewer } from './viewer';

/** The selected model's side and the other side of every colliding pair. */
export const HIGHLIGHT_FOCUS = 0xff00ff;
export const HIGHLIGHT_OTHER = 0x00ff80;

interface Shown {
  mesh: THREE.Mesh<THREE.BufferGeometry, THREE.MeshBasicMaterial>;
  /** The model mesh whose geometry it draws from. */
  base: THREE.Mesh;
  index: THREE.BufferAttribute;
  /** Triangles drawn now. */
  count: number;
}

function modelMesh(object: THREE.Object3D): THREE.Mesh | null {
  let found: THREE.Mesh | null = null;
  object.traverse((o) => {
    if (!found && o instanceof THREE.Mesh && !o.userData.highlight) found = o;
  });
  return found;
}

/** What the last update uploaded (tests, the live-collision bench). */
export interface HighlightUpload {
  /** Index entries uploaded (3 per triangle). */
  uploaded: number;
  /** The buffer was (re)allocated. */
  allocated: boolean;
}

export class Highlights {
  private readonly shown = new Map<number, Shown>();
  /** Per `set` call since the last `takeUploads`. */
  private uploads: HighlightUpload[] = [];

  constructor(private readonly viewer: Viewer) {}

  /** Triangles (file-order ids) of model `id` to highlight in `color`; an empty list hides it. */
  set(id: number, triangles: ArrayLike<number>, color: number): void {
    const object = this.viewer.object(id);
    const base = object ? modelMesh(object) : null;
    const src = base?.geometry.getIndex()?.array;
    if (!object || !base || !src || triangles.length === 0) {
      this.hide(id);
      return;
    }
    let s = this.shown.get(id);
    // A new model object (an undo brought back another one) or geometry: start over.
    if (s && (s.base !== base || s.mesh.parent !== (base.parent ?? object))) {
      this.dispose(id);
      s = undefined;
    }
    const need = triangles.length * 3;
    let allocated = false;
    if (!s || s.index.array.length < need) {
      allocated = true;
      const capacity = Math.max(need, 2 * (s?.index.array.length ?? 0), 768);
      const index = new THREE.BufferAttribute(new Uint32Array(capacity), 1);
      index.setUsage(THREE.DynamicDrawUsage);
      if (s) {
        // A bigger buffer: a new geometry (the old one's GPU buffers go), the same material.
        this.disposeGeometry(s.mesh.geometry);
        s.mesh.geometry = this.geometry(base, index);
        s.index = index;
        s.count = 0;
      } else {
        s = this.create(id, base, object, index, color);
      }
    }
    const out = s.index.array as Uint32Array;
    // Write the list, noting the first and last entry that changed.
    let first = -1;
    let last = -1;
    for (let k = 0; k < triangles.length; k++) {
      const t = triangles[k]! * 3;
      for (let c = 0; c < 3; c++) {
        const v = src[t + c]!;
        const at = 3 * k + c;
        if (allocated || out[at] !== v) {
          out[at] = v;
          if (first < 0) first = at;
          last = at;
        }
      }
    }
    s.index.clearUpdateRanges();
    if (first >= 0) {
      s.index.addUpdateRange(first, last - first + 1);
      s.index.needsUpdate = true;
    }
    s.count = triangles.length;
    s.mesh.geometry.setDrawRange(0, need);
    s.mesh.material.color.set(color);
    s.mesh.visible = true;
    this.uploads.push({ uploaded: first < 0 ? 0 : last - first + 1, allocated });
    this.viewer.requestRender();
  }

  /** Nothing highlighted on `id`; the mesh and its buffers stay for the next update. */
  hide(id: number): void {
    const s = this.shown.get(id);
    if (!s || !s.mesh.visible) return;
    s.mesh.visible = false;
    s.count = 0;
    s.mesh.geometry.setDrawRange(0, 0);
    this.viewer.requestRender();
  }

  /** `hide` for every model not in `keep`. */
  hideOthers(keep: Set<number>): void {
    for (const id of this.shown.keys()) if (!keep.has(id)) this.hide(id);
  }

  /** Removes `id`'s highlight and frees its buffers. */
  clear(id: number): void {
    this.dispose(id);
    this.viewer.requestRender();
  }

  clearAll(): void {
    for (const id of [...this.shown.keys()]) this.clear(id);
  }

  /** How many triangles are highlighted on `id` (tests, status). */
  count(id: number): number {
    const s = this.shown.get(id);
    return s?.mesh.visible ? s.count : 0;
  }

  /** Models with a highlight drawn. */
  ids(): number[] {
    return [...this.shown.entries()].filter(([, s]) => s.mesh.visible).map(([id]) => id);
  }

  /** What the `set` calls since the last call uploaded. */
  takeUploads(): HighlightUpload[] {
    const u = this.uploads;
    this.uploads = [];
    return u;
  }

  private create(id: number, base: THREE.Mesh, object: THREE.Object3D, index: THREE.BufferAttribute, color: number): Shown {
    const material = new THREE.MeshBasicMaterial({
      color,
      side: THREE.DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: -2,
      polygonOffsetUnits: -4,
    });
    const mesh = new THREE.Mesh(this.geometry(base, index), material);
    mesh.userData.highlight = true;
    mesh.renderOrder = 1;
    // Same placement as the shaded mesh inside the model's object.
    mesh.position.copy(base.position);
    mesh.quaternion.copy(base.quaternion);
    mesh.scale.copy(base.scale);
    (base.parent ?? object).add(mesh);
    const s: Shown = { mesh, base, index, count: 0 };
    this.shown.set(id, s);
    return s;
  }

  private geometry(base: THREE.Mesh, index: THREE.BufferAttribute): THREE.BufferGeometry {
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', base.geometry.getAttribute('position'));
    geometry.setIndex(index);
    geometry.boundingBox = base.geometry.boundingBox;
    geometry.boundingSphere = base.geometry.boundingSphere;
    return geometry;
  }

  private disposeGeometry(geometry: THREE.BufferGeometry): void {
    // The position attribute belongs to the model: dispose only our index.
    geometry.deleteAttribute('position');
    geometry.dispose();
  }

  private dispose(id: number): void {
    const s = this.shown.get(id);
    if (!s) return;
    s.mesh.parent?.remove(s.mesh);
    this.disposeGeometry(s.mesh.geometry);
    s.mesh.material.dispose();
    this.shown.delete(id);
  }
}

/** The distinct triangles of one side of a pair list (2 per pair), sorted. */
export function side(pairs: Uint32Array, which: 0 | 1): Uint32Array {
  const n = pairs.length >> 1;
  const out = new Uint32Array(n);
  for (let k = 0; k < n; k++) out[k] = pairs[2 * k + which]!;
  out.sort();
  let m = 0;
  for (let k = 0; k < n; k++) if (k === 0 || out[k] !== out[k - 1]) out[m++] = out[k]!;
  return out.subarray(0, m);
}
