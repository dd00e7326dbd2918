//! Geometry under transforms, and the kernels against oracles that share no code with them.
//!
//! - The exact triangle test equals a separating-axis oracle in integer arithmetic
//!   (`fuzz/src/oracle.rs`) on lattice triangles built to touch, lie coplanar, sit one f32 step
//!   off a plane or degenerate.
//! - Volume and area are invariant under rigid motions and scale as s³ and s² under uniform
//!   scale; exactly so (to f64 rounding) under poses that keep the vertices exact.
//! - Collision under poses equals collision on transformed copies, and a pose applied to both
//!   meshes that keeps coordinates exact changes no pair.
//! - Every shared model: simplify (both methods) keeps the invariants of the simplify tests;
//!   the level-12 tree holds every triangle; the model against itself moved collides without
//!   panic and as its transformed copy does.
//!
//! Cases per property: the defaults below keep `cargo test` quick; `PROPTEST_CASES=N` runs N
//! of each for a long run.

#[path = "../../fuzz/src/checks.rs"]
#[allow(dead_code)]
mod checks;
#[path = "../../fuzz/src/oracle.rs"]
mod oracle;

use glam::{DMat3, DMat4, DVec3, Vec3};
use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::collide::{self, brute_force, bvtt, transformed_copy, triangles_intersect};
use meshscope::simplify::{simplify, Method, Options, Target};
use meshscope::testing::{cube, load_model, models_dir, single_part};
use meshscope::{stats, volume, Mesh, Progress};
use proptest::prelude::*;

fn cases(default: u32) -> ProptestConfig {
    let n = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(default);
    ProptestConfig::with_cases(n)
}

// ---------------------------------------------------------------- the triangle test

/// Step 2⁻²¹: every lattice coordinate below 8 is an f32, and one step is one f32 step near 4.
const STEP: f64 = 1.0 / (1u64 << 21) as f64;

/// Lattice corners (0..=4), each nudged by −2..=2 steps with probability ½ (near-coplanar and
/// near-touching configurations), or a degenerate triangle (repeated or collinear corners).
fn lattice_triangle() -> impl Strategy<Value = [DVec3; 3]> {
    let corner = prop::array::uniform3(0i32..=4).prop_map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64));
    let nudge = prop_oneof![Just([0i32; 3]), prop::array::uniform3(-2i32..=2)]
        .prop_map(|d| DVec3::new(d[0] as f64, d[1] as f64, d[2] as f64) * STEP);
    let free = (prop::array::uniform3(corner.clone()), prop::array::uniform3(nudge))
        .prop_map(|(c, d)| [c[0] + d[0], c[1] + d[1], c[2] + d[2]]);
    let degenerate = (corner.clone(), corner, 0u8..3).prop_map(|(a, b, k)| match k {
        0 => [a, a, b],
        1 => [a, b, (a + b) * 0.5],
        _ => [a, a, a],
    });
    prop_oneof![4 => free, 1 => degenerate]
}

fn oracle_says(a: &[DVec3; 3], b: &[DVec3; 3]) -> bool {
    let (x, y) = oracle::lattice_pair(&a.map(|p| p.to_array()), &b.map(|p| p.to_array())).expect("lattice input");
    oracle::triangles_meet(&x, &y)
}

proptest! {
    #![proptest_config(cases(3000))]

    #[test]
    fn triangle_test_equals_the_separating_axis_oracle(a in lattice_triangle(), b in lattice_triangle(), shared in 0u8..4) {
        // Shared corners and edges are the touching cases a random lattice rarely builds.
        let mut b = b;
        if shared >= 1 { b[0] = a[1]; }
        if shared >= 2 { b[1] = a[0]; }
        let want = oracle_says(&a, &b);
        prop_assert_eq!(triangles_intersect(&a, &b), want, "{:?} {:?}", a, b);
        prop_assert_eq!(triangles_intersect(&b, &a), want, "swapped");
        // Scaled by powers of two (exact) to where the float filter must hand over to `robust`.
        for s in [2f64.powi(-100), 2f64.powi(100)] {
            let (sa, sb) = (a.map(|p| p * s), b.map(|p| p * s));
            prop_assert_eq!(triangles_intersect(&sa, &sb), want, "scaled by {}", s);
        }
    }
}

// ---------------------------------------------------------------- meshes and poses

/// The closed cube [−1, 1]³ with each of its 8 corners moved by up to ±0.45 on each axis
/// (`noise`, cycled): closed and consistently oriented whatever the noise, and irregular.
fn noisy_cube(noise: &[f32]) -> Mesh {
    let cube = cube(2.0, Vec3::splat(-1.0));
    let p = cube
        .positions()
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            v + 0.45
                * Vec3::new(
                    noise[(3 * i) % noise.len()],
                    noise[(3 * i + 1) % noise.len()],
                    noise[(3 * i + 2) % noise.len()],
                )
        })
        .collect();
    single_part(p, cube.triangles().to_vec())
}

