//! Collision detection between two posed meshes: every pair of triangles that intersect.
//!
//! - [`predicates`]: the exact triangle–triangle test and its rule (closed triangles: touching
//!   pairs **are** reported), box–box, triangle–box.
//! - [`bvtt`] (the default, [`collide`]): both SAH trees ([`Bvh`]) descended together.
//! - [`classic`]: the 2012 method over the 2012 level trees (`bvh::levels`).
//! - [`brute_force`]: every pair whose triangle boxes overlap, for tests.
//!
//! # Poses and frames
//! A pose is a `DMat4` (translation, rotation, uniform scale; any affine map works for the
//! answer, the culls assume nothing else). Each mesh's tree is built once in the mesh's own
//! frame and reused for every pose: the traversal runs in A's frame, B's boxes mapped into it
//! by `pose_a⁻¹ · pose_b` (the box of the mapped box, padded so rounding can never cull a pair
//! the exact test would report).
//!
//! **The exact test runs in the world frame on [`world_point`]: `pose · v` in f64, rounded to
//! f32** — the coordinates a transformed copy of the mesh would hold. So
//! `collide(A, pose_a, B, pose_b)` equals the exact test on the copies `A' = world(A)`,
//! `B' = world(B)` with identity poses (for an identity pose the copy is the mesh itself, bit
//! for bit). Rounding to f32 is what reproduces the reference counts (1,220 and 2,548, see
//! `tests/it/collide.rs`); the f64 products give the same counts on those scenes.
//!
//! Pairs are `(triangle of A, triangle of B)` in file-order triangle ids, sorted, without
//! duplicates; every method returns the same set.

pub mod bvtt;
pub mod classic;
// Only what the traversals use is shipped; the reference constructions are for tests.
pub(crate) mod predicates;
pub mod segments;
mod self_fans;
pub mod self_intersect;
mod self_pair;
pub mod warmup;

use crate::bounds::Aabb;
use crate::bvh::Bvh;
use crate::mesh::Mesh;
use glam::{DMat4, DVec3, Mat3A, Vec3, Vec3A};
use serde::Serialize;
use tsify_next::Tsify;

pub use predicates::triangles_intersect;
pub use warmup::warm_up;

/// What a query found, and how much work it did.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Collision {
    /// `[triangle of A, triangle of B]`, sorted, no duplicates.
    pub pairs: Vec<[u32; 2]>,
    pub stats: CollideStats,
}

#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct CollideStats {
    /// Box–box tests between tree nodes (bvtt) or leaf boxes (classic).
    pub box_tests: u64,
    /// Triangle-box tests (per-triangle culls).
    pub triangle_box_tests: u64,
    /// Exact triangle–triangle tests run (a classic level 0 of two 100k meshes is 1e10: past
    /// `u32`).
    pub exact_tests: u64,
}

impl Collision {
    fn finish(mut pairs: Vec<[u32; 2]>, stats: CollideStats) -> Collision {
        pairs.sort_unstable();
        pairs.dedup();
        Collision { pairs, stats }
    }
}

/// The default method: [`bvtt::collide`].
pub fn collide(a: &Mesh, bvh_a: &Bvh, pose_a: DMat4, b: &Mesh, bvh_b: &Bvh, pose_b: DMat4) -> Collision {
    bvtt::collide(a, bvh_a, pose_a, b, bvh_b, pose_b)
}

/// A vertex in the world frame, as the exact test sees it: `pose · v` in f64, rounded to f32.
/// Identity poses return `v` itself.
#[inline]
pub fn world_point(pose: &DMat4, v: Vec3) -> DVec3 {
    world_point_f32(pose, v).as_dvec3()
}

/// [`world_point`] before it is widened (bvtt caches the f32 corners: 36 bytes, not 72).
#[inline(always)]
fn world_point_f32(pose: &DMat4, v: Vec3) -> Vec3 {
    pose.transform_point3(v.as_dvec3()).as_vec3()
}

