//! The checks the fuzz targets and the property tests (`tests/it/properties.rs` includes this file)
//! share, written against the definitions rather than the code under test: topology is
//! recounted with a hash map, boxes against triangles by separating axes. Depends on nothing
//! but `glam` and `meshscope`.

use glam::{DVec3, Vec3};
use meshscope::bvh::levels::{level_range, LevelTree};
use meshscope::mesh::Mesh;
use meshscope::simplify::Simplified;
use meshscope::sphere::SphereTree;
use meshscope::MeshStats;
use std::collections::{HashMap, HashSet};

// ------------------------------------------------------------------------------- meshes

/// Edge counts by the definitions in `topology.rs`, recounted with a hash map.
#[derive(Debug, PartialEq, Eq, Default)]
pub struct Recount {
    pub edges: usize,
    pub boundary: usize,
    pub non_manifold: usize,
    pub inconsistent: usize,
    pub collapsed: usize,
}

pub fn recount(m: &Mesh) -> Recount {
    let mut uses: HashMap<(u32, u32), (u32, u32)> = HashMap::new();
    let mut r = Recount::default();
    for &[a, b, c] in m.triangles() {
        if a == b || b == c || c == a {
            r.collapsed += 1;
            continue;
        }
        for (x, y) in [(a, b), (b, c), (c, a)] {
            let e = uses.entry((x.min(y), x.max(y))).or_default();
            if x < y {
                e.0 += 1;
            } else {
                e.1 += 1;
            }
        }
    }
    for &(f, b) in uses.values() {
        r.edges += 1;
        match f + b {
            1 => r.boundary += 1,
            2 => {}
            _ => r.non_manifold += 1,
        }
        if f + b >= 2 && f != b {
            r.inconsistent += 1;
        }
    }
    r
}

/// The mesh invariants every loader and simplifier output keeps.
pub fn check_mesh(m: &Mesh) {
    let n = m.positions().len() as u32;
    assert!(m.positions().iter().all(|p| p.is_finite()), "finite positions");
    assert!(m.triangles().iter().flatten().all(|&v| v < n), "indices in range");
    let mut used = vec![false; n as usize];
    m.triangles().iter().flatten().for_each(|&v| used[v as usize] = true);
    assert!(used.iter().all(|&u| u), "every position is used");
    let t = m.triangles().len();
    assert_eq!(m.triangle_parts().len(), t);
    assert_eq!(m.triangle_materials().len(), t);
    assert!(m.triangle_parts().iter().all(|&p| (p as usize) < m.parts().len()));
    assert!(m.triangle_materials().iter().all(|&i| (i as usize) < m.materials().len()));
}

/// Stats consistent with the mesh they describe: counts, topology, finite sums, a volume or a
/// reason (and a volume only when every edge is balanced).
pub fn check_stats(m: &Mesh, s: &MeshStats) {
    let t = m.triangles().len();
    assert_eq!((s.vertices, s.triangles, s.parts), (m.positions().len(), t, m.parts().len()));
    let r = recount(m);
    assert_eq!(
        (s.topology.edges, s.boundary_edges, s.non_manifold_edges, s.inconsistent_edges, s.collapsed_triangles),
        (r.edges, r.boundary, r.non_manifold, r.inconsistent, r.collapsed),
        "topology against a recount"
    );
    assert!(s.area.is_finite() && s.area >= 0.0, "area {}", s.area);
    assert!(s.bbox.min.iter().chain(&s.bbox.max).all(|c| c.is_finite()));
    assert!((0..3).all(|k| s.bbox.min[k] <= s.bbox.max[k]) || t == 0);
    for p in m.positions() {
        assert!((0..3).all(|k| s.aabb.min[k] <= p[k] && p[k] <= s.aabb.max[k]), "box misses {p}");
    }
    match (s.volume, &s.volume_reason) {
        (Some(v), None) => {
            assert!(v.is_finite(), "volume {v}");
            assert!(r.edges > 0 && r.boundary == 0 && r.inconsistent == 0, "a volume without balanced edges");
        }
        (None, Some(reason)) => {
            assert!(!reason.is_empty() && !reason.contains('\n'));
            assert!(r.edges == 0 || r.boundary > 0 || r.inconsistent > 0 || reason.contains("overflow"), "{reason}");
        }
        other => panic!("volume and reason {other:?}"),
    }
    assert_eq!(s.closed, r.boundary == 0 && r.edges > 0);
    assert!(s.collapsed_triangles <= s.degenerate_triangles && s.degenerate_triangles <= t);
    assert_eq!(s.part_list.iter().map(|p| p.triangles).sum::<usize>(), t);
    assert_eq!(s.materials.iter().map(|p| p.triangles).sum::<usize>(), t);
}

