//! Bounding volumes and volume: the 2012 box tree, the spheres, the sampled volume, on shapes
//! with closed-form answers and on the shared models (skipped when `../shared/models` is absent,
//! unless CI=true).

use glam::{DVec3, Vec3};
use meshscope::bvh::levels::{level_range, Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::sphere::{self, Sphere, SphereFit, SphereTree};
use meshscope::topology::Topology;
use meshscope::volume::coverage;
use meshscope::volume::sampled::{self, LineQuery};
use meshscope::{Aabb, Mesh, Part, Progress};
use std::sync::atomic::{AtomicU64, Ordering};

// ---------------------------------------------------------------------------------------------
// Shapes

fn mesh(p: Vec<Vec3>, mut t: Vec<[u32; 3]>) -> Mesh {
    // Orient every face outward (all the shapes here are convex around the origin-centred
    // centroid of their points).
    let c = p.iter().map(|q| q.as_dvec3()).sum::<DVec3>() / p.len() as f64;
    for f in &mut t {
        let [a, b, d] = f.map(|v| p[v as usize].as_dvec3());
        if (b - a).cross(d - a).dot((a + b + d) / 3.0 - c) < 0.0 {
            f.swap(1, 2);
        }
    }
    let n = t.len();
    Mesh::new(p, t, vec![0; n], vec![Part { name: None, color: None }]).unwrap()
}

fn unit_cube() -> Mesh {
    meshscope::testing::cube(1.0, Vec3::ZERO)
}

const PHI: f64 = 1.618_033_988_749_895;

/// Regular icosahedron of edge 2: vertices (0, ±1, ±φ) and cyclic permutations.
fn icosahedron() -> Mesh {
    let mut p = Vec::new();
    for s1 in [-1.0, 1.0] {
        for s2 in [-1.0, 1.0] {
            let (a, b) = (s1, s2 * PHI);
            p.push(DVec3::new(0.0, a, b));
            p.push(DVec3::new(a, b, 0.0));
            p.push(DVec3::new(b, 0.0, a));
        }
    }
    let mut t = Vec::new();
    let edge = |i: usize, j: usize| (p[i].distance(p[j]) - 2.0).abs() < 1e-9;
    for i in 0..12 {
        for j in i + 1..12 {
            for k in j + 1..12 {
                if edge(i, j) && edge(j, k) && edge(i, k) {
                    t.push([i as u32, j as u32, k as u32]);
                }
            }
        }
    }
    assert_eq!(t.len(), 20);
    mesh(p.iter().map(|q| q.as_vec3()).collect(), t)
}

/// UV sphere of radius 1: `stacks` bands of latitude, `slices` of longitude, poles at ±z.
fn uv_sphere(stacks: u32, slices: u32) -> Mesh {
    let mut p = vec![Vec3::Z, -Vec3::Z];
    for k in 1..stacks {
        let th = std::f64::consts::PI * k as f64 / stacks as f64;
        for s in 0..slices {
            let ph = std::f64::consts::TAU * s as f64 / slices as f64;
            p.push(DVec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos()).as_vec3());
        }
    }
    let ring = |k: u32, s: u32| 2 + (k - 1) * slices + s % slices;
    let mut t = Vec::new();
    for s in 0..slices {
        t.push([0, ring(1, s), ring(1, s + 1)]);
        t.push([1, ring(stacks - 1, s + 1), ring(stacks - 1, s)]);
        for k in 1..stacks - 1 {
            t.push([ring(k, s), ring(k + 1, s), ring(k + 1, s + 1)]);
            t.push([ring(k, s), ring(k + 1, s + 1), ring(k, s + 1)]);
        }
    }
    mesh(p, t)
}

/// Closed form: the UV sphere is a stack of frusta of regular n-gons (each quad is planar).
fn uv_sphere_volume(stacks: u32, slices: u32) -> f64 {
    let n = slices as f64;
    let area = |r: f64| n / 2.0 * r * r * (std::f64::consts::TAU / n).sin();
    (0..stacks)
        .map(|k| {
            let (t0, t1) = (
                std::f64::consts::PI * k as f64 / stacks as f64,
                std::f64::consts::PI * (k + 1) as f64 / stacks as f64,
            );
            let (a0, a1) = (area(t0.sin()), area(t1.sin()));
            (t0.cos() - t1.cos()) / 3.0 * (a0 + a1 + (a0 * a1).sqrt())
        })
        .sum()
}

