"""Makes the converted test files in this folder from ../../../../../shared/models with tools
other than Meshscope: pymeshlab (MeshLab's own writers), trimesh and plyfile. Run with the venv
that has them: /work/venv/bin/python make.py (pymeshlab 2025.7.post1, trimesh 5.2.5, plyfile
1.1.5, Pillow 13.0, numpy 2.4, lxml 6.2, networkx 3.6). README.md says what each file is."""
import os
import numpy as np
import pymeshlab, trimesh, plyfile
from PIL import Image

here = os.path.dirname(os.path.abspath(__file__))
models = os.environ.get("MESHSCOPE_MODELS", os.path.join(here, "../../../../../shared/models"))
src = lambda f: os.path.join(models, f)
out = lambda f: os.path.join(here, f)

def meshlab(source, target, **save):
    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(src(source))
    ms.save_current_mesh(out(target), **save)

# STL by MeshLab: binary (suzanne) and ASCII (cornell box).
meshlab("suzanne.obj", "suzanne-meshlab.stl", binary=True)
meshlab("cornell_box.obj", "cornell_box-meshlab-ascii.stl", binary=False)
# PLY by MeshLab: binary little endian with per-corner (wedge) UVs and vertex normals (spider),
# ASCII with vertex colours (reference.obj's `v x y z r g b`).
meshlab("spider.obj", "spider-meshlab.ply", binary=True, save_wedge_texcoord=True, save_vertex_normal=True,
        save_vertex_color=False, save_face_color=False)
meshlab("reference.obj", "reference-meshlab-ascii.ply", binary=False, save_vertex_color=True,
        save_vertex_coord=False, save_wedge_texcoord=False, save_vertex_normal=False, save_face_color=False)
# PLY by plyfile: binary big endian with float vertex normals, from trimesh's reading of suzanne.
s = trimesh.load(src("suzanne.obj"), process=False, force="mesh")
v = np.empty(len(s.vertices), dtype=[("x", "f4"), ("y", "f4"), ("z", "f4"), ("nx", "f4"), ("ny", "f4"), ("nz", "f4")])
for k, c in enumerate("xyz"):
    v[c] = s.vertices[:, k]
    v["n" + c] = s.vertex_normals[:, k]
f = np.empty(len(s.faces), dtype=[("vertex_indices", "i4", (3,))])
f["vertex_indices"] = s.faces
plyfile.PlyData([plyfile.PlyElement.describe(v, "vertex"), plyfile.PlyElement.describe(f, "face")],
                byte_order=">").write(out("suzanne-plyfile-be.ply"))
# GLB by trimesh: spot with a 16×16 checker texture (made here) as its base colour, twice:
# once in place and once under a node transform (rotated 90° about y, moved +3 in x).
spot = trimesh.load(src("spot.obj"), process=False, force="mesh")
checker = np.kron((np.indices((4, 4)).sum(0) % 2) * 255, np.ones((4, 4))).astype(np.uint8)
tex = Image.fromarray(np.stack([checker, 128 * np.ones_like(checker), 255 - checker], -1))
spot.visual = trimesh.visual.TextureVisuals(uv=spot.visual.uv, image=tex)
scene = trimesh.Scene()
scene.add_geometry(spot, node_name="spot", geom_name="spot")
moved = trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0])
moved[:3, 3] = [3, 0, 0]
scene.add_geometry(spot, node_name="spot-moved", geom_name="spot", transform=moved)
scene.export(out("spot-trimesh.glb"))
# glTF (JSON + separate .bin files) by trimesh: groups.obj (its normals too). Not the cornell
# box: trimesh 5.2.5 misreads its relative indices interleaved with `o` blocks (14 distinct
# positions used instead of 28), so its output would test trimesh's reading, not ours.
groups = trimesh.load(src("groups.obj"), process=False)
files = groups.export(file_type="gltf")
gltf = files.pop("model.gltf").decode()
for name, data in files.items():
    # The buffers keep trimesh's names, prefixed so they say which model they belong to.
    gltf = gltf.replace('"%s"' % name, '"groups-trimesh-%s"' % name)
    open(out("groups-trimesh-" + name), "wb").write(data)
open(out("groups-trimesh.gltf"), "w").write(gltf)
# 3MF by trimesh: the car (its objects by material).
car = trimesh.load(src("car.obj"), process=False)
car.export(out("car-trimesh.3mf"))
# MeshLab writes a placeholder image for spider's missing textures; not needed here.
if os.path.exists(out("dummy.png")):
    os.remove(out("dummy.png"))
for f in sorted(os.listdir(here)):
    if not f.endswith((".py", ".md")):
        print(f, os.path.getsize(out(f)))