fn general_pose() -> impl Strategy<Value = (f64, DMat4)> {
    (0.01f64..100.0, prop::array::uniform3(-180.0f64..180.0), prop::array::uniform3(-10.0f64..10.0))
        .prop_map(|(s, r, t)| (s, collide::pose(s, DVec3::from(r), DVec3::from(t) * s)))
}

/// Quarter turns about x, y, z (exact cosines and sines), a scale of 1, 2 or 4 and an integer
/// shift: on the lattice of `lattice_triangle` the world coordinates stay exact f32s.
fn exact_pose() -> impl Strategy<Value = (f64, DMat4)> {
    (prop::array::uniform3(0usize..4), 0i32..=2, prop::array::uniform3(-3i32..=3)).prop_map(|(turns, e, t)| {
        let cs = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
        let rx = |(c, s): (f64, f64)| DMat3::from_cols(DVec3::X, DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c));
        let ry = |(c, s): (f64, f64)| DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::Y, DVec3::new(s, 0.0, c));
        let rz = |(c, s): (f64, f64)| DMat3::from_cols(DVec3::new(c, s, 0.0), DVec3::new(-s, c, 0.0), DVec3::Z);
        let r = rz(cs[turns[2]]) * ry(cs[turns[1]]) * rx(cs[turns[0]]);
        let s = 2f64.powi(e);
        let m = DMat4::from_translation(DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64))
            * DMat4::from_mat3(r)
            * DMat4::from_scale(DVec3::splat(s));
        (s, m)
    })
}

fn volume_of(m: &Mesh) -> f64 {
    volume::enclosed_volume(m, &meshscope::topology::Topology::of(m)).expect("a closed mesh has a volume")
}

/// Relative error the f32 rounding of world coordinates allows: a few ulps of the largest
/// coordinate, relative to the mesh's size.
fn rounding_tolerance(world: &Mesh) -> f64 {
    let size = world.bbox().diagonal();
    1e-12 + 64.0 * f32::EPSILON as f64 * checks::magnitude(world.positions()) / size
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn volume_and_area_follow_rigid_motions_and_scale(noise in prop::collection::vec(-1.0f32..1.0, 1..64), (s, pose) in general_pose()) {
        let m = noisy_cube(&noise);
        let w = transformed_copy(&m, &pose);
        let tol = rounding_tolerance(&w);
        let (v, v2) = (volume_of(&m), volume_of(&w));
        prop_assert!((v2 / (v * s * s * s) - 1.0).abs() < 3.0 * tol, "volume {v2} vs {v}·{s}³ (tol {tol})");
        let (a, a2) = (stats::area(&m), stats::area(&w));
        prop_assert!((a2 / (a * s * s) - 1.0).abs() < 2.0 * tol, "area {a2} vs {a}·{s}²");
    }

    #[test]
    fn exact_poses_keep_volume_and_area_to_f64_rounding(
        corners in prop::collection::vec(prop::array::uniform3(-4i32..=4), 4),
        (s, pose) in exact_pose(),
    ) {
        // A lattice tetrahedron, oriented outward whatever the corners' order.
        let p: Vec<Vec3> = corners.iter().map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32)).collect();
        let d = (p[1] - p[0]).as_dvec3().cross((p[2] - p[0]).as_dvec3()).dot((p[3] - p[0]).as_dvec3());
        prop_assume!(d != 0.0);
        let t = if d > 0.0 { vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]] } else { vec![[0, 1, 2], [0, 3, 1], [1, 3, 2], [0, 2, 3]] };
        let m = single_part(p, t);
        let w = transformed_copy(&m, &pose);
        prop_assert_eq!(volume_of(&m), d.abs() / 6.0);
        let v2 = volume_of(&w);
        prop_assert!((v2 / (volume_of(&m) * s * s * s) - 1.0).abs() < 1e-14, "volume {} vs {}", v2, volume_of(&m));
        prop_assert!((stats::area(&w) / (stats::area(&m) * s * s) - 1.0).abs() < 1e-14);
    }

    #[test]
    fn collide_under_poses_equals_collide_on_transformed_copies(
        noise in prop::collection::vec(-1.0f32..1.0, 2..16),
        (_, pose_a) in general_pose(),
        turn in prop::array::uniform3(-30.0f64..30.0),
        shift in prop::array::uniform3(-1.0f64..1.0),
    ) {
        // B near A: A's pose, then a small relative motion, so the cubes overlap in most cases.
        let (a, b) = (noisy_cube(&noise), noisy_cube(&noise[1..]));
        let pose_b = pose_a * collide::pose(1.0, DVec3::from(turn), DVec3::from(shift));
        let got = bvtt::collide(&a, &Bvh::build(&a), pose_a, &b, &Bvh::build(&b), pose_b);
        let (a2, b2) = (transformed_copy(&a, &pose_a), transformed_copy(&b, &pose_b));
        prop_assert_eq!(&got.pairs, &brute_force(&a2, DMat4::IDENTITY, &b2, DMat4::IDENTITY).pairs);
        let la = LevelTree::build(&a, 5, Split::Varying, Fit::Shrunk).unwrap();
        let lb = LevelTree::build(&b, 5, Split::Varying, Fit::Shrunk).unwrap();
        prop_assert_eq!(&meshscope::collide::classic::collide_with_progress(&a, &la, pose_a, &b, &lb, pose_b, 5, &mut Progress::none()).unwrap().pairs, &got.pairs);
    }

    #[test]
    fn one_exact_pose_on_both_meshes_changes_no_pair(
        ta in prop::collection::vec(prop::array::uniform3(lattice_triangle()), 1..3),
        tb in prop::collection::vec(lattice_triangle(), 1..24),
        (_, pose) in exact_pose(),
    ) {
        let soup = |tris: &[[DVec3; 3]]| {
            let p = tris.iter().flatten().map(|v| v.as_vec3()).collect();
            single_part(p, (0..tris.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect())
        };
        let ta: Vec<[DVec3; 3]> = ta.into_iter().flatten().collect();
        let (a, b) = (soup(&ta), soup(&tb));
        let still = brute_force(&a, DMat4::IDENTITY, &b, DMat4::IDENTITY).pairs;
        let moved = bvtt::collide(&a, &Bvh::build(&a), pose, &b, &Bvh::build(&b), pose).pairs;
        prop_assert_eq!(&moved, &still);
        // And every reported pair is one the oracle confirms.
        for &[i, j] in &still {
            prop_assert!(oracle_says(&ta[i as usize], &tb[j as usize]));
        }
    }
}

