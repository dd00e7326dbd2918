//! Attribute error in a collapse's cost: quadrics with gradients (Hoppe 1999, "New quadric
//! metric for simplifying meshes with appearance attributes"; the form meshoptimizer's
//! `simplifyWithAttributes` uses), our own code.
//!
//! On a triangle each attribute s (u, v; nx, ny, nz) is linear in position: s(p) = g·p + d,
//! with g in the triangle's plane. Giving a vertex at p the value s costs area·(g·p + d − s)²
//! on that triangle, summed over a vertex's triangles (and over both ends' on a collapse):
//! A(p) − 2s·B(p) + s²·W, with A a quadric in p, B(p) = G·p + D and W the summed area. The best
//! value for the vertex is s = B(p)/W (what `attributes.rs` interpolates is close to it), and
//! what is left, A(p) − B(p)²/W, is the attribute error at the placement: it is what the
//! engines add to a collapse's cost, each attribute scaled by its weight (values times the
//! weight, so the error by its square, as meshoptimizer's weights).
//!
//! Per vertex: one 10-coefficient quadric for the A parts of all attributes together, and per
//! attribute the gradient sum (G, D); the area W is shared. A collapse adds the removed end's
//! into the kept one's, as the position quadrics. Positions are the engine's (normalised):
//! UVs in [0, 1] and unit normals then weigh against a model about 1 across, as in
//! meshoptimizer's unit cube. A vertex on a seam (its triangles in several regions:
//! `attributes::regions`) takes the terms of its lowest region's triangles only: both sides'
//! fields together disagree by the seam's jump wherever the vertex goes, a constant cost that
//! froze every seam (the seam vertices slide along it, and the one side's field is what that
//! slide must keep).
//!
//! `build` is `None` when no attribute is present with a weight above 0: the engines then
//! compute exactly what they did without this module (bit for bit, and no slower).

use super::AttributeWeights;
use crate::mesh::Mesh;
use glam::DVec3;
use std::ops::{Add, Div, Mul, Sub};

/// f64 for the best engine, f32 for the fast one.
pub(super) trait Real:
    Copy + Default + PartialOrd + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    fn of(x: f64) -> Self;
}

impl Real for f64 {
    #[inline]
    fn of(x: f64) -> Self {
        x
    }
}

impl Real for f32 {
    #[inline]
    fn of(x: f64) -> Self {
        x as f32
    }
}

/// Coefficients per vertex: the A quadric (upper triangle of the 4×4 form), W, then (G, D)
/// per attribute.
const A: usize = 10;

/// Every vertex's attribute quadric, in the engine's vertex numbering.
#[derive(Clone, Debug)]
pub(super) struct AttributeCost<T: Real> {
    /// Attributes (2 for UVs, 3 for normals, 5 for both).
    k: usize,
    stride: usize,
    c: Vec<T>,
}

/// The attributes of triangle `t` of `mesh` (its corners' values, each times its weight).
fn values(mesh: &Mesh, t: usize, w: &AttributeWeights, out: &mut Vec<[f64; 3]>) {
    out.clear();
    if let Some(uv) = mesh.uvs().filter(|_| w.uv > 0.0) {
        let c = uv.triangle(t);
        for j in 0..2 {
            out.push(c.map(|x| f64::from(x[j]) * w.uv));
        }
    }
    if let Some(nr) = mesh.file_normals().filter(|_| w.normal > 0.0) {
        let c = nr.triangle(t);
        for j in 0..3 {
            out.push(c.map(|x| f64::from(x[j]) * w.normal));
        }
    }
}

