//! Principal axes of a surface: the 2012 "align to local axes", done as PCA of the
//! area-weighted covariance of the triangles (each triangle as a uniform density over its
//! area, so a dense patch of small triangles weighs what its area says, not its vertex count).
//!
//! The result is a rigid transform that moves the area-weighted centroid to the origin and
//! turns the principal axes onto x (largest spread), y, z. Eigenvectors have no sign of their
//! own; we orient each so that the surface's third moment along it is non-negative (the
//! heavier tail on the + side), which is stable under small perturbations unless the shape is
//! symmetric, and then fix z = x × y so the frame is right-handed.

use crate::mesh::Mesh;
use glam::{DMat3, DMat4, DVec3};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub centroid: DVec3,
    /// Columns: the principal axes, largest spread first, right-handed.
    pub axes: DMat3,
    /// Variance of the surface along each axis (descending).
    pub spread: DVec3,
}

impl Frame {
    /// Model → aligned frame: p ↦ axesᵀ (p − centroid).
    pub fn to_local(&self) -> DMat4 {
        DMat4::from_mat3(self.axes.transpose()) * DMat4::from_translation(-self.centroid)
    }
}

pub fn principal_frame(mesh: &Mesh) -> Option<Frame> {
    let mut area = 0.0;
    let mut first = DVec3::ZERO;
    let mut second = DMat3::ZERO;
    for t in 0..mesh.triangles().len() {
        let [a, b, c] = mesh.corners(t).map(|p| p.as_dvec3());
        let w = (b - a).cross(c - a).length() * 0.5;
        if w == 0.0 {
            continue;
        }
        area += w;
        first += w * (a + b + c) / 3.0;
        // ∫ x xᵀ over a triangle = A/12 (Σ vᵢvᵢᵀ + (Σvᵢ)(Σvᵢ)ᵀ).
        let s = a + b + c;
        second += (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s)) * (w / 12.0);
    }
    if area.is_nan() || area <= 0.0 || !area.is_finite() {
        return None;
    }
    let centroid = first / area;
    let cov = second * (1.0 / area) - outer(centroid, centroid);
    let (values, vectors) = symmetric_eigen(cov);
    let mut order = [0usize, 1, 2];
    order.sort_by(|&i, &j| values[j].total_cmp(&values[i]));
    let mut axes = [vectors.col(order[0]), vectors.col(order[1]), DVec3::ZERO];
    for axis in axes.iter_mut().take(2) {
        if third_moment(mesh, centroid, *axis) < 0.0 {
            *axis = -*axis;
        }
    }
    axes[2] = axes[0].cross(axes[1]);
    Some(Frame {
        centroid,
        axes: DMat3::from_cols(axes[0], axes[1], axes[2]),
        spread: DVec3::new(values[order[0]], values[order[1]], values[order[2]]),
    })
}

fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

fn third_moment(mesh: &Mesh, centroid: DVec3, axis: DVec3) -> f64 {
    (0..mesh.triangles().len())
        .map(|t| {
            let [a, b, c] = mesh.corners(t).map(|p| p.as_dvec3());
            let w = (b - a).cross(c - a).length() * 0.5;
            let d = ((a + b + c) / 3.0 - centroid).dot(axis);
            w * d * d * d
        })
        .sum()
}

/// Jacobi rotations: exact enough for a 3×3 and free of the degenerate cases of closed forms.
fn symmetric_eigen(m: DMat3) -> ([f64; 3], DMat3) {
    let mut a = m.to_cols_array_2d();
    let mut v = DMat3::IDENTITY.to_cols_array_2d();
    for _ in 0..50 {
        let off = a[0][1].powi(2) + a[0][2].powi(2) + a[1][2].powi(2);
        let scale = a[0][0].powi(2) + a[1][1].powi(2) + a[2][2].powi(2);
        if off <= 1e-30 * scale.max(f64::MIN_POSITIVE) {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J, then V ← V J (columns p and q of each).
            for row in a.iter_mut() {
                let (akp, akq) = (row[p], row[q]);
                row[p] = c * akp - s * akq;
                row[q] = s * akp + c * akq;
            }
            let (ap, aq) = (a[p], a[q]);
            for k in 0..3 {
                a[p][k] = c * ap[k] - s * aq[k];
                a[q][k] = s * ap[k] + c * aq[k];
            }
            let (vp, vq) = (v[p], v[q]);
            for k in 0..3 {
                v[p][k] = c * vp[k] - s * vq[k];
                v[q][k] = s * vp[k] + c * vq[k];
            }
        }
    }
    ([a[0][0], a[1][1], a[2][2]], DMat3::from_cols_array_2d(&v))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;
    use glam::{DQuat, Vec3};

    /// A closed box with sides 4 × 2 × 1, rotated and moved.
    fn box_mesh(t: DMat4) -> Mesh {
        let p: Vec<Vec3> = (0..8)
            .map(|i| {
                let c = DVec3::new((i & 1) as f64 * 4.0, ((i >> 1) & 1) as f64 * 2.0, ((i >> 2) & 1) as f64);
                t.transform_point3(c).as_vec3()
            })
            .collect();
        #[rustfmt::skip]
        let tris = vec![
            [0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
            [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5],
        ];
        Mesh::new(p, tris, vec![0; 12], vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn jacobi_diagonalises() {
        let m = DMat3::from_cols(DVec3::new(4.0, 1.0, 0.5), DVec3::new(1.0, 3.0, 0.2), DVec3::new(0.5, 0.2, 1.0));
        let (values, v) = symmetric_eigen(m);
        for (k, value) in values.iter().enumerate() {
            let x = v.col(k);
            assert!((m * x - x * *value).length() < 1e-12, "eigenpair {k}");
        }
        assert!((v.determinant().abs() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn aligned_box_lies_on_the_axes_largest_first() {
        let pose = DMat4::from_rotation_translation(
            DQuat::from_euler(glam::EulerRot::ZYX, 0.7, -0.4, 1.1),
            DVec3::new(10.0, -3.0, 2.0),
        );
        let mesh = box_mesh(pose);
        let f = principal_frame(&mesh).unwrap();
        let local = f.to_local();
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for p in mesh.positions() {
            let q = local.transform_point3(p.as_dvec3());
            lo = lo.min(q);
            hi = hi.max(q);
        }
        let size = hi - lo;
        assert!((size - DVec3::new(4.0, 2.0, 1.0)).abs().max_element() < 1e-5, "{size}");
        assert!((lo + hi).abs().max_element() < 1e-5, "centred: {lo} {hi}");
        assert!((f.axes.determinant() - 1.0).abs() < 1e-9, "right-handed rotation");
        assert!(f.spread.x >= f.spread.y && f.spread.y >= f.spread.z);
    }

    #[test]
    fn empty_surface_has_no_frame() {
        let m =
            Mesh::new(vec![Vec3::ZERO; 3], vec![[0, 1, 2]], vec![0], vec![Part { name: None, color: None }]).unwrap();
        assert!(principal_frame(&m).is_none());
    }
}
