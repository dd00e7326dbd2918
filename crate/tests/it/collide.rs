//! Collision: the reference scenes' pair counts, bvtt == classic == brute force on random
//! soups and on the scenes, and posed queries equal to queries on transformed copies.
//! The model tests skip when `../shared/models` is absent (fail instead under CI=true).

use glam::{DMat4, DVec3, Vec3};
use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::collide::{self, brute_force, bvtt, classic, transformed_copy};
use meshscope::{MaterialLibraries, Mesh, Part, Progress};
use proptest::prelude::*;

use meshscope::testing::models_dir;

fn load(dir: &std::path::Path, name: &str) -> Mesh {
    let bytes = std::fs::read(dir.join(name)).unwrap();
    meshscope::obj::load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh
}

fn soup(tris: &[[[f32; 3]; 3]]) -> Mesh {
    let positions = tris.iter().flat_map(|t| t.iter().map(|&p| Vec3::from(p))).collect();
    let triangles = (0..tris.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
    Mesh::new(positions, triangles, vec![0; tris.len()], vec![Part { name: None, color: None }]).unwrap()
}

/// The scene's pose for B: scale about B's origin, then translate.
fn scale_then_move(s: f64, t: DVec3) -> DMat4 {
    DMat4::from_translation(t) * DMat4::from_scale(DVec3::splat(s))
}

fn check_scene(fa: &str, fb: &str, scale: f64, shift: DVec3, want: usize, classic_levels: &[u32]) {
    let Some(dir) = models_dir() else { return };
    let a = load(&dir, fa);
    let b = load(&dir, fb);
    let (ta, tb) = (Bvh::build(&a), Bvh::build(&b));
    let pose_b = scale_then_move(scale, shift);
    let r = collide::collide(&a, &ta, DMat4::IDENTITY, &b, &tb, pose_b);
    assert_eq!(r.pairs.len(), want, "{fa} x {fb}");
    assert!(r.pairs.windows(2).all(|w| w[0] < w[1]));
    // Transform B's vertices, then test: the same set (B' is B's world copy, identity pose).
    let b2 = transformed_copy(&b, &pose_b);
    let tb2 = Bvh::build(&b2);
    assert_eq!(bvtt::collide(&a, &ta, DMat4::IDENTITY, &b2, &tb2, DMat4::IDENTITY).pairs, r.pairs);
    // Swapped roles: the same pairs, flipped.
    let mut swapped: Vec<[u32; 2]> =
        bvtt::collide(&b, &tb, pose_b, &a, &ta, DMat4::IDENTITY).pairs.iter().map(|p| [p[1], p[0]]).collect();
    swapped.sort();
    assert_eq!(swapped, r.pairs);
    for &levels in classic_levels {
        for split in [Split::Fixed, Split::Varying] {
            let la = LevelTree::build(&a, levels, split, Fit::Shrunk).unwrap();
            let lb = LevelTree::build(&b, levels, split, Fit::Shrunk).unwrap();
            let c = classic::collide_with_progress(
                &a,
                &la,
                DMat4::IDENTITY,
                &b,
                &lb,
                pose_b,
                levels,
                &mut Progress::none(),
            )
            .unwrap();
            assert_eq!(c.pairs, r.pairs, "classic {split:?} L{levels}");
        }
    }
}

#[test]
fn armadillo_car_has_1220_pairs() {
    check_scene("armadillo.obj", "car.obj", 0.02, DVec3::new(0.0, -0.3, 0.0), 1220, &[6, 9]);
}

#[test]
fn armadillo100k_bunny_has_2548_pairs() {
    check_scene("armadillo-100k.obj", "stanford-bunny.obj", 400.0, DVec3::new(0.0, 20.0, 0.0), 2548, &[10]);
}

#[test]
fn armadillo_car_bvtt_equals_brute_force() {
    let Some(dir) = models_dir() else { return };
    let a = load(&dir, "armadillo.obj");
    let b = load(&dir, "car.obj");
    let pose_b = scale_then_move(0.02, DVec3::new(0.0, -0.3, 0.0));
    let r = collide::collide(&a, &Bvh::build(&a), DMat4::IDENTITY, &b, &Bvh::build(&b), pose_b);
    assert_eq!(brute_force(&a, DMat4::IDENTITY, &b, pose_b).pairs, r.pairs);
}

/// Both models posed (rotation, scale, translation on A and on B): the answer equals the
/// exact test on both world copies.
#[test]
fn posed_queries_equal_transformed_copies_on_models() {
    let Some(dir) = models_dir() else { return };
    let a = load(&dir, "armadillo.obj");
    let b = load(&dir, "car.obj");
    let (ta, tb) = (Bvh::build(&a), Bvh::build(&b));
    let pose_a = collide::pose(1.5, DVec3::new(10.0, -20.0, 35.0), DVec3::new(0.3, 0.1, -0.2));
    let pose_b = collide::pose(0.03, DVec3::new(-5.0, 70.0, 12.0), DVec3::new(0.3, -0.35, -0.2));
    let r = bvtt::collide(&a, &ta, pose_a, &b, &tb, pose_b);
    let (a2, b2) = (transformed_copy(&a, &pose_a), transformed_copy(&b, &pose_b));
    let want = bvtt::collide(&a2, &Bvh::build(&a2), DMat4::IDENTITY, &b2, &Bvh::build(&b2), DMat4::IDENTITY);
    assert!(!want.pairs.is_empty());
    assert_eq!(r.pairs, want.pairs);
    let la = LevelTree::build(&a, 7, Split::Varying, Fit::Shrunk).unwrap();
    let lb = LevelTree::build(&b, 7, Split::Varying, Fit::Shrunk).unwrap();
    assert_eq!(
        classic::collide_with_progress(&a, &la, pose_a, &b, &lb, pose_b, 7, &mut Progress::none()).unwrap().pairs,
        want.pairs
    );
}

fn coord() -> impl Strategy<Value = f32> {
    // Small integers (lots of touching, coplanar and degenerate cases) or free floats.
    prop_oneof![(0i32..5).prop_map(|v| v as f32), -1.0f32..5.0]
}

fn triangle() -> impl Strategy<Value = [[f32; 3]; 3]> {
    prop::array::uniform3(prop::array::uniform3(coord()))
}

fn any_pose() -> impl Strategy<Value = DMat4> {
    prop_oneof![
        Just(DMat4::IDENTITY),
        (0.25f64..4.0, prop::array::uniform3(-180.0f64..180.0), prop::array::uniform3(-2.0f64..2.0))
            .prop_map(|(s, r, t)| collide::pose(s, DVec3::from(r), DVec3::from(t))),
        // Exact scalings and shifts keep the integer structure (touching cases survive).
        (1u32..3, prop::array::uniform3(-2i32..3))
            .prop_map(|(s, t)| { scale_then_move(s as f64, DVec3::new(t[0] as f64, t[1] as f64, t[2] as f64)) }),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn bvtt_equals_classic_equals_brute_force(
        ta in prop::collection::vec(triangle(), 0..60),
        tb in prop::collection::vec(triangle(), 0..60),
        pose_a in any_pose(),
        pose_b in any_pose(),
        levels in 0u32..6,
        varying in any::<bool>(),
    ) {
        let (a, b) = (soup(&ta), soup(&tb));
        let want = brute_force(&a, pose_a, &b, pose_b);
        let got = bvtt::collide(&a, &Bvh::build(&a), pose_a, &b, &Bvh::build(&b), pose_b);
        prop_assert_eq!(&got.pairs, &want.pairs);
        let split = if varying { Split::Varying } else { Split::Fixed };
        let la = LevelTree::build(&a, levels, split, Fit::Shrunk).unwrap();
        let lb = LevelTree::build(&b, levels, split, Fit::Shrunk).unwrap();
        prop_assert_eq!(&classic::collide_with_progress(&a, &la, pose_a, &b, &lb, pose_b, levels, &mut Progress::none()).unwrap().pairs, &want.pairs);
        let la = LevelTree::build(&a, levels, split, Fit::Half).unwrap();
        let lb = LevelTree::build(&b, levels, split, Fit::Half).unwrap();
        prop_assert_eq!(&classic::collide_with_progress(&a, &la, pose_a, &b, &lb, pose_b, levels, &mut Progress::none()).unwrap().pairs, &want.pairs);
        // Posed query == query on the world copies.
        let (a2, b2) = (transformed_copy(&a, &pose_a), transformed_copy(&b, &pose_b));
        let copies = bvtt::collide(&a2, &Bvh::build(&a2), DMat4::IDENTITY, &b2, &Bvh::build(&b2), DMat4::IDENTITY);
        prop_assert_eq!(&copies.pairs, &want.pairs);
    }
}

#[test]
fn touching_meshes_are_reported_by_every_method() {
    // Two unit squares (two triangles each) meeting along the edge x = 1, and a third apart.
    let a = soup(&[[[0., 0., 0.], [1., 0., 0.], [1., 1., 0.]], [[0., 0., 0.], [1., 1., 0.], [0., 1., 0.]]]);
    let b = soup(&[
        [[1., 0., 0.], [2., 0., 0.], [2., 1., 0.]],
        [[1., 0., 0.], [2., 1., 0.], [1., 1., 0.]],
        [[3., 0., 0.], [4., 0., 0.], [4., 1., 0.]],
    ]);
    let want = vec![[0, 0], [0, 1], [1, 1]];
    // a0–b0 share the corner (1, 0, 0), a0–b1 the edge x = 1, a1–b1 the corner (1, 1, 0);
    // a1 and b0 have no point in common.
    let brute = brute_force(&a, DMat4::IDENTITY, &b, DMat4::IDENTITY);
    assert_eq!(brute.pairs, want);
    let r = bvtt::collide(&a, &Bvh::build(&a), DMat4::IDENTITY, &b, &Bvh::build(&b), DMat4::IDENTITY);
    assert_eq!(r.pairs, want);
    for levels in 0..4 {
        let la = LevelTree::build(&a, levels, Split::Varying, Fit::Shrunk).unwrap();
        let lb = LevelTree::build(&b, levels, Split::Varying, Fit::Shrunk).unwrap();
        assert_eq!(
            classic::collide_with_progress(
                &a,
                &la,
                DMat4::IDENTITY,
                &b,
                &lb,
                DMat4::IDENTITY,
                levels,
                &mut Progress::none()
            )
            .unwrap()
            .pairs,
            want
        );
    }
}
