//! Bounds levels: the 2012 level tree (every split and fit, levels 0–8) and the sphere
//! hierarchy on triangle soups, including degenerate and nearly flat ones. Every triangle is in
//! some leaf, every node's box meets each of its triangles, children sit inside their parent,
//! and each sphere level partitions the triangles with spheres holding their corners.
#![no_main]

use libfuzzer_sys::arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use meshscope::bvh::levels::{Fit, LevelTree, Split};
use meshscope::sphere::{SphereFit, SphereTree};
use meshscope_fuzz::{check_level_tree, check_sphere_tree, mesh_of, soup};

fn run(u: &mut Unstructured) -> Result<()> {
    let m = mesh_of(&soup(u, 40, &[])?);
    let levels = u.int_in_range(0..=8)?;
    let split = if u.arbitrary()? { Split::Fixed } else { Split::Varying };
    let fit = if u.arbitrary()? { Fit::Shrunk } else { Fit::Half };
    check_level_tree(&m, &LevelTree::build(&m, levels, split, fit).expect("levels 0..=8 are valid"));
    let fit = if u.arbitrary()? { SphereFit::Exact } else { SphereFit::Ritter };
    check_sphere_tree(&m, &SphereTree::build(&m, levels.min(6), fit).expect("levels 0..=6 are valid"));
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    let _ = run(&mut Unstructured::new(data));
});