// ---------------------------------------------------------------- every shared model

fn shared_models() -> Vec<(String, Mesh)> {
    let Some(dir) = models_dir() else { return vec![] };
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".obj"))
        .collect();
    names.sort();
    assert!(!names.is_empty(), "no models in {}", dir.display());
    names.into_iter().map(|n| (n.clone(), load_model(&n).unwrap())).collect()
}

#[test]
fn simplify_keeps_every_invariant_on_every_shared_model() {
    for (name, m) in shared_models() {
        for (method, ratio) in [(Method::Qem, 0.1), (Method::Qem, 0.5), (Method::Classic, 0.5)] {
            let o =
                Options { method, target: Target { ratio: Some(ratio), ..Target::default() }, ..Options::default() };
            let r = simplify(&m, &o, &mut Progress::none()).unwrap_or_else(|e| panic!("{name} {method:?}: {e}"));
            let outcome = std::panic::catch_unwind(|| checks::check_simplified(&m, &r, method == Method::Qem));
            assert!(outcome.is_ok(), "{name} {method:?} at {ratio}: an invariant broke (message above)");
        }
    }
}

/// Triangles with a repeated index in the input (what `f 1 1 2` loads as) carry no edge: every
/// simplification that runs leaves them out, and never makes new ones.
#[test]
fn simplify_drops_collapsed_input_triangles() {
    let Some(m) = load_model("armadillo.obj") else { return };
    let mut tris = m.triangles().to_vec();
    let n = tris.len() as u32;
    tris.extend((0..50).map(|k| [k, k, (k * 7 + 1) % n]));
    tris.push([9, 9, 9]);
    let with = single_part(m.positions().to_vec(), tris);
    for method in [Method::Qem, Method::Classic] {
        let o = Options { method, target: Target { ratio: Some(0.5), ..Target::default() }, ..Options::default() };
        let r = simplify(&with, &o, &mut Progress::none()).unwrap();
        checks::check_simplified(&with, &r, method == Method::Qem);
        assert!(r.mesh.triangles().iter().all(|t| t[0] != t[1] && t[1] != t[2] && t[2] != t[0]), "{method:?}");
    }
}

#[test]
fn level_12_and_self_collision_on_every_shared_model() {
    for (name, m) in shared_models() {
        let tree = LevelTree::build(&m, 12, Split::Varying, Fit::Shrunk).unwrap();
        let mut seen = vec![false; m.triangles().len()];
        tree.leaves().flat_map(|i| tree.node_triangles(i)).for_each(|&t| seen[t as usize] = true);
        assert!(seen.iter().all(|&s| s), "{name}: level 12 loses a triangle");
        // Itself, turned 10° about its box centre and moved by 2% of its diagonal.
        let (d, c) = (m.bbox().diagonal(), m.bbox().center());
        let pose = DMat4::from_translation(c + DVec3::splat(0.02 * d))
            * collide::pose(1.0, DVec3::new(10.0, 0.0, 0.0), DVec3::ZERO)
            * DMat4::from_translation(-c);
        let bvh = Bvh::build(&m);
        let r = bvtt::collide(&m, &bvh, DMat4::IDENTITY, &m, &bvh, pose);
        assert!(r.pairs.windows(2).all(|w| w[0] < w[1]), "{name}: pairs sorted, no duplicates");
        let moved = transformed_copy(&m, &pose);
        let copy = bvtt::collide(&m, &bvh, DMat4::IDENTITY, &moved, &Bvh::build(&moved), DMat4::IDENTITY);
        assert_eq!(r.pairs, copy.pairs, "{name}: posed query vs transformed copy");
        if meshscope::MeshStats::of(&m).closed {
            assert!(!r.pairs.is_empty(), "{name}: a closed model crossing itself has pairs");
        }
    }
}
