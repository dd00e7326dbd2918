//! Simplification over real models (../shared/models) and generated random meshes: the output
//! invariants, topology kept by qem, parts kept apart, locked borders, targets and their
//! limits, and the classic passes. Real-model tests skip (and say so) when the shared folder is
//! absent, unless CI=true, where a missing folder is a failure.

use glam::{DVec3, Vec3};
use meshscope::mesh::{Mesh, Part};
use meshscope::simplify::{self, classic_pass, stop, Method, Options, Simplified, Target};
use meshscope::topology::Topology;
use meshscope::{MaterialLibraries, Progress};
use std::collections::HashSet;

use meshscope::testing::models_dir;

fn load(name: &str) -> Option<Mesh> {
    let dir = models_dir()?;
    let bytes = std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
    Some(meshscope::obj::load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh)
}

fn qem(ratio: f64) -> Options {
    Options { target: Target { ratio: Some(ratio), ..Target::default() }, ..Options::default() }
}

fn run(mesh: &Mesh, options: &Options) -> Simplified {
    simplify::simplify(mesh, options, &mut Progress::none()).unwrap()
}

/// Sorted vertex triple: the same triangle whatever its orientation or rotation.
fn key(t: &[u32; 3]) -> [u32; 3] {
    let mut k = *t;
    k.sort_unstable();
    k
}

fn duplicates(m: &Mesh) -> usize {
    let mut seen = HashSet::new();
    m.triangles().iter().filter(|t| !seen.insert(key(t))).count()
}

/// Triangles whose corners are collinear or coincide, in f64 from the f32 output (exact enough:
/// f32 inputs, products in f64).
fn zero_area(m: &Mesh) -> usize {
    (0..m.triangles().len())
        .filter(|&t| {
            let [a, b, c] = m.corners(t).map(|p| p.as_dvec3());
            (b - a).cross(c - a) == DVec3::ZERO
        })
        .count()
}

/// What every simplified mesh must satisfy.
fn check_output(input: &Mesh, r: &Simplified, qem: bool) {
    assert_eq!(r.triangles_out, r.mesh.triangles().len());
    assert_eq!(r.triangles_in, input.triangles().len());
    assert_eq!(r.vertices_out, r.mesh.positions().len());
    check_mesh(input, &r.mesh, qem);
}

fn check_mesh(input: &Mesh, out: &Mesh, qem: bool) {
    let nv = out.positions().len() as u32;
    assert_eq!(out.parts(), input.parts(), "the part table is kept");
    assert_eq!(out.triangle_parts().len(), out.triangles().len());
    let mut used = vec![false; nv as usize];
    for t in out.triangles() {
        assert!(t.iter().all(|&v| v < nv), "index out of range in {t:?}");
        assert!(t[0] != t[1] && t[1] != t[2] && t[0] != t[2], "repeated index in {t:?}");
        t.iter().for_each(|&v| used[v as usize] = true);
    }
    assert!(used.iter().all(|&u| u), "unreferenced vertices were not dropped");
    if qem {
        assert_eq!(zero_area(out), 0, "zero-area triangles");
        assert!(duplicates(out) <= duplicates(input), "duplicate triangles created");
    }
}

/// The count a ratio target asks for, met from below within 1%.
fn assert_target(r: &Simplified, ratio: f64) {
    let want = (ratio * r.triangles_in as f64).round() as usize;
    let slack = (want / 100).max(2);
    assert_eq!(r.stop, stop::TARGET_REACHED);
    assert!(r.triangles_out <= want && r.triangles_out + slack >= want, "{} for a target of {want}", r.triangles_out);
}

// ---------------------------------------------------------------- generated meshes

/// A small deterministic generator (no dev-dependency needed).
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

fn one_part(p: Vec<Vec3>, t: Vec<[u32; 3]>) -> Mesh {
    let n = t.len();
    Mesh::new(p, t, vec![0; n], vec![Part { name: None, color: None }]).unwrap()
}