fn exact_volume(m: &Mesh) -> f64 {
    meshscope::volume::enclosed_volume(m, &Topology::of(m)).expect("closed shape")
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

// ---------------------------------------------------------------------------------------------
// Closed forms

#[test]
fn closed_forms_cube_icosahedron_uv_sphere() {
    let ico_volume = 5.0 / 12.0 * (3.0 + 5f64.sqrt()) * 8.0;
    let shapes: Vec<(&str, Mesh, f64, f64, f64)> = vec![
        // (name, mesh, volume, minimal radius, bbox volume)
        ("cube", unit_cube(), 1.0, 3f64.sqrt() / 2.0, 1.0),
        ("icosahedron", icosahedron(), ico_volume, (1.0 + PHI * PHI).sqrt(), (2.0 * PHI).powi(3)),
        ("uv sphere", uv_sphere(24, 48), uv_sphere_volume(24, 48), 1.0, 8.0),
    ];
    for (name, m, volume, radius, bbox_volume) in shapes {
        let v = exact_volume(&m);
        assert!(rel(v, volume) < 1e-6, "{name}: volume {v} vs {volume}");
        let pts = sphere::used_points(&m);
        let exact = sphere::minimal(&pts).unwrap();
        let ritter = sphere::ritter(&pts).unwrap();
        assert!(rel(exact.radius, radius) < 1e-6, "{name}: radius {} vs {radius}", exact.radius);
        assert!(exact.center.length() < 1e-6 * radius || name == "cube", "{name}: centre {}", exact.center);
        assert!(exact.radius <= ritter.radius * (1.0 + 1e-9), "{name}: exact larger than Ritter");
        // Box coverage: level 0 is the bbox; level 1 halves are both full, for both fits.
        for split in [Split::Varying, Split::Fixed] {
            for fit in [Fit::Half, Fit::Shrunk] {
                let tree = LevelTree::build(&m, 3, split, fit).unwrap();
                for level in 0..=1 {
                    let c = coverage(tree.level_volume(level), v).unwrap();
                    assert!(rel(c, bbox_volume / volume) < 1e-6, "{name} {split:?} {fit:?} level {level}: {c}");
                }
            }
        }
        // Sphere coverage of level 0: the exact sphere's volume over the model's.
        let st = SphereTree::build(&m, 0, SphereFit::Exact).unwrap();
        let root: Vec<Sphere> = st.level_spheres(0).map(|(_, s)| s).collect();
        let c = coverage(sphere::union_volume(&root, 256).unwrap().volume, v).unwrap();
        let want = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3) / volume;
        assert!(rel(c, want) < 0.005, "{name}: sphere coverage {c} vs {want}");
        // The sampled volume converges.
        let bvh = Bvh::build(&m);
        let side = m.bbox().size().max_element();
        let s = sampled::sampled_volume(&m, &bvh, side / 200.0, &mut Progress::none()).unwrap();
        assert!(rel(s.volume, volume) < 0.01, "{name}: sampled {} vs {volume}", s.volume);
        assert_eq!(s.odd_rows, 0, "{name}");
    }
}

// ---------------------------------------------------------------------------------------------
// Invariants, on any mesh

/// Akenine-Möller's separating-axis triangle/box test, closed, with a tolerance `eps`.
fn tri_overlaps_box(tri: [DVec3; 3], b: &Aabb, eps: f64) -> bool {
    let c = b.center();
    let h = b.size() * 0.5 + DVec3::splat(eps);
    let v = tri.map(|p| p - c);
    let e = [v[1] - v[0], v[2] - v[1], v[0] - v[2]];
    let axes = [DVec3::X, DVec3::Y, DVec3::Z];
    let separated = |axis: DVec3| {
        let p = v.map(|q| q.dot(axis));
        let r = h.x * axis.x.abs() + h.y * axis.y.abs() + h.z * axis.z.abs();
        p.iter().cloned().fold(f64::INFINITY, f64::min) > r || p.iter().cloned().fold(f64::NEG_INFINITY, f64::max) < -r
    };
    for a in axes {
        if separated(a) {
            return false;
        }
        for ed in e {
            let ax = a.cross(ed);
            if ax.length_squared() > 0.0 && separated(ax) {
                return false;
            }
        }
    }
    let n = e[0].cross(e[1]);
    !(n.length_squared() > 0.0 && separated(n))
}

