// A loaded mesh as a three.js object: one indexed geometry, a three.js material per OBJ material
// (its .mtl colour when given), drawn through geometry groups over runs of triangles with the
// same material. Colours follow `usemtl` runs, not `o`/`g` parts: one object often holds several
// materials. The geometry is the core's split draw arrays (file normals, UVs, vertex colours);
// a material's texture maps are the images the core has for it, decoded off the main path with
// createImageBitmap (no object URL), and set when they arrive.

import * as THREE from 'three';
import type { MeshBuffers, MeshStats, TextureBytes } from '../worker/protocol';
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

/** The viewer sets the shading when it adds the object. `onTexture` is called as each texture
 * map arrives (they decode after the object is drawn, and the viewer renders on demand). */
export function buildModelObject(buffers: MeshBuffers, stats: MeshStats, placement: Placement, baseColor: number, onTexture: () => void = () => {}): THREE.Object3D {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.BufferAttribute(buffers.positions, 3));
  geometry.setAttribute('normal', new THREE.BufferAttribute(buffers.normals, 3));
  geometry.setIndex(new THREE.BufferAttribute(buffers.indices, 1));
  if (buffers.uvs) geometry.setAttribute('uv', new THREE.BufferAttribute(buffers.uvs, 2));
  if (buffers.colors) geometry.setAttribute('color', new THREE.BufferAttribute(buffers.colors, 3));

  const runs = buffers.triangleMaterials;
  let start = 0;
  for (let t = 1; t <= runs.length; t++) {
    if (t === runs.length || runs[t] !== runs[start]) {
      geometry.addGroup(start * 3, (t - start) * 3, runs[start] ?? 0);
      start = t;
    }
  }
  setBounds(geometry, buffers.positions);

  // Uncoloured materials: the model's palette colour when it has one material, distinct
  // palette colours when it has several, so the user still sees where they change.
  const list = stats.materials.length > 0 ? stats.materials : [{ color: null }];
  const multi = list.length > 1;
  // A textured or vertex-coloured material is white unless its library gives a colour: the
  // map (or the colours) are what the file means to show.
  const images = new Map((buffers.textures ?? []).map((t) => [t.name, t]));
  const materials = list.map((m, i) => {
    const maps = ('maps' in m ? m.maps : []).filter((x) => images.has(x.file) && x.slot in TEXTURE_SLOTS);
    const plain = maps.length > 0 || buffers.colors !== undefined;
    const color = m.color
      ? new THREE.Color().setRGB(m.color[0], m.color[1], m.color[2], THREE.SRGBColorSpace)
      : new THREE.Color(plain ? 0xffffff : multi ? paletteColor(i) : baseColor);
    const material = new THREE.MeshStandardMaterial({
      color,
      roughness: 0.65,
      metalness: 0.05,
      vertexColors: buffers.colors !== undefined,
      // Open meshes (scans with holes, single sheets) must show their inside too.
      side: THREE.DoubleSide,
    });
    if (maps.length > 0) material.userData.textured = true;
    for (const { slot, file } of maps) {
      const image = images.get(file);
      if (image && buffers.uvs) void setMap(material, slot as TextureSlot, image).then(onTexture);
    }
    return material;
  });

  const mesh = new THREE.Mesh(geometry, materials);
  const group = new THREE.Group();
  group.add(mesh);
  applyPlacement(group, placement);
  return group;
}

/** What `computeBoundingBox` and `computeBoundingSphere` give (the same arithmetic, so the
 * same numbers), read straight from the array: three.js's generic per-vertex accessors took
 * some 60 ms of a 1M-triangle load's page time. */
export function setBounds(geometry: THREE.BufferGeometry, p: Float32Array): void {
  let [x0, y0, z0, x1, y1, z1] = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
  for (let i = 0; i + 2 < p.length; i += 3) {
    x0 = Math.min(x0, p[i]!);
    y0 = Math.min(y0, p[i + 1]!);
    z0 = Math.min(z0, p[i + 2]!);
    x1 = Math.max(x1, p[i]!);
    y1 = Math.max(y1, p[i + 1]!);
    z1 = Math.max(z1, p[i + 2]!);
  }
  const box = new THREE.Box3(new THREE.Vector3(x0, y0, z0), new THREE.Vector3(x1, y1, z1));
  const c = box.getCenter(new THREE.Vector3());
  let r2 = 0;
  for (let i = 0; i + 2 < p.length; i += 3) {
    const dx = c.x - p[i]!;
    const dy = c.y - p[i + 1]!;
    const dz = c.z - p[i + 2]!;
    r2 = Math.max(r2, dx * dx + dy * dy + dz * dz);
  }
  geometry.boundingBox = box;
  geometry.boundingSphere = new THREE.Sphere(c, Math.sqrt(r2));
}

/** The three.js material maps the core names (`TextureMaps::slots`) that MeshStandardMaterial
 * has (not `specularMap`: a PBR material has no such map), with the colour space each holds:
 * colour images are sRGB, the rest data. */
const TEXTURE_SLOTS = {
  map: THREE.SRGBColorSpace,
  emissiveMap: THREE.SRGBColorSpace,
  normalMap: THREE.NoColorSpace,
  bumpMap: THREE.NoColorSpace,
  alphaMap: THREE.NoColorSpace,
  displacementMap: THREE.NoColorSpace,
} as const;
type TextureSlot = keyof typeof TEXTURE_SLOTS;

/** Decodes `image` and sets it as `slot` of `material`. UVs follow OBJ (v up), so the bitmap is
 * flipped as it is decoded (an ImageBitmap ignores `flipY`). An image the browser cannot decode
 * leaves the material untextured (the card lists the maps it names). */
async function setMap(material: THREE.MeshStandardMaterial, slot: TextureSlot, image: TextureBytes): Promise<void> {
  let bitmap: ImageBitmap;
  try {
    bitmap = await createImageBitmap(new Blob([image.bytes], { type: image.mime }), { imageOrientation: 'flipY' });
  } catch {
    return;
  }
  const texture = new THREE.Texture(bitmap);
  texture.colorSpace = TEXTURE_SLOTS[slot];
  texture.wrapS = THREE.RepeatWrapping;
  texture.wrapT = THREE.RepeatWrapping;
  texture.flipY = false;
  texture.needsUpdate = true;
  if (slot === 'emissiveMap') material.emissive.set(0xffffff);
  material[slot] = texture;
  material.needsUpdate = true;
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
      if (m instanceof THREE.MeshStandardMaterial && !list[i]?.color && list.length <= 1 && !m.userData.textured && !m.vertexColors) m.color.set(color);
    });
  });
}

export function applyPlacement(object: THREE.Object3D, p: Placement): void {
  object.position.set(...p.position);
  object.rotation.set(p.rotation[0], p.rotation[1], p.rotation[2], 'ZYX');
  object.scale.setScalar(p.scale);
  object.updateMatrixWorld(true);
}
