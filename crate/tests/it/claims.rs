//! The README's measured figures, pinned: each test fails when the claim it names stops being
//! true, not merely when a number stops being finite. When a change improves a figure, the
//! README and the pin move together. Skips without `../shared/models` (fails under CI=true).

use glam::{DMat3, DMat4, DVec3, Vec3};
use meshscope::align::principal_frame;
use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::collide::transformed_copy;
use meshscope::distance::surface_distance;
use meshscope::simplify::{simplify, Method, Options, Target};
use meshscope::sphere::{bounding_spheres, union_volume, SphereFit, SphereTree};
use meshscope::testing::{load_model, single_part};
use meshscope::volume::coverage;
use meshscope::{Mesh, Progress};

/// Within half a unit of the last digit the README prints.
fn printed(got: f64, want: f64, unit: f64) -> bool {
    (got - want).abs() <= 0.5 * unit + 1e-12
}

/// "armadillo | 10% | … | max 0.570 | mean 0.072" (0.082 before the fit to the input,
/// `simplify/relax.rs`, 0.077 with its 30° smooth-ring limit; two-sided distance, % of the diagonal, with
/// the 25,000 samples the simplify report uses for this model). Within 5%: the sampling is
/// seeded, so only a change to the simplifier moves these.
#[test]
fn qem_error_on_the_armadillo_at_10_percent_is_the_readme_figure() {
    let Some(m) = load_model("armadillo.obj") else { return };
    let o =
        Options { method: Method::Qem, target: Target { ratio: Some(0.1), ..Target::default() }, ..Options::default() };
    let r = simplify(&m, &o, &mut Progress::none()).unwrap();
    let d = surface_distance(&m, &Bvh::build(&m), &r.mesh, &Bvh::build(&r.mesh), 25_000);
    let (max, mean) = (100.0 * d.max, 100.0 * d.mean);
    eprintln!("armadillo qem 10%: max {max:.4}% mean {mean:.4}%");
    assert!((max / 0.570 - 1.0).abs() < 0.05, "max {max:.4}% of the diagonal, README 0.570%");
    assert!((mean / 0.072 - 1.0).abs() < 0.05, "mean {mean:.4}% of the diagonal, README 0.072%");
}

/// "armadillo exact sphere r 0.903002, Ritter 0.914394 (+1.26%); car 36.1973 vs 36.2018".
#[test]
fn exact_and_ritter_spheres_are_the_readme_radii() {
    for (file, exact, ritter, unit) in
        [("armadillo.obj", 0.903002, 0.914394, 1e-6), ("car.obj", 36.1973, 36.2018, 1e-4)]
    {
        let Some(m) = load_model(file) else { return };
        let s = bounding_spheres(&m).expect("a model has points");
        assert!(printed(s.exact.radius, exact, unit), "{file}: exact radius {}", s.exact.radius);
        assert!(printed(s.ritter.radius, ritter, unit), "{file}: Ritter radius {}", s.ritter.radius);
        if file == "armadillo.obj" {
            assert!(printed(s.ritter_excess_percent, 1.26, 0.01), "Ritter excess {}%", s.ritter_excess_percent);
        }
    }
}

/// "Box coverage (varying, shrunk) level 0 / 3 / 6 / 9 / 12: armadillo 9.34 / 4.25 / 2.19 /
/// 0.92 / 0.36"; "sphere coverage: armadillo 13.3 / 7.06 / 3.83 / 1.88 / 0.96" (exact node
/// spheres, unions on the default 128 grid, relative to the exact volume 0.232378).
#[test]
fn armadillo_coverage_per_level_is_the_readme_table() {
    let Some(m) = load_model("armadillo.obj") else { return };
    let volume = meshscope::MeshStats::of(&m).volume.unwrap();
    assert!(printed(volume, 0.232378, 1e-6), "exact volume {volume}");
    let boxes = LevelTree::build(&m, 12, Split::Varying, Fit::Shrunk).unwrap();
    let spheres = SphereTree::build(&m, 12, SphereFit::Exact).unwrap();
    let want_boxes = [(0, 9.34, 0.01), (3, 4.25, 0.01), (6, 2.19, 0.01), (9, 0.92, 0.01), (12, 0.36, 0.01)];
    // Level 3 is 7.0648 (the README prints 7.06): pinned one digit finer, so a drift that still
    // rounds to 7.06 is caught too.
    let want_spheres = [(0, 13.3, 0.1), (3, 7.065, 0.001), (6, 3.83, 0.01), (9, 1.88, 0.01), (12, 0.96, 0.01)];
    for ((level, b, bu), (_, s, su)) in want_boxes.into_iter().zip(want_spheres) {
        let c = coverage(boxes.level_volume(level), volume).unwrap();
        assert!(printed(c, b, bu), "box coverage at level {level}: {c}, README {b}");
        let level_spheres: Vec<_> = spheres.level_spheres(level).map(|(_, s)| s).collect();
        let c = coverage(union_volume(&level_spheres, 128).unwrap().volume, volume).unwrap();
        assert!(printed(c, s, su), "sphere coverage at level {level}: {c}, README {s}");
    }
}

