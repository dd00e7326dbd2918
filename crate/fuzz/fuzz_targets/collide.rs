//! Two triangle soups built to touch, share corners, lie coplanar, sit one f32 step off each
//! other's planes or degenerate into segments and points, under identity, exact (quarter
//! turns, powers of two, lattice shifts) and general poses. bvtt, classic (every split and fit)
//! and brute force return one pair set, and wherever the world coordinates have a common
//! lattice it equals the separating-axis oracle's, which shares no code with the predicates.
#![no_main]

use glam::DMat4;
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::bvh::Bvh;
use meshscope::collide::{brute_force, bvtt, classic};
use meshscope::Progress;
use meshscope_fuzz::{mesh_of, oracle_pairs, pose, soup};

fn run(u: &mut Unstructured) -> Result<()> {
    let ta = soup(u, 10, &[])?;
    let tb = soup(u, 10, &ta)?;
    let (a, b) = (mesh_of(&ta), mesh_of(&tb));
    let (pose_a, pose_b) = match u.int_in_range(0..=2)? {
        0 => (DMat4::IDENTITY, DMat4::IDENTITY),
        1 => {
            let p = pose(u)?;
            (p, p)
        }
        _ => (pose(u)?, pose(u)?),
    };
    let brute = brute_force(&a, pose_a, &b, pose_b).pairs;
    let fast = bvtt::collide(&a, &Bvh::build(&a), pose_a, &b, &Bvh::build(&b), pose_b).pairs;
    assert_eq!(fast, brute, "bvtt vs brute force");
    let levels = u.int_in_range(0..=5)?;
    for split in [Split::Fixed, Split::Varying] {
        for fit in [Fit::Shrunk, Fit::Half] {
            let build = |m| LevelTree::build(m, levels, split, fit).expect("levels 0..=5 are valid");
            let (la, lb) = (build(&a), build(&b));
            let c = classic::collide_with_progress(&a, &la, pose_a, &b, &lb, pose_b, levels, &mut Progress::none()).unwrap().pairs;
            assert_eq!(c, brute, "classic {split:?} {fit:?} L{levels} vs brute force");
        }
    }
    for (pair, meet) in oracle_pairs(&a, &pose_a, &b, &pose_b) {
        if let Some(meet) = meet {
            assert_eq!(brute.binary_search(&pair).is_ok(), meet, "pair {pair:?} against the oracle");
        }
    }
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(&mut Unstructured::new(data));
});
