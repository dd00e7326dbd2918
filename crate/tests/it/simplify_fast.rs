//! The fast engine (`quality: "fast"`) on every file of ../shared/models and on generated
//! meshes: the invariants every simplified mesh keeps, closed stays closed, no non-manifold edge
//! created, targets met, borders, parts, locked vertices and seams held, deterministic.

use glam::Vec3;
use meshscope::mesh::{Mesh, Part};
use meshscope::simplify::{self, stop, Options, Simplified, SimplifyQuality, Target};
use meshscope::testing::models_dir;
use meshscope::topology::Topology;
use meshscope::{MaterialLibraries, Progress};
use std::collections::HashSet;

fn fast(ratio: f64) -> Options {
    Options { quality: SimplifyQuality::Fast, target: Target::ratio(ratio), ..Options::default() }
}

fn run(mesh: &Mesh, options: &Options) -> Simplified {
    simplify::simplify(mesh, options, &mut Progress::none()).unwrap()
}

fn key(t: &[u32; 3]) -> [u32; 3] {
    let mut k = *t;
    k.sort_unstable();
    k
}

fn duplicates(m: &Mesh) -> usize {
    let mut seen = HashSet::new();
    m.triangles().iter().filter(|t| !seen.insert(key(t))).count()
}

fn bits(p: Vec3) -> [u32; 3] {
    p.to_array().map(f32::to_bits)
}

/// Triangles whose corners are collinear or coincide (exact: f32 inputs, products in f64).
fn zero_area(m: &Mesh) -> usize {
    (0..m.triangles().len())
        .filter(|&t| {
            let [a, b, c] = m.corners(t).map(|p| p.as_dvec3());
            (b - a).cross(c - a) == glam::DVec3::ZERO
        })
        .count()
}

/// What every simplified mesh must satisfy (as `simplify.rs`'s `check_output` for qem).
fn check(input: &Mesh, r: &Simplified, what: &str) {
    let out = &r.mesh;
    assert_eq!(r.triangles_out, out.triangles().len(), "{what}");
    assert_eq!(r.vertices_out, out.positions().len(), "{what}");
    assert_eq!(out.parts(), input.parts(), "{what}: the part table is kept");
    let nv = out.positions().len() as u32;
    let mut used = vec![false; nv as usize];
    for tri in out.triangles() {
        assert!(tri.iter().all(|&v| v < nv), "{what}: index out of range");
        assert!(tri[0] != tri[1] && tri[1] != tri[2] && tri[0] != tri[2], "{what}: repeated index");
        tri.iter().for_each(|&v| used[v as usize] = true);
    }
    assert!(zero_area(out) <= zero_area(input), "{what}: zero-area triangles created");
    assert!(used.iter().all(|&u| u), "{what}: unreferenced vertices");
    assert!(duplicates(out) <= duplicates(input), "{what}: duplicate triangles created");
    assert!(r.max_error_estimate.is_finite() && r.max_error_estimate >= 0.0, "{what}");
    assert!(r.curve.windows(2).all(|w| w[1].triangles < w[0].triangles && w[1].error >= w[0].error), "{what}");
}

#[test]
fn every_shared_model_keeps_every_invariant() {
    let Some(dir) = models_dir() else { return };
    let mut names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".obj"))
        .collect();
    names.sort();
    assert!(names.len() >= 10, "{names:?}");
    for name in names {
        let bytes = std::fs::read(dir.join(&name)).unwrap();
        let Ok(loaded) = meshscope::obj::load(&bytes, &MaterialLibraries::default(), &mut Progress::none()) else {
            continue;
        };
        let m = loaded.mesh;
        let before = Topology::of(&m);
        for ratio in [0.5, 0.1, 0.01] {
            let what = format!("{name} at {ratio}");
            let r = run(&m, &fast(ratio));
            check(&m, &r, &what);
            let after = Topology::of(&r.mesh);
            if before.non_manifold_edges == 0 {
                assert_eq!(after.non_manifold_edges, 0, "{what}: non-manifold edges created");
            }
            if before.is_closed() {
                assert!(after.is_closed(), "{what}: {after:?}");
            }
            let want = (ratio * r.triangles_in as f64).round() as usize;
            assert!(r.triangles_out <= want || r.stop == stop::GUARDS || r.stop == stop::AT_OR_ABOVE_INPUT, "{what}");
            if r.stop == stop::TARGET_REACHED {
                assert!(r.triangles_out + (want / 100).max(2) >= want, "{what}: {} for {want}", r.triangles_out);
            }
            let again = run(&m, &fast(ratio));
            assert_eq!(again.mesh.triangles(), r.mesh.triangles(), "{what}: deterministic");
            eprintln!(
                "{what}: {} → {} ({}), estimate {:.4}%",
                r.triangles_in,
                r.triangles_out,
                r.stop,
                100.0 * r.max_error_estimate
            );
        }
    }
}

