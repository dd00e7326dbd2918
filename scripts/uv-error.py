#!/usr/bin/env python3
"""Texture-coordinate error of a simplified OBJ against its original (issue 13's measure).

Points are sampled on the simplified surface (area-weighted, seeded), each with the UV its
triangle interpolates there; each point's closest point on the original surface gives the UV
the original has there (barycentric in the closest triangle). Prints JSON: the 90th percentile,
mean and max of |Δuv| over the samples, and the face counts. Both files need `vt` on every face.

  scripts/uv-error.py ORIGINAL.obj SIMPLIFIED.obj [SAMPLES]     (numpy only; a measuring tool,
                                                                 never a test dependency)
  scripts/uv-error.py --meshlab ORIGINAL.obj RATIO OUT.obj     MeshLab's texture-aware quadric
                                                                 collapse to RATIO of the faces
"""
import json
import sys

import numpy as np


def load(path):
    """Positions, UVs, position faces and UV faces (polygons fanned)."""
    v, vt, fv, ft = [], [], [], []
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            s = line.split()
            if not s:
                continue
            if s[0] == "v":
                v.append([float(x) for x in s[1:4]])
            elif s[0] == "vt":
                vt.append([float(x) for x in s[1:3]])
            elif s[0] == "f":
                corners = [c.split("/") for c in s[1:]]
                pi = [int(c[0]) for c in corners]
                ti = [int(c[1]) if len(c) > 1 and c[1] else 0 for c in corners]
                pi = [i - 1 if i > 0 else len(v) + i for i in pi]
                ti = [i - 1 if i > 0 else len(vt) + i for i in ti]
                for k in range(1, len(pi) - 1):
                    fv.append([pi[0], pi[k], pi[k + 1]])
                    ft.append([ti[0], ti[k], ti[k + 1]])
    return np.array(v), np.array(vt), np.array(fv), np.array(ft)


def closest(p, a, b, c):
    """Closest points on triangles (a, b, c) to points p, all (n, 3): barycentric (n, 3)
    (Ericson's region test, vectorised)."""
    ab, ac, ap = b - a, c - a, p - a
    d1, d2 = (ab * ap).sum(1), (ac * ap).sum(1)
    bp = p - b
    d3, d4 = (ab * bp).sum(1), (ac * bp).sum(1)
    cp = p - c
    d5, d6 = (ab * cp).sum(1), (ac * cp).sum(1)
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    n = len(p)
    w = np.zeros((n, 3))
    den = va + vb + vc
    with np.errstate(divide="ignore", invalid="ignore"):
        inside_v = vb / den
        inside_w = vc / den
        w[:, 0], w[:, 1], w[:, 2] = 1 - inside_v - inside_w, inside_v, inside_w
        # Edges.
        t = d1 / (d1 - d3)
        m = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        w[m] = np.stack([1 - t[m], t[m], 0 * t[m]], 1)
        t = d2 / (d2 - d6)
        m = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        w[m] = np.stack([1 - t[m], 0 * t[m], t[m]], 1)
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        m = (va <= 0) & ((d4 - d3) >= 0) & ((d5 - d6) >= 0)
        w[m] = np.stack([0 * t[m], 1 - t[m], t[m]], 1)
    # Vertices last (they win over the edge tests where both hold).
    w[(d1 <= 0) & (d2 <= 0)] = [1, 0, 0]
    w[(d3 >= 0) & (d4 <= d3)] = [0, 1, 0]
    w[(d6 >= 0) & (d5 <= d6)] = [0, 0, 1]
    return np.nan_to_num(w, nan=1.0 / 3.0)


def nearest(points, v, fv):
    """Per point: the closest original triangle and the barycentric weights there (brute force
    over the triangles, in chunks of about 250k point-triangle pairs)."""
    a, b, c = v[fv[:, 0]], v[fv[:, 1]], v[fv[:, 2]]
    best_d = np.full(len(points), np.inf)
    best_t = np.zeros(len(points), dtype=np.int64)
    best_w = np.zeros((len(points), 3))
    chunk = max(1, 250_000 // max(1, len(points)))
    for s in range(0, len(fv), chunk):
        e = min(len(fv), s + chunk)
        # (points × triangles) in one go for this chunk.
        k = e - s
        P = np.repeat(points, k, axis=0)
        A, B, C = (np.tile(x[s:e], (len(points), 1)) for x in (a, b, c))
        w = closest(P, A, B, C)
        q = w[:, :1] * A + w[:, 1:2] * B + w[:, 2:] * C
        d = ((q - P) ** 2).sum(1).reshape(len(points), k)
        j = d.argmin(1)
        dj = d[np.arange(len(points)), j]
        better = dj < best_d
        best_d[better] = dj[better]
        best_t[better] = s + j[better]
        best_w[better] = w.reshape(len(points), k, 3)[np.arange(len(points)), j][better]
    return best_t, best_w


def measure(orig, simp, samples=20000, seed=1):
    v0, t0, f0, g0 = load(orig)
    v1, t1, f1, g1 = load(simp)
    if len(t0) == 0 or len(t1) == 0:
        raise SystemExit("both files need vt")
    rng = np.random.default_rng(seed)
    a, b, c = v1[f1[:, 0]], v1[f1[:, 1]], v1[f1[:, 2]]
    area = np.linalg.norm(np.cross(b - a, c - a), axis=1)
    tri = rng.choice(len(f1), size=samples, p=area / area.sum())
    r1, r2 = rng.random(samples), rng.random(samples)
    s = np.sqrt(r1)
    w = np.stack([1 - s, s * (1 - r2), s * r2], 1)
    pts = w[:, :1] * a[tri] + w[:, 1:2] * b[tri] + w[:, 2:] * c[tri]
    uv1 = (w[:, :, None] * t1[g1[tri]]).sum(1)
    ct, cw = nearest(pts, v0, f0)
    uv0 = (cw[:, :, None] * t0[g0[ct]]).sum(1)
    duv = np.linalg.norm(uv1 - uv0, axis=1)
    return {
        "faces_orig": int(len(f0)),
        "faces_simp": int(len(f1)),
        "uv_p90": float(np.percentile(duv, 90)),
        "uv_mean": float(duv.mean()),
        "uv_max": float(duv.max()),
        "samples": samples,
    }


def meshlab(orig, ratio, out):
    import pymeshlab

    ms = pymeshlab.MeshSet()
    ms.load_new_mesh(orig)
    n = ms.current_mesh().face_number()
    ms.meshing_decimation_quadric_edge_collapse_with_texture(targetfacenum=int(round(n * ratio)))
    ms.save_current_mesh(out, save_wedge_texcoord=True, save_vertex_normal=False, save_textures=False)
    print(json.dumps({"faces_in": n, "faces_out": ms.current_mesh().face_number()}))


if __name__ == "__main__":
    if sys.argv[1] == "--meshlab":
        meshlab(sys.argv[2], float(sys.argv[3]), sys.argv[4])
    else:
        print(json.dumps(measure(sys.argv[1], sys.argv[2], int(sys.argv[3]) if len(sys.argv) > 3 else 20000)))