/// A copy of `mesh` with every vertex at [`world_point`]: what "transform the vertices, then
/// test" means (for tests).
#[cfg(any(test, feature = "testing"))]
pub fn transformed_copy(mesh: &Mesh, pose: &DMat4) -> Mesh {
    let positions = mesh.positions().iter().map(|&v| world_point(pose, v).as_vec3()).collect();
    Mesh::new(positions, mesh.triangles().to_vec(), mesh.triangle_parts().to_vec(), mesh.parts().to_vec())
        .expect("a finite pose keeps the mesh valid")
}

/// Uniform scale, then rotation R = Rz·Ry·Rx (degrees, three.js Euler order 'ZYX' as the CLI
/// states it), then translation.
pub fn pose(scale: f64, rotate_deg: DVec3, translate: DVec3) -> DMat4 {
    let r = glam::DQuat::from_euler(
        glam::EulerRot::ZYX,
        rotate_deg.z.to_radians(),
        rotate_deg.y.to_radians(),
        rotate_deg.x.to_radians(),
    );
    DMat4::from_scale_rotation_translation(DVec3::splat(scale), r, translate)
}

/// The query's two frames: B → A for the culls (f32, padded), both → world for the exact test.
pub(crate) struct Frames {
    pose_a: DMat4,
    pose_b: DMat4,
    a_identity: bool,
    b_identity: bool,
    /// B's frame → A's frame (SIMD lanes: the culls run once per box pair).
    m: Mat3A,
    m_abs: Mat3A,
    t: Vec3A,
    /// Absolute padding (A's frame) added to every mapped B box.
    pub pad: f32,
    padv: Vec3A,
}

impl Frames {
    pub(crate) fn new(pose_a: DMat4, pose_b: DMat4, box_a: &Aabb, box_b: &Aabb) -> Frames {
        let rel = pose_a.inverse() * pose_b;
        let col = |c: glam::DVec4| Vec3A::from(c.truncate().as_vec3());
        let m = Mat3A::from_cols(col(rel.x_axis), col(rel.y_axis), col(rel.z_axis));
        let m_abs = m.abs();
        let t = col(rel.w_axis);
        let mut f = Frames {
            pose_a,
            pose_b,
            a_identity: pose_a == DMat4::IDENTITY,
            b_identity: pose_b == DMat4::IDENTITY,
            m,
            m_abs,
            t,
            pad: 0.0,
            padv: Vec3A::ZERO,
        };
        // Magnitudes: coordinates in A's frame, and in the world scaled back to A's frame.
        let mag = |b: &Aabb| if b.is_empty() { 0.0 } else { b.min.abs().max(b.max.abs()).max_element() as f64 };
        let mapped_b = f.map_box_unpadded(box_b);
        let local = mag(box_a).max(mag(&mapped_b));
        let world_box =
            |pose: &DMat4, b: &Aabb| b.transformed(pose).map_or(0.0, |(lo, hi)| lo.abs().max(hi.abs()).max_element());
        let scale_a = pose_a.x_axis.truncate().length().max(1e-300);
        let world = world_box(&pose_a, box_a).max(world_box(&pose_b, box_b)) / scale_a;
        let pad = 4e-6 * local.max(world);
        f.pad = if pad.is_finite() { (pad as f32).max(f32::MIN_POSITIVE) } else { f32::MAX };
        f.padv = Vec3A::splat(f.pad);
        f
    }

    #[inline]
    fn map_box_unpadded(&self, b: &Aabb) -> Aabb {
        let (min, max) = self.map_box_a(b.min.into(), b.max.into(), Vec3A::ZERO);
        Aabb { min: min.into(), max: max.into() }
    }

    /// The box of the mapped box, grown by `pad`: centre and half extents, halves first (a
    /// sum near `f32::MAX` would overflow).
    #[inline(always)]
    fn map_box_a(&self, min: Vec3A, max: Vec3A, pad: Vec3A) -> (Vec3A, Vec3A) {
        let c = min * 0.5 + max * 0.5;
        let h = max * 0.5 - min * 0.5;
        let c2 = self.m * c + self.t;
        let h2 = self.m_abs * h + pad;
        (c2 - h2, c2 + h2)
    }