impl<T: Real> AttributeCost<T> {
    /// The quadrics of `mesh`'s attributes under `weights`, over the engine's triangles
    /// (`tris`, engine vertex ids; `tri_orig[i]` the mesh's id of triangle i) and positions
    /// (`pos(v)`, engine units); `None` when nothing is weighed.
    pub(super) fn build(
        mesh: &Mesh,
        weights: &AttributeWeights,
        nv: usize,
        tris: &[[u32; 3]],
        tri_orig: &[u32],
        region: &[u32],
        pos: impl Fn(u32) -> DVec3,
    ) -> Option<Self> {
        let k = usize::from(mesh.uvs().is_some() && weights.uv > 0.0) * 2
            + usize::from(mesh.file_normals().is_some() && weights.normal > 0.0) * 3;
        if k == 0 {
            return None;
        }
        let stride = A + 1 + 4 * k;
        let mut acc = vec![0f64; nv * stride];
        let mut lowest = vec![u32::MAX; nv];
        for (tri, &r) in tris.iter().zip(region) {
            tri.iter().for_each(|&v| lowest[v as usize] = lowest[v as usize].min(r));
        }
        let mut s = Vec::with_capacity(5);
        for ((tri, &orig), &reg) in tris.iter().zip(tri_orig).zip(region) {
            let [p0, p1, p2] = tri.map(&pos);
            let (e1, e2) = (p1 - p0, p2 - p0);
            let area = e1.cross(e2).length() * 0.5;
            let (a11, a12, a22) = (e1.dot(e1), e1.dot(e2), e2.dot(e2));
            let det = a11 * a22 - a12 * a12;
            if !(area > 0.0 && det > 0.0) {
                continue;
            }
            values(mesh, orig as usize, weights, &mut s);
            let mut row = [0f64; 64];
            row[A] = area;
            for (j, v) in s.iter().enumerate() {
                // g = α e1 + β e2 with g·e1 = v1 − v0, g·e2 = v2 − v0 (in the plane).
                let (d1, d2) = (v[1] - v[0], v[2] - v[0]);
                let (al, be) = ((a22 * d1 - a12 * d2) / det, (a11 * d2 - a12 * d1) / det);
                let g = e1 * al + e2 * be;
                let d = v[0] - g.dot(p0);
                let q = [
                    g.x * g.x,
                    g.x * g.y,
                    g.x * g.z,
                    g.x * d,
                    g.y * g.y,
                    g.y * g.z,
                    g.y * d,
                    g.z * g.z,
                    g.z * d,
                    d * d,
                ];
                for i in 0..A {
                    row[i] += q[i] * area;
                }
                row[A + 1 + 4 * j..][..4].copy_from_slice(&[g.x * area, g.y * area, g.z * area, d * area]);
            }
            for &v in tri.iter().filter(|&&v| lowest[v as usize] == reg) {
                let dst = &mut acc[v as usize * stride..][..stride];
                dst.iter_mut().zip(&row[..stride]).for_each(|(a, r)| *a += r);
            }
        }
        Some(AttributeCost { k, stride, c: acc.into_iter().map(T::of).collect() })
    }

    /// Adds `r`'s quadric into `k`'s (the collapse of `r` into `k`).
    #[inline]
    pub(super) fn merge(&mut self, k: u32, r: u32) {
        let (k, r) = (k as usize * self.stride, r as usize * self.stride);
        for i in 0..self.stride {
            self.c[k + i] = self.c[k + i] + self.c[r + i];
        }
    }

    /// The attribute error of vertex `v` alone at `p`.
    #[inline]
    pub(super) fn error(&self, v: u32, p: [T; 3]) -> T {
        let s = &self.c[v as usize * self.stride..][..self.stride];
        eval(self.k, |i| s[i], p)
    }

    /// The attribute error of `a` and `b` merged, at `p`.
    #[inline]
    pub(super) fn merged_error(&self, a: u32, b: u32, p: [T; 3]) -> T {
        let (a, b) =
            (&self.c[a as usize * self.stride..][..self.stride], &self.c[b as usize * self.stride..][..self.stride]);
        eval(self.k, |i| a[i] + b[i], p)
    }
}

