// Colliding triangles drawn over a model's shading: per model, a second mesh that shares the
// model's geometry attributes (no copy of the positions) with an index of its own holding only the
// highlighted triangles, unlit in one flat colour, pulled towards the camera by a polygon offset
// so it wins the depth test against the shaded surface it lies on. It hangs under the model's
// object, so it follows every move, hide and removal of the model.

import * as THREE from 'three';
import type { Viewer } from './viewer';

/** The selected model's side and the other side of every colliding pair. */
export const HIGHLIGHT_FOCUS = 0xff00ff;
export const HIGHLIGHT_OTHER = 0x00ff80;

interface Shown {
  mesh: THREE.Mesh;
  parent: THREE.Object3D;
}

function modelMesh(object: THREE.Object3D): THREE.Mesh | null {
  let found: THREE.Mesh | null = null;
  object.traverse((o) => {
    if (!found && o instanceof THREE.Mesh && !o.userData.highlight) found = o;
  });
  return found;
}

export class Highlights {
  private readonly shown = new Map<number, Shown>();

  constructor(private readonly viewer: Viewer) {}

  /** Triangles (file-order ids) of model `id` to highlight in `color`; an empty list clears. */
  set(id: number, triangles: ArrayLike<number>, color: number): void {
    this.clear(id);
    const object = this.viewer.object(id);
    const base = object ? modelMesh(object) : null;
    const index = base?.geometry.getIndex();
    if (!object || !base || !index || triangles.length === 0) return;
    const src = index.array;
    const out = new Uint32Array(triangles.length * 3);
    for (let k = 0; k < triangles.length; k++) {
      const t = triangles[k]! * 3;
      out[3 * k] = src[t]!;
      out[3 * k + 1] = src[t + 1]!;
      out[3 * k + 2] = src[t + 2]!;
    }
    const geometry = new THREE.BufferGeometry();
    geometry.setAttribute('position', base.geometry.getAttribute('position'));
    geometry.setIndex(new THREE.BufferAttribute(out, 1));
    geometry.boundingBox = base.geometry.boundingBox;
    geometry.boundingSphere = base.geometry.boundingSphere;
    const material = new THREE.MeshBasicMaterial({
      color,
      side: THREE.DoubleSide,
      polygonOffset: true,
      polygonOffsetFactor: -2,
      polygonOffsetUnits: -4,
    });
    const mesh = new THREE.Mesh(geometry, material);
    mesh.userData.highlight = true;
    mesh.renderOrder = 1;
    // Same placement as the shaded mesh inside the model's object.
    mesh.position.copy(base.position);
    mesh.quaternion.copy(base.quaternion);
    mesh.scale.copy(base.scale);
    const parent = base.parent ?? object;
    parent.add(mesh);
    this.shown.set(id, { mesh, parent });
    this.viewer.requestRender();
  }

  clear(id: number): void {
    const s = this.shown.get(id);
    if (!s) return;
    s.parent.remove(s.mesh);
    // The position attribute belongs to the model: dispose only our index and material.
    s.mesh.geometry.deleteAttribute('position');
    s.mesh.geometry.dispose();
    (s.mesh.material as THREE.Material).dispose();
    this.shown.delete(id);
    this.viewer.requestRender();
  }

  clearAll(): void {
    for (const id of [...this.shown.keys()]) this.clear(id);
  }

  /** How many triangles are highlighted on `id` (tests, status). */
  count(id: number): number {
    const s = this.shown.get(id);
    return s ? (s.mesh.geometry.getIndex()?.count ?? 0) / 3 : 0;
  }

  ids(): number[] {
    return [...this.shown.keys()];
  }
}

/** The distinct triangles of one side of a pair list (2 per pair), sorted. */
export function side(pairs: Uint32Array, which: 0 | 1): Uint32Array {
  const seen = new Set<number>();
  for (let i = which; i < pairs.length; i += 2) seen.add(pairs[i]!);
  return Uint32Array.from([...seen].sort((a, b) => a - b));
}
