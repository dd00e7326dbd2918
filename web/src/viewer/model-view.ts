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

  const g = buffers.groups;
  for (let i = 0; i + 2 < g.length; i += 3) geometry.addGroup(g[i]!, g[i + 1]!, g[i + 2]!);
  // The core's numbers are the ones computeBoundingBox / computeBoundingSphere would give.
  const b = buffers.bounds;
  geometry.boundingBox = new THREE.Box3(new THREE.Vector3(b[0], b[1], b[2]), new THREE.Vector3(b[3], b[4], b[5]));
  geometry.boundingSphere = new THREE.Sphere(new THREE.Vector3(b[6], b[7], b[8]), b[9]);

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