/// The classic stage table: five passes on armadillo.obj and car.obj, exact counts.
#[test]
fn classic_stage_counts_are_the_readme_table() {
    for (file, want) in
        [("armadillo.obj", [16_310, 10_840, 7_312, 5_036, 3_526]), ("car.obj", [5_172, 3_352, 2_192, 1_472, 984])]
    {
        let Some(m) = load_model(file) else { return };
        let o = Options { method: Method::Classic, passes: Some(5), ..Options::default() };
        let r = simplify(&m, &o, &mut Progress::none()).unwrap();
        let got: Vec<usize> = r.stages.iter().map(|s| s.triangles).collect();
        assert_eq!(got, want, "{file}");
    }
}

/// An L-shaped, lopsided solid: three distinct spreads and non-zero third moments on every
/// axis, so the frame is unique and its signs mean something.
fn lopsided() -> Mesh {
    let boxes = [
        (Vec3::ZERO, Vec3::new(4.0, 1.0, 0.5)),
        (Vec3::ZERO, Vec3::new(1.0, 2.0, 0.5)),
        (Vec3::new(3.0, 0.0, 0.0), Vec3::new(4.0, 1.0, 1.5)),
    ];
    let (mut p, mut t) = (Vec::new(), Vec::new());
    for (lo, hi) in boxes {
        let base = p.len() as u32;
        p.extend(
            (0..8).map(|i| Vec3::new([lo.x, hi.x][i & 1], [lo.y, hi.y][(i >> 1) & 1], [lo.z, hi.z][(i >> 2) & 1])),
        );
        #[rustfmt::skip]
        let q = [[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4], [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]];
        t.extend(q.iter().map(|tri: &[u32; 3]| tri.map(|v| v + base)));
    }
    single_part(p, t)
}

/// Third moment of the surface along each axis of `m`'s own frame (triangle centroids,
/// weighted by area): what "signs fixed by the third moment" promises to be ≥ 0 on x and y.
fn third_moments(m: &Mesh) -> DVec3 {
    let mut s = DVec3::ZERO;
    let mut area = 0.0;
    let mut first = DVec3::ZERO;
    for t in 0..m.triangles().len() {
        let [a, b, c] = m.corners(t).map(|p| p.as_dvec3());
        let w = (b - a).cross(c - a).length() * 0.5;
        area += w;
        first += w * (a + b + c) / 3.0;
    }
    let centroid = first / area;
    for t in 0..m.triangles().len() {
        let [a, b, c] = m.corners(t).map(|p| p.as_dvec3());
        let w = (b - a).cross(c - a).length() * 0.5;
        let d = (a + b + c) / 3.0 - centroid;
        s += w * d * d * d;
    }
    s
}

/// "Align to local axes": centroid to the origin, largest spread on x, right-handed, signs by
/// the third moment. The same asymmetric mesh in two poses aligns to the same placement.
#[test]
fn alignment_is_the_same_from_two_poses_and_keeps_the_sign_rule() {
    let m = lopsided();
    let poses =
        [DMat4::IDENTITY, meshscope::collide::pose(1.0, DVec3::new(35.0, -120.0, 72.0), DVec3::new(3.0, -7.0, 11.0))];
    let mut aligned: Vec<Mesh> = Vec::new();
    for pose in poses {
        let posed = transformed_copy(&m, &pose);
        let f = principal_frame(&posed).unwrap();
        assert!((f.axes.determinant() - 1.0).abs() < 1e-12, "right-handed");
        assert!((f.axes.transpose() * f.axes - DMat3::IDENTITY).to_cols_array().iter().all(|e| e.abs() < 1e-12));
        assert!(f.spread.x > f.spread.y && f.spread.y > f.spread.z, "largest spread first: {}", f.spread);
        let local = transformed_copy(&posed, &f.to_local());
        let moments = third_moments(&local);
        assert!(moments.x > 0.0 && moments.y > 0.0, "third moments {moments}");
        let c = principal_frame(&local).unwrap();
        assert!(c.centroid.length() < 1e-5, "centroid at the origin: {}", c.centroid);
        aligned.push(local);
    }
    for (p, q) in aligned[0].positions().iter().zip(aligned[1].positions()) {
        assert!(p.distance(*q) < 1e-4, "the two poses align differently: {p} vs {q}");
    }
}