/// A(p) − Σ B(p)²/W over the coefficients `c(i)`, never below 0 (rounding).
#[inline]
fn eval<T: Real>(k: usize, c: impl Fn(usize) -> T, [x, y, z]: [T; 3]) -> T {
    let two = T::of(2.0);
    let mut e = x * (x * c(0) + two * (y * c(1) + z * c(2) + c(3)))
        + y * (y * c(4) + two * (z * c(5) + c(6)))
        + z * (z * c(7) + two * c(8))
        + c(9);
    let w = c(A);
    if w > T::default() {
        for j in 0..k {
            let o = A + 1 + 4 * j;
            let b = c(o) * x + c(o + 1) * y + c(o + 2) * z + c(o + 3);
            e = e - b * b / w;
        }
    }
    if e > T::default() {
        e
    } else {
        T::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::CornerAttribute;
    use crate::simplify::collapse::tests::grid;

    fn with_uv(m: Mesh, uv: impl Fn(glam::Vec3) -> [f32; 2]) -> Mesh {
        let values: Vec<[f32; 2]> = m.positions().iter().map(|&p| uv(p)).collect();
        let a = CornerAttribute::per_vertex(values, m.triangles());
        m.with_uvs(a).unwrap()
    }

    fn cost(m: &Mesh, w: AttributeWeights) -> Option<AttributeCost<f64>> {
        let orig: Vec<u32> = (0..m.triangles().len() as u32).collect();
        let (n, t, r) = (m.positions().len(), m.triangles(), m.triangle_parts());
        AttributeCost::build(m, &w, n, t, &orig, r, |v| m.positions()[v as usize].as_dvec3())
    }

    const UV: AttributeWeights = AttributeWeights { uv: 1.0, normal: 0.0 };

    #[test]
    fn nothing_to_weigh_is_none() {
        let m = grid(4, 4);
        assert!(cost(&m, UV).is_none(), "no attributes");
        let m = with_uv(m, |p| [p.x, p.y]);
        assert!(cost(&m, AttributeWeights { uv: 0.0, normal: 5.0 }).is_none(), "no normals, UV weight 0");
        assert!(cost(&m, UV).is_some());
    }

    #[test]
    fn a_linear_field_costs_nothing_anywhere_on_its_plane() {
        // UV linear in position over the whole grid: every vertex, every merge, every point of
        // the plane has its exact value, so the error is 0 (to rounding).
        let m = with_uv(grid(5, 5), |p| [0.1 * p.x + 0.05, 0.2 * p.y - 0.3 * p.x]);
        let c = cost(&m, UV).unwrap();
        for v in 0..25 {
            for p in [[0.0, 0.0, 0.0], [3.3, 1.7, 0.0], [-2.0, 9.0, 0.0]] {
                assert!(c.error(v, p) < 1e-12, "{v} {p:?}: {}", c.error(v, p));
            }
        }
        assert!(c.merged_error(6, 12, [2.5, 2.5, 0.0]) < 1e-12);
    }

    #[test]
    fn a_fold_in_the_field_costs_the_squared_misfit_times_the_weight_squared() {
        // u = |x − 2| on a grid 0..4: a vertex of the fold line (x = 2) moved to x = 3 keeps its
        // left triangles' field (u = 2 − x there → −1) against its right triangles' (1): the
        // best single value is their area-weighted mean, and the error is not 0.
        let m = with_uv(grid(5, 5), |p| [(p.x - 2.0).abs(), 0.0]);
        let c = cost(&m, UV).unwrap();
        let v = 2 * 5 + 2; // (2, 2): on the fold
        let at = |x: f64| c.error(v, [x, 2.0, 0.0]);
        assert!(at(2.0) < 1e-12, "on the fold every triangle agrees: {}", at(2.0));
        let e = at(3.0);
        // Six triangles around (2, 2), three each side, each of area 1/2: u = ±1 at x = 3, best
        // 0, error Σ area · 1 = 3.
        assert!((e - 3.0).abs() < 1e-9, "{e}");
        let heavy = cost(&m, AttributeWeights { uv: 10.0, normal: 0.0 }).unwrap();
        assert!((heavy.error(v, [3.0, 2.0, 0.0]) - 300.0).abs() < 1e-6);
        // Merged: the same as merging the coefficients first.
        let mut c2 = c.clone();
        c2.merge(v, v + 1);
        assert_eq!(c2.error(v, [3.0, 2.0, 0.0]), c.merged_error(v, v + 1, [3.0, 2.0, 0.0]));
        // f32 agrees.
        let orig: Vec<u32> = (0..m.triangles().len() as u32).collect();
        let f: AttributeCost<f32> = AttributeCost::build(&m, &UV, 25, m.triangles(), &orig, m.triangle_parts(), |v| {
            m.positions()[v as usize].as_dvec3()
        })
        .unwrap();
        assert!((f.error(v, [3.0, 2.0, 0.0]) - 3.0).abs() < 1e-4);
        // With the fold a region border (a seam), the vertex keeps its lower region's field
        // only: one linear field, matched exactly wherever the vertex slides.
        let right: Vec<u32> =
            (0..m.triangles().len()).map(|t| u32::from(m.corners(t).iter().map(|p| p.x).sum::<f32>() > 6.0)).collect();
        let seam: AttributeCost<f64> =
            AttributeCost::build(&m, &UV, 25, m.triangles(), &orig, &right, |v| m.positions()[v as usize].as_dvec3())
                .unwrap();
        assert!(seam.error(v, [3.0, 2.0, 0.0]) < 1e-12, "{}", seam.error(v, [3.0, 2.0, 0.0]));
        assert!(seam.error(v + 1, [3.0, 2.0, 0.0]) < 1e-12, "inside one region: its field");
    }
}