/// A `w`×`h` grid with deterministic height noise; triangles left of `split` (by centroid x)
/// are part 0, the rest part 1.
fn noisy_grid(w: u32, h: u32, seed: u64, split: Option<f32>) -> Mesh {
    let mut s = seed;
    let mut p = Vec::new();
    for y in 0..h {
        for x in 0..w {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            p.push(Vec3::new(x as f32, y as f32, ((s >> 40) as f32 / (1u64 << 24) as f32) * 0.3));
        }
    }
    let mut t = Vec::new();
    for y in 0..h - 1 {
        for x in 0..w - 1 {
            let v = y * w + x;
            t.push([v, v + 1, v + w + 1]);
            t.push([v, v + w + 1, v + w]);
        }
    }
    let parts: Vec<u32> = t
        .iter()
        .map(|tri| {
            let cx = tri.iter().map(|&v| p[v as usize].x).sum::<f32>() / 3.0;
            u32::from(split.is_some_and(|s| cx > s))
        })
        .collect();
    let names = vec![Part { name: None, color: None }; if split.is_some() { 2 } else { 1 }];
    Mesh::new(p, t, parts, names).unwrap()
}

#[test]
fn borders_slide_along_themselves_lock_when_asked_and_parts_stay_apart() {
    let m = noisy_grid(30, 25, 3, None);
    let on_border = |p: Vec3| p.x == 0.0 || p.y == 0.0 || p.x == 29.0 || p.y == 24.0;
    let border: Vec<Vec3> = m.positions().iter().copied().filter(|&p| on_border(p)).collect();
    let free = run(&m, &fast(0.1));
    check(&m, &free, "free");
    // Border vertices only go along the border: every output vertex on the outline is on it.
    let outline: Vec<Vec3> = free.mesh.positions().iter().copied().filter(|p| p.x <= 0.0 || p.y <= 0.0).collect();
    assert!(outline.iter().all(|&p| on_border(p)), "{outline:?}");
    let out: HashSet<_> = free.mesh.positions().iter().map(|&p| bits(p)).collect();
    assert!(border.iter().any(|&p| !out.contains(&bits(p))), "the free run takes border vertices");
    let locked = run(&m, &Options { lock_border: true, ..fast(0.1) });
    check(&m, &locked, "locked");
    let out: HashSet<_> = locked.mesh.positions().iter().map(|&p| bits(p)).collect();
    assert!(border.iter().all(|&p| out.contains(&bits(p))), "a locked border vertex moved or went");
    // The caller's locked vertices stay.
    let mine: Vec<u32> = (0..m.positions().len() as u32).filter(|v| v % 7 == 3).collect();
    let r = run(&m, &Options { locked_vertices: Some(mine.clone()), ..fast(0.1) });
    let out: HashSet<_> = r.mesh.positions().iter().map(|&p| bits(p)).collect();
    assert!(mine.iter().all(|&v| out.contains(&bits(m.positions()[v as usize]))));
    // Two parts: every triangle stays on its side, both parts stay.
    let m = noisy_grid(30, 20, 7, Some(14.5));
    let r = run(&m, &fast(0.1));
    check(&m, &r, "parts");
    for (t, &part) in r.mesh.triangle_parts().iter().enumerate() {
        let cx = r.mesh.corners(t).iter().map(|p| p.x).sum::<f32>() / 3.0;
        assert!(if part == 0 { cx < 15.0 } else { cx > 14.0 }, "triangle {t} of part {part} at x = {cx}");
    }
    assert!(r.mesh.triangle_parts().contains(&0) && r.mesh.triangle_parts().contains(&1));
}

#[test]
fn a_max_error_target_runs_the_best_engine_and_its_bound_holds() {
    let m = noisy_grid(40, 40, 5, None);
    let o = Options { target: Target { max_error: Some(0.01), ..Target::NONE }, ..fast(1.0) };
    let r = run(&m, &o);
    let d = r.measured_error.expect("a max-error target is measured");
    assert!(d.max <= 0.01, "{d:?}");
    let best = run(&m, &Options { quality: SimplifyQuality::Best, ..o });
    assert_eq!(r.mesh.triangles(), best.mesh.triangles());
}

#[test]
fn cancel_stops_the_fast_engine() {
    let m = noisy_grid(80, 80, 2, None);
    let mut f = |_: meshscope::progress::ProgressStage, _: f64| false;
    let e = simplify::simplify(&m, &fast(0.05), &mut Progress::new(&mut f)).unwrap_err();
    assert_eq!(e, meshscope::error::Error::Cancelled);
}