fn sorted(t: &[u32; 3]) -> [u32; 3] {
    let mut k = *t;
    k.sort_unstable();
    k
}

fn duplicates(m: &Mesh) -> usize {
    let mut seen = HashSet::new();
    m.triangles().iter().filter(|t| !seen.insert(sorted(t))).count()
}

fn zero_area(m: &Mesh, t: usize) -> bool {
    let [a, b, c] = m.corners(t).map(|p| p.as_dvec3());
    (b - a).cross(c - a) == DVec3::ZERO
}

/// The invariants of the simplify tests (`tests/simplify.rs`), on any input.
pub fn check_simplified(input: &Mesh, r: &Simplified, qem: bool) {
    let out = &r.mesh;
    check_mesh(out);
    assert_eq!(r.triangles_in, input.triangles().len());
    assert_eq!(r.triangles_out, out.triangles().len());
    assert_eq!(r.vertices_out, out.positions().len());
    assert!(r.triangles_out <= r.triangles_in, "{} out of {}", r.triangles_out, r.triangles_in);
    assert_eq!(out.parts(), input.parts(), "the part table is kept");
    // A run drops the input's triangles with a repeated index (they carry no edge) and creates
    // none. "Nothing to do" returns the input either as it was (classic) or without those
    // triangles (qem): nothing else changes.
    let collapsed = |m: &Mesh| m.triangles().iter().filter(|t| t[0] == t[1] || t[1] == t[2] || t[0] == t[2]).count();
    let (n, c) = (input.triangles().len(), collapsed(input));
    if r.stop == meshscope::simplify::StopReason::AtOrAboveInput {
        let kept = (out.triangles().len(), collapsed(out));
        assert!(kept == (n, c) || kept == (n - c, 0), "nothing to do, yet {kept:?} from {n} with {c} collapsed");
    } else {
        assert_eq!(collapsed(out), 0, "repeated indices in the output ({c} in the input)");
    }
    assert!(r.max_error_estimate.is_finite() && r.max_error_estimate >= 0.0);
    if qem {
        let slivers = |m: &Mesh| (0..m.triangles().len()).filter(|&t| zero_area(m, t)).count();
        assert!(
            slivers(out) <= slivers(input),
            "zero-area triangles created: {} from {}",
            slivers(out),
            slivers(input)
        );
        assert!(duplicates(out) <= duplicates(input), "duplicate triangles created");
        let (before, after) = (recount(input), recount(out));
        if before.boundary == 0 && before.non_manifold == 0 && before.inconsistent == 0 && before.edges > 0 {
            assert_eq!((after.non_manifold, after.inconsistent), (0, 0), "a closed manifold lost its shape");
            assert!(after.boundary == 0, "a closed manifold was opened: {after:?}");
        }
    } else {
        // Classic collapses to edge midpoints: every vertex stays in the input's box.
        let b = input.bbox();
        for p in out.positions() {
            assert!(p.cmpge(b.min).all() && p.cmple(b.max).all(), "{p} outside the input box");
        }
        let mut last = r.triangles_in;
        for s in &r.stages {
            assert!(s.triangles <= last, "pass {} grew: {} after {last}", s.pass, s.triangles);
            last = s.triangles;
        }
        if let Some(s) = r.stages.last() {
            assert_eq!(s.triangles, r.triangles_out);
        }
    }
}

// ------------------------------------------------------------------------------- bounds