    /// A box of B's frame as a padded box of A's frame containing it.
    #[inline]
    pub(crate) fn map_box(&self, b: &Aabb) -> Aabb {
        let (min, max) = self.map_box_a(b.min.into(), b.max.into(), self.padv);
        Aabb { min: min.into(), max: max.into() }
    }

    /// [`Frames::map_box`] in SIMD lanes.
    #[inline(always)]
    pub(crate) fn map_box_simd(&self, min: Vec3A, max: Vec3A) -> (Vec3A, Vec3A) {
        self.map_box_a(min, max, self.padv)
    }

    /// The padded A-frame box of one of B's triangles.
    #[inline(always)]
    pub(crate) fn map_triangle_box(&self, t: &[Vec3; 3]) -> (Vec3A, Vec3A) {
        let p0 = self.m * Vec3A::from(t[0]) + self.t;
        let p1 = self.m * Vec3A::from(t[1]) + self.t;
        let p2 = self.m * Vec3A::from(t[2]) + self.t;
        (p0.min(p1).min(p2) - self.padv, p0.max(p1).max(p2) + self.padv)
    }

    #[inline]
    pub(crate) fn world_a(&self, t: &[Vec3; 3]) -> [Vec3A; 3] {
        world_triangle(&self.pose_a, self.a_identity, t)
    }

    #[inline]
    pub(crate) fn world_b(&self, t: &[Vec3; 3]) -> [Vec3A; 3] {
        world_triangle(&self.pose_b, self.b_identity, t)
    }
}

/// [`world_point`] of a triangle's corners, still in f32 (written out: no `array::map` in the
/// hot loop).
#[inline(always)]
fn world_triangle(pose: &DMat4, identity: bool, t: &[Vec3; 3]) -> [Vec3A; 3] {
    if identity {
        [t[0].into(), t[1].into(), t[2].into()]
    } else {
        [world_point_f32(pose, t[0]).into(), world_point_f32(pose, t[1]).into(), world_point_f32(pose, t[2]).into()]
    }
}

/// f32 corners widened for the exact test (exactly: every f32 is an f64).
#[inline(always)]
pub(crate) fn widen(t: &[Vec3A; 3]) -> [DVec3; 3] {
    [t[0].as_dvec3(), t[1].as_dvec3(), t[2].as_dvec3()]
}

#[inline]
pub(crate) fn triangle_box(t: &[Vec3; 3]) -> Aabb {
    Aabb { min: t[0].min(t[1]).min(t[2]), max: t[0].max(t[1]).max(t[2]) }
}

/// Every pair whose world triangle boxes overlap, tested exactly: the reference the other
/// methods are checked against (O(n·m); for tests).
#[cfg(any(test, feature = "testing"))]
pub fn brute_force(a: &Mesh, pose_a: DMat4, b: &Mesh, pose_b: DMat4) -> Collision {
    let wa: Vec<[DVec3; 3]> = (0..a.triangles().len()).map(|t| a.corners(t).map(|v| world_point(&pose_a, v))).collect();
    let wb: Vec<[DVec3; 3]> = (0..b.triangles().len()).map(|t| b.corners(t).map(|v| world_point(&pose_b, v))).collect();
    let dbox = |t: &[DVec3; 3]| (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]));
    let ba: Vec<_> = wa.iter().map(dbox).collect();
    let bb: Vec<_> = wb.iter().map(dbox).collect();
    let mut stats = CollideStats::default();
    let mut pairs = Vec::new();
    for (i, ta) in wa.iter().enumerate() {
        for (j, tb) in wb.iter().enumerate() {
            let (la, ha) = ba[i];
            let (lb, hb) = bb[j];
            if la.cmpgt(hb).any() || lb.cmpgt(ha).any() {
                continue;
            }
            stats.exact_tests += 1;
            if triangles_intersect(ta, tb) {
                pairs.push([i as u32, j as u32]);
            }
        }
    }
    Collision::finish(pairs, stats)
}
