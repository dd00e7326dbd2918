// A loaded mesh as a three.js object: one indexed geometry, a three.js material per OBJ material
// (its .mtl colour when given), drawn through geometry groups over runs of triangles with the
// same material. Colours follow `usemtl` runs, not `o`/`g` parts: one object often holds several
// materials.

import * as THREE from 'three';
import type { MeshBuffers, MeshStats } from '../worker/protocol';
import type { Placement } from '../state/placement';

const PALETTE = [0xc9a66b, 0x7fb0d8, 0xa3c586, 0xd58b8b, 0xb79ad6, 0x8fd1c4, 0xd9c36a, 0x9aa4b1];

export function paletteColor(index: number): number {
  return PALETTE[index % PALETTE.length] ?? 0xcccccc;
}

/** The colour a model is drawn in: its own, or (when the core has none for it) one from the
 * palette by id. */
export function shownColor(color: number | null, id: number): number {
  return color ?? paletteColor(id);
}

/** The viewer sets the shading when it adds the object. */
export function buildModelObject(buffers: MeshBuffers, stats: MeshStats, placement: Placement, baseColor: number): THREE.Object3D {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(buffers.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(buffers.normals, 3));
  geometry.setIndex(new THREE.BufferAttribute(buffers.indices, 1));

  const runs = buffers.triangleMaterials;
  let start = 0;
  for (let t = 1; t <= runs.length; t++) {
    if (t === runs.length || runs[t] !== runs[start]) {
      geometry.addGroup(start * 3, (t - start) * 3, runs[start] ?? 0);
      start = t;
    }
  }
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();

  // Uncoloured materials: the model's palette colour when it has one material, distinct
  // palette colours when it has several, so the user still sees where they change.
  const list = stats.materials.length > 0 ? stats.materials : [{ color: null }];
  const multi = list.length > 1;
  const materials = list.map((m, i) => {
    const color = m.color
      ? new THREE.Color().setRGB(m.color[0], m.color[1], m.color[2], THREE.SRGBColorSpace)
      : new THREE.Color(multi ? paletteColor(i) : baseColor);
    return new THREE.MeshStandardMaterial({
      color,
      roughness: 0.65,
      metalness: 0.05,
      // Open meshes (scans with holes, single sheets) must show their inside too.
      side: THREE.DoubleSide,
    });
  });

  const mesh = new THREE.Mesh(geometry, materials);
  const group = new THREE.Group();
  group.add(mesh);
  applyPlacement(group, placement);
  return group;
}

/** A second object over the same geometry (the GPU buffers are shared) with materials of its
 * own, so recolouring the copy leaves the source alone. */
export function cloneModelObject(object: THREE.Object3D): THREE.Object3D {
  const clone = object.clone(true);
  // A collision highlight on the source is not the copy's.
  const highlights: THREE.Object3D[] = [];
  clone.traverse((o) => void (o.userData.highlight && highlights.push(o)));
  for (const o of highlights) o.removeFromParent();
  clone.traverse((o) => {
    if (o instanceof THREE.Mesh) o.material = Array.isArray(o.material) ? o.material.map((m) => m.clone()) : o.material.clone();
  });
  return clone;
}

/** Recolours the materials that have no .mtl colour of their own. */
export function setModelColor(object: THREE.Object3D, stats: MeshStats, color: number): void {
  const list = stats.materials;
  object.traverse((o) => {
    if (!(o instanceof THREE.Mesh)) return;
    const mats = [o.material].flat();
    mats.forEach((m, i) => {
      if (m instanceof THREE.MeshStandardMaterial && !list[i]?.color && list.length <= 1) m.color.set(color);
    });
  });
}

export function applyPlacement(object: THREE.Object3D, p: Placement): void {
  object.position.set(...p.position);
  object.rotation.set(p.rotation[0], p.rotation[1], p.rotation[2], 'ZYX');
  object.scale.setScalar(p.scale);
  object.updateMatrixWorld(true);
}