/// The sphere hierarchy's promises: each level a partition of the triangles, each node's
/// sphere holding its triangles' corners.
pub fn check_sphere_tree(m: &Mesh, tree: &SphereTree) {
    let tol = 1e-9 * m.bbox().diagonal() + 1e-12 * magnitude(m.positions());
    for level in 0..=tree.levels() {
        let mut count = vec![0u8; m.triangles().len()];
        for i in level_range(level) {
            let tris = tree.node_triangles(i);
            assert_eq!(tree.node_sphere(i).is_none(), tris.is_empty(), "node {i}: sphere/list mismatch");
            for &t in tris {
                count[t as usize] += 1;
                let s = tree.node_sphere(i).unwrap();
                for p in m.corners(t as usize) {
                    assert!(s.contains(p.as_dvec3(), tol), "node {i}: sphere {s:?} misses {p}");
                }
            }
        }
        assert!(count.iter().all(|&c| c == 1), "level {level} is not a partition");
    }
}

/// The largest coordinate magnitude: the scale rounding errors of positions grow with.
pub fn magnitude(points: &[Vec3]) -> f64 {
    points.iter().map(|p| p.abs().max_element() as f64).fold(0.0, f64::max)
}

/// Separating axes for a closed triangle against a closed box grown by `eps`.
pub fn tri_meets_box(tri: [DVec3; 3], lo: DVec3, hi: DVec3, eps: f64) -> bool {
    let c = (lo + hi) * 0.5;
    let h = (hi - lo) * 0.5 + DVec3::splat(eps);
    let v = tri.map(|p| p - c);
    let e = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let separated = |axis: DVec3| {
        let p = v.map(|q| q.dot(axis));
        let r = h.x * axis.x.abs() + h.y * axis.y.abs() + h.z * axis.z.abs();
        p.iter().cloned().fold(f64::INFINITY, f64::min) > r || p.iter().cloned().fold(f64::NEG_INFINITY, f64::max) < -r
    };
    let mut axes = vec![DVec3::X, DVec3::Y, DVec3::Z, e[0].cross(e[1])];
    for a in [DVec3::X, DVec3::Y, DVec3::Z] {
        axes.extend(e.iter().map(|ed| a.cross(*ed)));
    }
    !axes.into_iter().any(|a| a.length_squared() > 0.0 && separated(a))
}

/// A level tree's promises: every triangle in some leaf, every node's triangles meet its box,
/// children inside their parent and split at the cut, nothing lost on the way down.
pub fn check_level_tree(m: &Mesh, tree: &LevelTree) {
    let levels = tree.levels();
    let eps = 1e-6 * m.bbox().diagonal().max(f64::MIN_POSITIVE);
    assert_eq!(tree.node_count(), (1usize << (levels + 1)) - 1);
    let mut seen = vec![false; m.triangles().len()];
    for i in tree.leaves() {
        for &t in tree.node_triangles(i) {
            seen[t as usize] = true;
        }
    }
    assert!(seen.iter().all(|&s| s), "a triangle is in no leaf");
    let mut stamp = vec![u32::MAX; m.triangles().len()];
    for level in 0..=levels {
        for i in level_range(level) {
            let b = tree.node_box(i);
            let tris = tree.node_triangles(i);
            assert_eq!(b.is_empty(), tris.is_empty(), "node {i}: box/list mismatch");
            for &t in tris {
                let tri = m.corners(t as usize).map(|p| p.as_dvec3());
                assert!(
                    tri_meets_box(tri, b.min.as_dvec3(), b.max.as_dvec3(), eps),
                    "node {i} (level {level}) box {b:?} misses triangle {t} {tri:?}"
                );
            }
            if level == levels {
                continue;
            }
            let (l, r) = (tree.node_box(2 * i + 1), tree.node_box(2 * i + 2));
            for c in [l, r] {
                if !c.is_empty() {
                    assert_eq!(c.intersection(&b), c, "a child of {i} sticks out");
                }
            }
            for &t in tree.node_triangles(2 * i + 1).iter().chain(tree.node_triangles(2 * i + 2)) {
                stamp[t as usize] = i as u32;
            }
            for &t in tris {
                assert_eq!(stamp[t as usize], i as u32, "triangle {t} of node {i} is in neither child");
            }
        }
    }
}
