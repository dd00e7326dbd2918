//! A small synthetic scene run through the tree build and the pair query once per instance.
//!
//! Why: V8 compiles a WASM function first with its baseline compiler and replaces it with
//! optimised code only after enough work, in the background, and never inside a call already
//! running (no on-stack replacement). A first build and a first query in a fresh instance
//! therefore ran entirely in baseline code: 5–10× their warm time (armadillo × car in Node 20:
//! both trees 60 ms instead of 6, the first query 12 ms instead of 1.1). Running the kernels
//! on a small scene at instance start spends some milliseconds of baseline code and leaves the
//! optimised code compiling (a millisecond or two per function, in the background) while the
//! page or the CLI reads its files.

use super::bvtt;
use crate::bvh::Bvh;
use crate::mesh::{Mesh, Part};
use glam::{DMat4, DVec3, Vec3};

/// A torus of `nu × nv` quads (two triangles each), radii 1 and 0.3, in the xy plane.
fn torus(nu: u32, nv: u32) -> Option<Mesh> {
    let mut pos = Vec::with_capacity((nu * nv) as usize);
    for i in 0..nu {
        for j in 0..nv {
            let (u, v) = (i as f32 / nu as f32 * std::f32::consts::TAU, j as f32 / nv as f32 * std::f32::consts::TAU);
            let r = 1.0 + 0.3 * v.cos();
            pos.push(Vec3::new(r * u.cos(), r * u.sin(), 0.3 * v.sin()));
        }
    }
    let id = |i: u32, j: u32| (i % nu) * nv + (j % nv);
    let mut tris = Vec::with_capacity(2 * pos.len());
    for i in 0..nu {
        for j in 0..nv {
            tris.push([id(i, j), id(i + 1, j), id(i + 1, j + 1)]);
            tris.push([id(i, j), id(i + 1, j + 1), id(i, j + 1)]);
        }
    }
    let n = tris.len();
    Mesh::new(pos, tris, vec![0; n], vec![Part { name: None, color: None }]).ok()
}

/// The second torus turned a quarter about x and moved a little: the two cross at two places.
fn crossing() -> DMat4 {
    DMat4::from_translation(DVec3::new(0.01, 0.02, 0.0)) * DMat4::from_rotation_x(std::f64::consts::FRAC_PI_2)
}

/// Builds the tree of a 1,920-triangle torus five times and runs two pair queries of it
/// against a turned copy; returns the pairs found (so the work is observable). The amounts are
/// what V8's tiering budgets need (about 10,000 triangles through each build pass, a few
/// thousand exact tests) and no more: some 20 ms of baseline code on a quiet machine.
pub fn warm_up() -> usize {
    let Some(a) = torus(40, 24) else { return 0 };
    let mut t = Bvh::build(&a);
    for _ in 0..4 {
        t = Bvh::build(&a);
    }
    (0..2).map(|_| bvtt::collide(&a, &t, DMat4::IDENTITY, &a, &t, crossing()).pairs.len()).sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_warm_up_scene_collides() {
        let n = warm_up();
        // Twice the pairs brute force finds.
        let a = torus(40, 24).unwrap();
        assert_eq!(420, n / 2);
        assert_eq!(super::super::brute_force(&a, DMat4::IDENTITY, &a, crossing()).pairs.len(), n / 2);
    }
}
