//! What the fuzz targets share: the checks each output must pass ([`checks`], also used by the
//! property tests), the triangle oracle ([`oracle`]) and the decoders that turn fuzz bytes into
//! inputs that reach the hard cases (touching, coplanar, near-coplanar at one f32 step,
//! degenerate).

pub mod checks;
pub mod oracle;

pub use checks::*;

use glam::{DMat4, DVec3, Vec3};
use libfuzzer_sys::arbitrary::{Result, Unstructured};
use meshscope::mesh::{Mesh, Part};

// ------------------------------------------------------------------------------- soups

/// Coordinates on a grid of step 2⁻²¹ below 8 in magnitude: every one is an f32, so lattice
/// cases (touching, coplanar) stay exact and one grid step is one f32 step near 4.
pub const FINE: f32 = 1.0 / (1 << 21) as f32;

fn coarse(u: &mut Unstructured) -> Result<f32> {
    Ok(u.int_in_range(0..=4)? as f32)
}

/// One triangle: lattice corners, a lattice triangle pushed one or a few f32 steps off its
/// plane, a degenerate one (repeated or collinear corners) or free floats.
fn triangle(u: &mut Unstructured, previous: &[[Vec3; 3]]) -> Result<[Vec3; 3]> {
    let lattice = |u: &mut Unstructured| -> Result<Vec3> { Ok(Vec3::new(coarse(u)?, coarse(u)?, coarse(u)?)) };
    Ok(match u.int_in_range(0..=5)? {
        0 | 1 => [lattice(u)?, lattice(u)?, lattice(u)?],
        2 => {
            // Near a previous triangle (or a lattice one): each corner moved by a few steps.
            let base = match previous.len() {
                0 => [lattice(u)?, lattice(u)?, lattice(u)?],
                n => previous[u.choose_index(n)?],
            };
            let mut t = base;
            for p in &mut t {
                for k in 0..3 {
                    p[k] += u.int_in_range(-2i32..=2)? as f32 * FINE;
                }
            }
            t
        }
        3 => {
            // A corner repeated, or the third on the line of the first two.
            let (a, b) = (lattice(u)?, lattice(u)?);
            match u.int_in_range(0..=2)? {
                0 => [a, a, b],
                1 => [a, b, a + (b - a) * 0.5],
                _ => [a, a, a],
            }
        }
        4 => {
            let mut t = [lattice(u)?, lattice(u)?, lattice(u)?];
            // Shared-vertex and shared-edge configurations with the previous triangles.
            if let Some(&p) = previous.last() {
                t[0] = p[u.choose_index(3)?];
                if u.arbitrary()? {
                    t[1] = p[u.choose_index(3)?];
                }
            }
            t
        }
        _ => {
            let f = |u: &mut Unstructured| -> Result<f32> { Ok(u.int_in_range(-4000i32..=4000)? as f32 / 997.0) };
            [Vec3::new(f(u)?, f(u)?, f(u)?), Vec3::new(f(u)?, f(u)?, f(u)?), Vec3::new(f(u)?, f(u)?, f(u)?)]
        }
    })
}

/// A triangle soup of 1..=max triangles; `near` seeds the near and shared-corner cases (the
/// other mesh's triangles, so the two soups touch).
pub fn soup(u: &mut Unstructured, max: usize, near: &[[Vec3; 3]]) -> Result<Vec<[Vec3; 3]>> {
    let n = u.int_in_range(1..=max)?;
    let mut tris: Vec<[Vec3; 3]> = near.to_vec();
    for _ in 0..n {
        let t = triangle(u, &tris)?;
        tris.push(t);
    }
    Ok(tris.split_off(near.len()))
}

pub fn mesh_of(tris: &[[Vec3; 3]]) -> Mesh {
    let positions = tris.iter().flatten().copied().collect();
    let triangles = (0..tris.len() as u32).map(|i| [3 * i, 3 * i + 1, 3 * i + 2]).collect();
    Mesh::new(positions, triangles, vec![0; tris.len()], vec![Part { name: None, color: None }]).unwrap()
}

/// A pose: identity, an exact one (a rotation by quarter turns, a power-of-two scale and a
/// lattice translation: world coordinates stay on the lattice) or a general one.
pub fn pose(u: &mut Unstructured) -> Result<DMat4> {
    Ok(match u.int_in_range(0..=2)? {
        0 => DMat4::IDENTITY,
        1 => {
            let turns = [u.int_in_range(0..=3)?, u.int_in_range(0..=3)?, u.int_in_range(0..=3)?];
            let q = |axis: DVec3, k: i32| -> DMat4 {
                // Quarter turns built from exact cosines and sines (0, ±1), not from angles.
                let (c, s) = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)][k as usize];
                let m = if axis == DVec3::X {
                    glam::DMat3::from_cols(DVec3::X, DVec3::new(0.0, c, s), DVec3::new(0.0, -s, c))
                } else if axis == DVec3::Y {
                    glam::DMat3::from_cols(DVec3::new(c, 0.0, -s), DVec3::Y, DVec3::new(s, 0.0, c))
                } else {
                    glam::DMat3::from_cols(DVec3::new(c, s, 0.0), DVec3::new(-s, c, 0.0), DVec3::Z)
                };
                DMat4::from_mat3(m)
            };
            let r = q(DVec3::Z, turns[2]) * q(DVec3::Y, turns[1]) * q(DVec3::X, turns[0]);
            let s = 2f64.powi(u.int_in_range(-1i32..=1)?);
            let t = DVec3::new(
                u.int_in_range(-2i32..=2)? as f64,
                u.int_in_range(-2i32..=2)? as f64,
                u.int_in_range(-2i32..=2)? as f64,
            );
            DMat4::from_translation(t) * r * DMat4::from_scale(DVec3::splat(s))
        }
        _ => {
            let deg = |u: &mut Unstructured| -> Result<f64> { Ok(u.int_in_range(-1800i32..=1800)? as f64 / 10.0) };
            let r = DVec3::new(deg(u)?, deg(u)?, deg(u)?);
            let s = u.int_in_range(25i32..=400)? as f64 / 100.0;
            let t = DVec3::new(deg(u)? / 90.0, deg(u)? / 90.0, deg(u)? / 90.0);
            meshscope::collide::pose(s, r, t)
        }
    })
}

/// Every intersecting pair by the separating-axis oracle on world coordinates; pairs whose
/// coordinates have no common lattice are `None` (checked against brute force only).
pub fn oracle_pairs(a: &Mesh, pose_a: &DMat4, b: &Mesh, pose_b: &DMat4) -> Vec<([u32; 2], Option<bool>)> {
    use meshscope::collide::world_point;
    let world = |m: &Mesh, p: &DMat4| -> Vec<[[f64; 3]; 3]> {
        (0..m.triangles().len()).map(|t| m.corners(t).map(|v| world_point(p, v).to_array())).collect()
    };
    let (wa, wb) = (world(a, pose_a), world(b, pose_b));
    let mut out = Vec::new();
    for (i, ta) in wa.iter().enumerate() {
        for (j, tb) in wb.iter().enumerate() {
            let meet = oracle::lattice_pair(ta, tb).map(|(x, y)| oracle::triangles_meet(&x, &y));
            out.push(([i as u32, j as u32], meet));
        }
    }
    out
}