/// A closed, manifold torus (genus 1) of `nu`×`nv` quads with random radial noise.
fn noisy_torus(nu: u32, nv: u32, seed: u64) -> Mesh {
    let mut rng = Lcg(seed);
    let mut p = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            let (u, v) = (i as f32 / nu as f32 * std::f32::consts::TAU, j as f32 / nv as f32 * std::f32::consts::TAU);
            let r = 1.0 + 0.1 * (rng.next() - 0.5);
            p.push(Vec3::new((3.0 + r * v.cos()) * u.cos(), (3.0 + r * v.cos()) * u.sin(), r * v.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut t = Vec::new();
    for i in 0..nu {
        for j in 0..nv {
            t.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            t.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    one_part(p, t)
}

/// An open, manifold height field of `w`×`h` vertices; triangles left of `split` (by
/// centroid) are part 0, the others part 1 (when `split` is given).
fn noisy_grid(w: u32, h: u32, seed: u64, split: Option<f32>) -> Mesh {
    let mut rng = Lcg(seed);
    let mut p = Vec::new();
    for y in 0..h {
        for x in 0..w {
            let z = 0.3 * ((x as f32 * 0.4).sin() + (y as f32 * 0.3).cos()) + 0.05 * rng.next();
            p.push(Vec3::new(x as f32, y as f32, z));
        }
    }
    let mut t = Vec::new();
    for y in 0..h - 1 {
        for x in 0..w - 1 {
            let i = y * w + x;
            t.push([i, i + 1, i + w + 1]);
            t.push([i, i + w + 1, i + w]);
        }
    }
    let parts: Vec<u32> = t
        .iter()
        .map(|tri| {
            let cx = tri.iter().map(|&v| p[v as usize].x).sum::<f32>() / 3.0;
            split.is_some_and(|s| cx > s) as u32
        })
        .collect();
    let names = vec![Part { name: Some("left".into()), color: None }, Part { name: Some("right".into()), color: None }];
    Mesh::new(p, t, parts, names).unwrap()
}

#[test]
fn random_closed_meshes_stay_closed_and_meet_their_target() {
    for seed in 1..=4 {
        let m = noisy_torus(40 + seed as u32 * 3, 24, seed);
        for ratio in [0.5, 0.1, 0.02] {
            let r = run(&m, &qem(ratio));
            check_output(&m, &r, true);
            assert_target(&r, ratio);
            let topo = Topology::of(&r.mesh);
            assert!(topo.is_closed(), "seed {seed} ratio {ratio}: {topo:?}");
            assert_eq!(topo.inconsistent_edges, 0, "orientation kept");
            // Genus 1: V − E + F = 0.
            let (v, e, f) = (r.mesh.positions().len() as i64, topo.edges as i64, r.mesh.triangles().len() as i64);
            assert_eq!(v - e + f, 0, "seed {seed} ratio {ratio}: Euler characteristic changed");
        }
    }
}

#[test]
fn random_open_meshes_keep_their_border_when_locked() {
    for seed in 1..=3 {
        let m = noisy_grid(30, 25, seed, None);
        let border: Vec<Vec3> =
            m.positions().iter().copied().filter(|p| p.x == 0.0 || p.y == 0.0 || p.x == 29.0 || p.y == 24.0).collect();
        let locked = run(&m, &Options { lock_border: true, ..qem(0.1) });
        check_output(&m, &locked, true);
        let out: HashSet<[u32; 3]> = locked.mesh.positions().iter().map(|p| p.to_array().map(f32::to_bits)).collect();
        for p in &border {
            assert!(
                out.contains(&p.to_array().map(f32::to_bits)),
                "seed {seed}: locked border vertex {p} moved or went"
            );
        }
        // The same target without the lock does take border vertices (so the check can fail).
        let free = run(&m, &qem(0.1));
        check_output(&m, &free, true);
        let out: HashSet<[u32; 3]> = free.mesh.positions().iter().map(|p| p.to_array().map(f32::to_bits)).collect();
        assert!(border.iter().any(|p| !out.contains(&p.to_array().map(f32::to_bits))));
        assert_eq!(Topology::of(&free.mesh).non_manifold_edges, 0);
    }
}

#[test]
fn parts_never_merge_across_their_border() {
    // Part 0 left of x = 14.5 by centroid, part 1 right of it: the cut zig-zags along the
    // diagonals and horizontals of column 14, so every shared vertex has x = 14 or 15.
    let m = noisy_grid(30, 20, 7, Some(14.5));
    let shared_x = |mesh: &Mesh| -> Vec<f32> {
        let mut part_of = vec![u32::MAX; mesh.positions().len()];
        let mut shared = vec![false; mesh.positions().len()];
        for (t, tri) in mesh.triangles().iter().enumerate() {
            for &v in tri {
                let p = mesh.triangle_parts()[t];
                if part_of[v as usize] == u32::MAX {
                    part_of[v as usize] = p;
                } else if part_of[v as usize] != p {
                    shared[v as usize] = true;
                }
            }
        }
        (0..shared.len()).filter(|&v| shared[v]).map(|v| mesh.positions()[v].x).collect()
    };
    let before = shared_x(&m);
    assert!(!before.is_empty() && before.iter().all(|&x| x == 14.0 || x == 15.0), "{before:?}");
    let r = run(&m, &qem(0.1));
    check_output(&m, &r, true);
    assert_target(&r, 0.1);
    let after = shared_x(&r.mesh);
    assert!(!after.is_empty());
    for x in after {
        assert!((14.0..=15.0).contains(&x), "a part-border vertex left the border: x = {x}");
    }
    // Every triangle stays on its part's side.
    for (t, &part) in r.mesh.triangle_parts().iter().enumerate() {
        let cx = r.mesh.corners(t).iter().map(|p| p.x).sum::<f32>() / 3.0;
        assert!(if part == 0 { cx < 15.0 } else { cx > 14.0 }, "triangle {t} of part {part} at x = {cx}");
    }
    assert!(r.mesh.triangle_parts().contains(&0) && r.mesh.triangle_parts().contains(&1), "a part vanished");
}

#[test]
fn impossible_targets_say_why() {
    let m = noisy_torus(30, 16, 9);
    let n = m.triangles().len();
    // 0 triangles: the guards stop it, with a valid mesh left.
    let zero = run(&m, &Options { target: Target { triangles: Some(0), ..Target::NONE }, ..Options::default() });
    assert_eq!(zero.stop, stop::GUARDS);
    assert!(zero.triangles_out > 0 && zero.triangles_out < n / 10);
    check_output(&m, &zero, true);
    assert!(Topology::of(&zero.mesh).is_closed());
    // More than the input: nothing to do, the input back.
    let more = run(&m, &Options { target: Target { triangles: Some(n + 10), ..Target::NONE }, ..Options::default() });
    assert_eq!(more.stop, stop::AT_OR_ABOVE_INPUT);
    assert_eq!(more.triangles_out, n);
    assert_eq!(more.mesh.triangles(), m.triangles());
    // A tiny max error: stops early, within it.
    let tight = run(&m, &Options { target: Target { max_error: Some(1e-4), ..Target::NONE }, ..Options::default() });
    assert_eq!(tight.stop, stop::MAX_ERROR_REACHED);
    assert!(tight.max_error_estimate <= 1e-4 && tight.triangles_out > n / 2, "{} left", tight.triangles_out);
    // Ratio and max error together: the first reached stops.
    let both = run(
        &m,
        &Options { target: Target { ratio: Some(0.5), max_error: Some(1.0), ..Target::NONE }, ..Options::default() },
    );
    assert_target(&both, 0.5);
}

// ---------------------------------------------------------------- real models

#[test]
fn qem_on_real_models_keeps_every_invariant() {
    for name in [
        "armadillo.obj",
        "fandisk.obj",
        "spot.obj",
        "car.obj",
        "teapot.obj",
        "stanford-bunny.obj",
        "car-infiniti-q50.obj",
    ] {
        let Some(m) = load(name) else { return };
        let before = Topology::of(&m);
        for ratio in [0.1, 0.01] {
            let r = run(&m, &qem(ratio));
            check_output(&m, &r, true);
            let after = Topology::of(&r.mesh);
            if before.non_manifold_edges == 0 {
                assert_eq!(after.non_manifold_edges, 0, "{name} at {ratio}: non-manifold edges created");
            }
            if before.is_closed() {
                assert!(after.is_closed(), "{name} at {ratio}: {after:?}");
            }
            if ratio == 0.1 && before.non_manifold_edges == 0 {
                assert_target(&r, ratio);
            }
            assert!(r.max_error_estimate.is_finite() && r.max_error_estimate >= 0.0);
            eprintln!(
                "{name} at {ratio}: {} → {} ({}), error estimate {:.4}%",
                r.triangles_in,
                r.triangles_out,
                r.stop,
                100.0 * r.max_error_estimate
            );
        }
    }
}

#[test]
fn car_parts_stay_closed_and_apart() {
    let Some(m) = load("car.obj") else { return };
    let r = run(&m, &qem(0.1));
    check_output(&m, &r, true);
    for part in 0..m.parts().len() as u32 {
        let keep: Vec<[u32; 3]> = (0..r.mesh.triangles().len())
            .filter(|&t| r.mesh.triangle_parts()[t] == part)
            .map(|t| r.mesh.triangles()[t])
            .collect();
        let input = m.triangle_parts().iter().filter(|&&p| p == part).count();
        if input == 0 {
            continue;
        }
        assert!(!keep.is_empty(), "part {part} vanished");
        let sub = one_part(r.mesh.positions().to_vec(), keep);
        assert!(Topology::of(&sub).is_closed(), "part {part} is no longer closed on its own");
    }
}

#[test]
fn locked_border_of_the_bunny_is_unchanged() {
    let Some(m) = load("stanford-bunny.obj") else { return };
    // Boundary vertices: on an edge with one triangle.
    let mut count = std::collections::HashMap::new();
    for t in m.triangles() {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            *count.entry((a.min(b), a.max(b))).or_insert(0) += 1;
        }
    }
    let border: HashSet<[u32; 3]> = count
        .iter()
        .filter(|(_, &c)| c == 1)
        .flat_map(|(&(a, b), _)| [a, b])
        .map(|v| m.positions()[v as usize].to_array().map(f32::to_bits))
        .collect();
    assert!(border.len() > 100);
    let r = run(&m, &Options { lock_border: true, ..qem(0.1) });
    check_output(&m, &r, true);
    assert_target(&r, 0.1);
    let out: HashSet<[u32; 3]> = r.mesh.positions().iter().map(|p| p.to_array().map(f32::to_bits)).collect();
    assert!(border.is_subset(&out), "{} locked border vertices moved or went", border.difference(&out).count());
}

#[test]
fn five_classic_passes_on_the_armadillo_fall() {
    for name in ["armadillo.obj", "car.obj"] {
        let Some(m) = load(name) else { return };
        let n = m.triangles().len();
        let mut current = m.clone();
        let mut last = n;
        eprintln!("{name}: {n} triangles");
        for pass in 1..=5 {
            let (next, stage) = classic_pass(&current);
            assert_eq!(stage.triangles, next.triangles().len());
            assert!(stage.triangles < last, "{name} pass {pass}: {} after {last}", stage.triangles);
            // Each pass removes at most one vertex per triangle walked, at least something.
            assert!(stage.triangles * 4 >= last, "{name} pass {pass}: more than 3/4 gone at once");
            check_mesh(&current, &next, false);
            eprintln!(
                "  pass {pass}: {} ({:.1}%), folds {}, non-manifold edges created {}",
                stage.triangles,
                100.0 * stage.triangles as f64 / n as f64,
                stage.folds,
                stage.non_manifold_created
            );
            last = stage.triangles;
            current = next;
        }
        // The same through `simplify` with passes: 5 stages, numbered, same counts.
        let r = run(&m, &Options { method: Method::Classic, passes: Some(5), ..Options::default() });
        assert_eq!(r.stages.len(), 5);
        assert_eq!(r.stages.iter().map(|s| s.pass).collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
        assert_eq!(r.triangles_out, last);
        assert_eq!(r.stop, stop::PASSES_DONE);
    }
}

#[test]
fn classic_runs_passes_until_the_ratio() {
    let Some(m) = load("armadillo.obj") else { return };
    let r = run(&m, &Options { method: Method::Classic, ..qem(0.2) });
    check_output(&m, &r, false);
    assert_eq!(r.stop, stop::TARGET_REACHED);
    assert!(r.triangles_out <= m.triangles().len() / 5);
    let before_last = r.stages[r.stages.len() - 2].triangles;
    assert!(before_last > m.triangles().len() / 5, "one pass too many");
    assert_eq!(r.max_error_estimate, 0.0);
}

#[test]
fn qem_is_deterministic_and_max_error_is_a_bound_on_the_measured_distance() {
    let m = noisy_torus(40, 24, 7);
    let a = run(&m, &qem(0.2));
    let b = run(&m, &qem(0.2));
    assert_eq!(a.mesh.triangles(), b.mesh.triangles());
    assert_eq!(a.mesh.positions(), b.mesh.positions());
    // Asked for the distance the ratio run reached, the result is measured within it (QEM's
    // estimate of that run is well under it: a bound on the estimate would not be one).
    let da = measured(&m, &a.mesh);
    assert!(a.max_error_estimate < da.max, "{} vs {}", a.max_error_estimate, da.max);
    let mut left = 0;
    for bound in [da.max, da.max / 3.0] {
        let o = Options { target: Target { max_error: Some(bound), ..Target::NONE }, ..Options::default() };
        let e = run(&m, &o);
        check_output(&m, &e, true);
        let reported = e.measured_error.expect("a max-error target is measured");
        assert_eq!(measured(&m, &e.mesh), reported, "the engine's figure is the report's measure");
        assert!(reported.max <= bound, "{} over {bound}", reported.max);
        // It simplifies as far as the bound lets it: about as far as the ratio run at that
        // distance, further than at a third of it.
        assert!(
            e.triangles_out > left && e.triangles_out < m.triangles().len(),
            "bound {bound}: {} left",
            e.triangles_out
        );
        if left == 0 {
            assert!(e.triangles_out < 2 * a.triangles_out, "{} vs {}", e.triangles_out, a.triangles_out);
        }
        left = e.triangles_out;
    }
}

/// The report's measure (`distance_samples`: the larger triangle count within the sampling
/// limits), with fresh trees.
fn measured(a: &Mesh, b: &Mesh) -> meshscope::distance::Distance {
    use meshscope::bvh::Bvh;
    let s = meshscope::schema::DEFAULTS.sampling;
    let samples = a.triangles().len().max(b.triangles().len()).clamp(s.distance_samples_min, s.distance_samples_max);
    meshscope::distance::surface_distance(a, &Bvh::build(a), b, &Bvh::build(b), samples)
}

#[test]
fn max_error_holds_on_a_cad_part_and_a_scan() {
    // Before measuring, 0.1% / 0.3% asked gave 0.29% / 0.96% on the 100k scan, up to 5.8× on
    // fandisk. The result must also simplify: well under half the triangles at either bound.
    for name in ["fandisk.obj", "armadillo-100k.obj"] {
        let Some(m) = load(name) else { return };
        for bound in [0.001, 0.003] {
            let o = Options { target: Target { max_error: Some(bound), ..Target::NONE }, ..Options::default() };
            let r = run(&m, &o);
            check_output(&m, &r, true);
            assert_eq!(r.stop, stop::MAX_ERROR_REACHED);
            let d = r.measured_error.unwrap();
            assert!(d.max <= bound, "{name} at {bound}: measured {}", d.max);
            assert_eq!(measured(&m, &r.mesh), d, "{name}: the report's measure");
            assert!(r.triangles_out < m.triangles().len() / 2, "{name} at {bound}: {} left", r.triangles_out);
            if name == "fandisk.obj" {
                let abs = Options {
                    target: Target { max_error_absolute: Some(bound * m.bbox().diagonal()), ..Target::NONE },
                    ..Options::default()
                };
                assert_eq!(run(&m, &abs).mesh.triangles(), r.mesh.triangles(), "absolute = relative × diagonal");
            }
        }
    }
}

#[test]
fn batched_passes_on_a_large_torus_keep_every_invariant_and_are_deterministic() {
    // Large enough that the batched passes do most of the work (down to 2× the target).
    let m = noisy_torus(200, 100, 3);
    for ratio in [0.1, 0.01] {
        let r = run(&m, &qem(ratio));
        check_output(&m, &r, true);
        assert_target(&r, ratio);
        let topo = Topology::of(&r.mesh);
        assert!(topo.is_closed(), "ratio {ratio}: {topo:?}");
        assert_eq!(topo.inconsistent_edges, 0, "orientation kept");
        let (v, e, f) = (r.mesh.positions().len() as i64, topo.edges as i64, r.mesh.triangles().len() as i64);
        assert_eq!(v - e + f, 0, "ratio {ratio}: Euler characteristic changed");
        let again = run(&m, &qem(ratio));
        assert_eq!(r.mesh.triangles(), again.mesh.triangles());
        assert_eq!(r.mesh.positions(), again.mesh.positions());
        assert_eq!(r.max_error_estimate, again.max_error_estimate);
    }
}

#[test]
fn armadillo_100k_meets_its_targets_deterministically() {
    let Some(m) = load("armadillo-100k.obj") else { return };
    for ratio in [0.1, 0.01] {
        let r = run(&m, &qem(ratio));
        check_output(&m, &r, true);
        assert_target(&r, ratio);
        assert!(Topology::of(&r.mesh).is_closed() || !Topology::of(&m).is_closed());
        let again = run(&m, &qem(ratio));
        assert_eq!(r.mesh.triangles(), again.mesh.triangles());
        assert_eq!(r.mesh.positions(), again.mesh.positions());
    }
}

#[test]
fn scale_and_offset_change_nothing_but_the_units() {
    // Costs used to be ordered as f32 in model units: at 1e9 scale they overflowed to infinity
    // (and at 1e-9 underflowed to 0), so every edge tied. Normalised, a power-of-two scale
    // leaves the result identical; 1e9, and an offset (which rounds the f32 input), give the
    // same count and about the same error.
    let m = noisy_torus(48, 24, 5);
    let moved = |m: &Mesh, s: f32, d: f32| {
        let p = m.positions().iter().map(|p| *p * s + Vec3::splat(d)).collect();
        Mesh::new(p, m.triangles().to_vec(), m.triangle_parts().to_vec(), m.parts().to_vec()).unwrap()
    };
    let base = run(&m, &qem(0.1));
    for (s, d) in [(2f32.powi(30), 0.0), (2f32.powi(-30), 0.0)] {
        let r = run(&moved(&m, s, d), &qem(0.1));
        assert_eq!(r.mesh.triangles(), base.mesh.triangles(), "scale {s} offset {d}");
        assert_eq!(r.max_error_estimate, base.max_error_estimate);
    }
    for (s, d) in [(1e9f32, 0.0), (1e-9, 0.0), (1e9, 3e9), (2f32.powi(30), 2f32.powi(33))] {
        let big = moved(&m, s, d);
        let r = run(&big, &qem(0.1));
        check_output(&big, &r, true);
        assert_target(&r, 0.1);
        assert!(r.mesh.positions().iter().all(|p| p.is_finite()));
        let rel = r.max_error_estimate / base.max_error_estimate;
        assert!(
            (0.9..1.1).contains(&rel),
            "scale {s}: error estimate {} vs {}",
            r.max_error_estimate,
            base.max_error_estimate
        );
    }
}

/// A flat `n`×`n` quad grid in z = 0 as OBJ text, with `vn 0 0 1` on every corner and UVs in
/// two charts split at x = n/2 (a seam): the left half maps (x, y) → (x, y) / n, the right half
/// (x, y) → (x / n + 1, y / n), so every corner's UV is a known linear function of its position
/// and chart.
fn seamed_grid_obj(n: usize) -> String {
    let mut s = String::from("vn 0 0 1\n");
    for y in 0..=n {
        for x in 0..=n {
            s += &format!("v {x} {y} 0\n");
        }
    }
    // vt per (x, y, chart): chart 0 for x ≤ n/2, chart 1 for x ≥ n/2.
    let h = n / 2;
    let vt = |x: usize, y: usize, c: usize| {
        if c == 0 {
            y * (h + 1) + x
        } else {
            (n + 1) * (h + 1) + y * (n - h + 1) + (x - h)
        }
    };
    for y in 0..=n {
        for x in 0..=h {
            s += &format!("vt {} {}\n", x as f64 / n as f64, y as f64 / n as f64);
        }
    }
    for y in 0..=n {
        for x in h..=n {
            s += &format!("vt {} {}\n", x as f64 / n as f64 + 1.0, y as f64 / n as f64);
        }
    }
    let v = |x: usize, y: usize| y * (n + 1) + x + 1;
    for y in 0..n {
        for x in 0..n {
            let c = usize::from(x >= h);
            let corner = |x: usize, y: usize| format!("{}/{}/1", v(x, y), vt(x, y, c) + 1);
            s += &format!("f {} {} {}\n", corner(x, y), corner(x + 1, y), corner(x + 1, y + 1));
            s += &format!("f {} {} {}\n", corner(x, y), corner(x + 1, y + 1), corner(x, y + 1));
        }
    }
    s
}

fn obj_mesh(text: &str) -> Mesh {
    meshscope::obj::load(text.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh
}

#[test]
fn uvs_and_normals_survive_simplify_interpolated_with_the_seam_kept() {
    let n = 24;
    let m = obj_mesh(&seamed_grid_obj(n));
    assert!(m.uvs().is_some() && m.file_normals().is_some());
    let h = (n / 2) as f32;
    // Permissive collapses cross the seam (a triangle then spans both charts): it only has to
    // simplify at least as far and still carry the attributes.
    let loose = run(&m, &Options { permissive: true, ..qem(0.05) });
    check_output(&m, &loose, true);
    assert!(loose.mesh.uvs().is_some() && loose.mesh.file_normals().is_some());
    assert!(loose.triangles_out <= run(&m, &qem(0.05)).triangles_out);
    {
        let r = run(&m, &qem(0.25));
        check_output(&m, &r, true);
        assert!(r.triangles_out < m.triangles().len() / 2, "{} left", r.triangles_out);
        let uv = r.mesh.uvs().expect("UVs kept");
        let nr = r.mesh.file_normals().expect("normals kept");
        for t in 0..r.mesh.triangles().len() {
            let p = r.mesh.corners(t);
            let (u, w) = (uv.triangle(t), nr.triangle(t));
            // The triangle's chart, from its centroid (a triangle never straddles the seam).
            let right = (p[0].x + p[1].x + p[2].x) / 3.0 > h;
            for k in 0..3 {
                assert_eq!(w[k], [0.0, 0.0, 1.0], "normal of corner {k} of {t}");
                let want = [p[k].x / n as f32 + if right { 1.0 } else { 0.0 }, p[k].y / n as f32];
                let off = (u[k][0] - want[0]).abs().max((u[k][1] - want[1]).abs());
                assert!(off < 1e-5, "corner {k} of {t} at {:?} has {:?}, want {want:?}", p[k], u[k]);
            }
        }
        {
            // The seam stays a line from end to end (its vertices slide along it only), and no
            // triangle crosses it.
            let on_seam: Vec<f32> = r.mesh.positions().iter().filter(|p| p.x == h).map(|p| p.y).collect();
            assert!(on_seam.contains(&0.0) && on_seam.contains(&(n as f32)), "the seam's ends: {on_seam:?}");
            assert!(on_seam.len() < n + 1, "the seam simplifies too: {on_seam:?}");
            assert!(r.mesh.triangles().iter().all(|t| {
                let xs = t.map(|v| r.mesh.positions()[v as usize].x);
                xs.iter().all(|&x| x <= h) || xs.iter().all(|&x| x >= h)
            }));
        }
    }
    // The exported OBJ carries them, and reads back with them.
    let r = run(&m, &qem(0.25));
    let text = meshscope::export::to_obj(&r.mesh, "grid", None);
    assert!(text.lines().any(|l| l.starts_with("vt ")) && text.lines().any(|l| l.starts_with("vn ")));
    let back = obj_mesh(&text);
    assert_eq!(back.triangles().len(), r.triangles_out);
    assert_eq!(back.uvs().unwrap().triangle(0), r.mesh.uvs().unwrap().triangle(0));
}

#[test]
fn spot_keeps_its_uvs_through_simplify() {
    let Some(m) = load("spot.obj") else { return };
    let r = run(&m, &qem(0.25));
    check_output(&m, &r, true);
    let uv = r.mesh.uvs().expect("spot's UVs kept");
    assert_eq!(uv.index.len(), r.triangles_out);
    // Interpolated values stay inside the file's own UV box.
    let (lo, hi) = m.uvs().unwrap().values.iter().fold(([f32::MAX; 2], [f32::MIN; 2]), |(lo, hi), v| {
        ([lo[0].min(v[0]), lo[1].min(v[1])], [hi[0].max(v[0]), hi[1].max(v[1])])
    });
    assert!(uv.values.iter().all(|v| (0..2).all(|i| v[i] >= lo[i] && v[i] <= hi[i])), "UVs leave {lo:?}..{hi:?}");
    assert!(r.mesh.file_normals().is_some() == m.file_normals().is_some());
}