fn check_level_tree(name: &str, m: &Mesh, tree: &LevelTree) {
    let levels = tree.levels();
    let eps = 1e-6 * m.bbox().diagonal();
    assert_eq!(tree.node_count(), (1 << (levels + 1)) - 1);
    // Every triangle is in at least one leaf.
    let mut seen = vec![false; m.triangles().len()];
    for i in tree.leaves() {
        for &t in tree.node_triangles(i) {
            seen[t as usize] = true;
        }
    }
    assert!(seen.iter().all(|&s| s), "{name}: a triangle is in no leaf");
    let mut stamp = vec![u32::MAX; m.triangles().len()];
    for level in 0..=levels {
        for i in level_range(level) {
            let b = tree.node_box(i);
            let tris = tree.node_triangles(i);
            assert_eq!(b.is_empty(), tris.is_empty(), "{name}: node {i} box/list mismatch");
            // Every triangle of a node overlaps its box (independent SAT test).
            for &t in tris {
                let tri = m.corners(t as usize).map(|p| p.as_dvec3());
                assert!(tri_overlaps_box(tri, &b, eps), "{name}: node {i} triangle {t} misses its box");
            }
            if level == levels {
                continue;
            }
            let (l, r) = (tree.node_box(2 * i + 1), tree.node_box(2 * i + 2));
            // Children lie inside their parent and never overlap: at most they touch on the cut.
            for c in [l, r] {
                if !c.is_empty() {
                    assert_eq!(c.intersection(&b), c, "{name}: child of {i} sticks out");
                }
            }
            if let Some((axis, cut)) = tree.node_cut(i) {
                if !l.is_empty() {
                    assert!(l.max[axis] <= cut, "{name}: left child of {i} crosses the cut");
                }
                if !r.is_empty() {
                    assert!(r.min[axis] >= cut, "{name}: right child of {i} crosses the cut");
                }
            } else {
                assert!(l.is_empty() && r.is_empty());
            }
            if !l.is_empty() && !r.is_empty() {
                assert_eq!(l.intersection(&r).volume(), 0.0, "{name}: children of {i} overlap");
            }
            // No triangle is lost on the way down.
            for &t in tree.node_triangles(2 * i + 1).iter().chain(tree.node_triangles(2 * i + 2)) {
                stamp[t as usize] = i as u32;
            }
            for &t in tris {
                assert_eq!(stamp[t as usize], i as u32, "{name}: triangle {t} of node {i} is in neither child");
            }
        }
    }
}

fn check_sphere_tree(name: &str, m: &Mesh, tree: &SphereTree) {
    let tol = 1e-9 * m.bbox().diagonal();
    for level in 0..=tree.levels() {
        let mut count = vec![0u8; m.triangles().len()];
        for i in level_range(level) {
            let tris = tree.node_triangles(i);
            assert_eq!(tree.node_sphere(i).is_none(), tris.is_empty());
            for &t in tris {
                count[t as usize] += 1;
                let s = tree.node_sphere(i).unwrap();
                for p in m.corners(t as usize) {
                    assert!(s.contains(p.as_dvec3(), tol), "{name}: node {i} sphere misses a vertex");
                }
            }
        }
        assert!(count.iter().all(|&c| c == 1), "{name}: level {level} is not a partition");
    }
}

fn check_exact_sphere(name: &str, points: &[Vec3]) {
    let (exact, support) = sphere::minimal_with_support(points).unwrap();
    let ritter = sphere::ritter(points).unwrap();
    let tol = 1e-9 * exact.radius;
    for p in points {
        assert!(exact.contains(p.as_dvec3(), tol), "{name}: exact sphere misses {p}");
    }
    assert!((2..=4).contains(&support.len()), "{name}: support {support:?}");
    for &i in &support {
        let d = points[i].as_dvec3().distance(exact.center);
        assert!((d - exact.radius).abs() <= tol, "{name}: support point {i} not on the surface");
    }
    let on = points.iter().filter(|p| (p.as_dvec3().distance(exact.center) - exact.radius).abs() <= tol).count();
    assert!((2..=4).contains(&on), "{name}: {on} vertices on the surface");
    assert!(exact.radius <= ritter.radius, "{name}: exact {} > Ritter {}", exact.radius, ritter.radius);
}

#[test]
fn invariants_on_synthetic_shapes() {
    for (name, m) in [("cube", unit_cube()), ("icosahedron", icosahedron()), ("uv", uv_sphere(12, 20))] {
        for split in [Split::Varying, Split::Fixed] {
            for fit in [Fit::Half, Fit::Shrunk] {
                check_level_tree(name, &m, &LevelTree::build(&m, 7, split, fit).unwrap());
            }
        }
        for fit in [SphereFit::Ritter, SphereFit::Exact] {
            check_sphere_tree(name, &m, &SphereTree::build(&m, 6, fit).unwrap());
        }
    }
}

#[test]
fn exact_sphere_on_random_clouds() {
    let mut s = 12345u64;
    let mut f = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f32 / (1u64 << 53) as f32
    };
    for n in [5, 50, 5000] {
        let pts: Vec<Vec3> = (0..n).map(|_| Vec3::new(f() * 3.0, f(), f() * 2.0 - 5.0)).collect();
        check_exact_sphere(&format!("cloud {n}"), &pts);
    }
}

// ---------------------------------------------------------------------------------------------
// Shared models

use meshscope::testing::models_dir;

fn load(name: &str) -> Option<Mesh> {
    let dir = models_dir()?;
    let bytes = std::fs::read(dir.join(name)).unwrap();
    Some(meshscope::obj::load(&bytes, &meshscope::MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh)
}

#[test]
fn level_trees_on_models() {
    for name in ["armadillo.obj", "car.obj"] {
        let Some(m) = load(name) else { return };
        for split in [Split::Varying, Split::Fixed] {
            for fit in [Fit::Half, Fit::Shrunk] {
                let tree = LevelTree::build(&m, 7, split, fit).unwrap();
                check_level_tree(&format!("{name} {split:?} {fit:?}"), &m, &tree);
            }
        }
        // Level 12 (on the smaller car only: debug builds are slow): the leaves hold every
        // triangle, and shrunk boxes never cover more than half ones.
        if name != "car.obj" {
            continue;
        }
        let v = exact_volume(&m);
        let half = LevelTree::build(&m, 12, Split::Varying, Fit::Half).unwrap();
        let shrunk = LevelTree::build(&m, 12, Split::Varying, Fit::Shrunk).unwrap();
        let mut seen = vec![false; m.triangles().len()];
        for i in shrunk.leaves() {
            for &t in shrunk.node_triangles(i) {
                seen[t as usize] = true;
            }
        }
        assert!(seen.iter().all(|&s| s), "{name}: level 12 loses a triangle");
        for level in 0..=12 {
            let cover = |t: &LevelTree, l: u32| coverage(t.level_volume(l), v).unwrap();
            assert!(cover(&shrunk, level) <= cover(&half, level) * (1.0 + 1e-9), "{name} level {level}");
        }
        assert!(coverage(shrunk.level_volume(12), v) < coverage(shrunk.level_volume(0), v));
    }
}

#[test]
fn spheres_on_models() {
    for name in ["armadillo.obj", "car.obj"] {
        let Some(m) = load(name) else { return };
        let pts = sphere::used_points(&m);
        check_exact_sphere(name, &pts);
        let b = sphere::bounding_spheres(&m).unwrap();
        assert!(
            b.ritter_excess_percent >= 0.0 && b.ritter_excess_percent < 25.0,
            "{name}: {}",
            b.ritter_excess_percent
        );
        for fit in [SphereFit::Ritter, SphereFit::Exact] {
            check_sphere_tree(name, &m, &SphereTree::build(&m, 6, fit).unwrap());
        }
    }
}

// Atomic: the rows may run on several threads (`par`).
struct Counting<'a>(&'a Bvh, AtomicU64);
impl LineQuery for Counting<'_> {
    fn line_crossings(&self, mesh: &Mesh, origin: DVec3, dir: DVec3, out: &mut Vec<(f64, u32)>) {
        self.1.fetch_add(1, Ordering::Relaxed);
        self.0.line_crossings(mesh, origin, dir, out)
    }
}

#[test]
fn sampled_volume_converges_on_armadillo() {
    let Some(m) = load("armadillo.obj") else { return };
    let exact = exact_volume(&m);
    assert!(rel(exact, 0.232378) < 1e-5, "{exact}");
    let bvh = Bvh::build(&m);
    let counter = Counting(&bvh, AtomicU64::new(0));
    let side = m.bbox().size().max_element();
    let steps = [side / 32.0, side / 64.0, side / 128.0];
    let series = sampled::convergence(&m, &counter, &steps, &mut Progress::none()).unwrap();
    let rows: u64 = series.iter().map(|s| s.rows).sum();
    let points: u64 = series.iter().map(|s| s.points).sum();
    assert_eq!(counter.1.load(Ordering::Relaxed), rows, "one line query per row");
    assert!(points > 100 * rows);
    for s in &series {
        assert!(s.parity_valid && s.warning.is_none());
        assert_eq!(s.odd_rows, 0);
        assert_eq!(s.line_queries, s.rows);
    }
    let fine = series.last().unwrap();
    assert!(rel(fine.volume, 0.232378) < 0.01, "sampled {} at step {}", fine.volume, fine.step);
    // It converges: the finest is the closest.
    assert!(rel(fine.volume, exact) <= rel(series[0].volume, exact));
}

#[test]
fn sampled_volume_of_car_parts_and_open_bunny() {
    if let Some(m) = load("car.obj") {
        let bvh = Bvh::build(&m);
        let side = m.bbox().size().max_element();
        let s = sampled::sampled_volume(&m, &bvh, side / 200.0, &mut Progress::none()).unwrap();
        assert!(rel(s.volume, exact_volume(&m)) < 0.02, "car sampled {} vs {}", s.volume, exact_volume(&m));
        assert_eq!(s.odd_rows, 0);
    }
    if let Some(m) = load("stanford-bunny.obj") {
        let bvh = Bvh::build(&m);
        let side = m.bbox().size().max_element();
        let s = sampled::sampled_volume(&m, &bvh, side / 50.0, &mut Progress::none()).unwrap();
        assert!(!s.parity_valid && s.warning.is_some());
    }
}
