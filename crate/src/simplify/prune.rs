//! Prune: disconnected pieces too small to matter at the error a simplification reaches are
//! removed, and their triangles count toward the target (meshoptimizer's `SimplifyPrune`, our
//! own code and our own rule for "small").
//!
//! - A *piece* is a set of triangles connected through shared vertices (not the file's parts:
//!   a part may hold many pieces, a speck of dust is a piece of its own).
//! - Its *size* is the radius of its bounding sphere about the centroid of its vertices, over
//!   the input's bbox diagonal: no point of the piece is farther than that from its centre.
//! - With a count target (ratio or triangles), a piece is *small* when its size is at or under
//!   the error estimate of the run on the whole mesh (`Simplified::max_error_estimate`, the
//!   report's "QEM estimate"): simplified at that error, the piece would be a blob of its own
//!   size at best. The largest piece is never small, so a mesh is never pruned to nothing.
//!   When something is small, it is removed and the rest is simplified again to the same
//!   count, so the triangles the pieces held go to the surface that stays (a second run, only
//!   then; a mesh of one piece costs one union–find walk of its triangles, nothing after).
//! - With a max-error target nothing is pruned: removing a piece moves its surface to the
//!   rest, an error as large as its distance to the rest, which the bound would have to count
//!   and a far-away speck would break.

use super::{Options, Simplified, Target};
use crate::error::Result;
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::union_find::UnionFind;
use glam::DVec3;

/// What prune removed (the report's `pruned`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize, tsify_next::Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct Pruned {
    /// Disconnected pieces removed.
    pub parts: usize,
    /// Input triangles they held.
    pub triangles: usize,
}

/// The pieces of `mesh`: the piece of every triangle, and each piece's size (relative to the
/// bbox diagonal) and triangle count.
pub(super) struct Pieces {
    pub(super) of_triangle: Vec<u32>,
    pub(super) size: Vec<f64>,
    pub(super) triangles: Vec<usize>,
}

/// Union–find over the vertices of each triangle; then per piece the centroid of its vertices
/// and the farthest vertex from it. `None` for fewer than two pieces (nothing to prune): the
/// unions count the pieces as they go, so a mesh of one piece costs the walk of its triangles
/// and nothing after it (no numbering, sizes, bbox or square root per vertex).
pub(super) fn pieces(mesh: &Mesh) -> Option<Pieces> {
    let nv = mesh.positions().len();
    // Unused vertices stay unreached: they belong to no piece.
    let mut sets = UnionFind::unreached(nv);
    let mut sets_counted = 0;
    for &[a, b, c] in mesh.triangles() {
        sets_counted += sets.union3_reached(a, b, c);
    }
    if sets_counted < 2 {
        return None;
    }
    // Dense piece ids, over used vertices only, in the order of their roots (lowest ids).
    const NONE: u32 = u32::MAX;
    let mut piece_of = vec![NONE; nv];
    let mut n = 0u32;
    for v in 0..nv as u32 {
        if sets.reached(v) {
            let r = sets.find(v) as usize;
            // A root comes before the rest of its piece (lowest id), so it is numbered first.
            if r == v as usize {
                piece_of[r] = n;
                n += 1;
            }
            piece_of[v as usize] = piece_of[r];
        }
    }
    let n = n as usize;
    let (mut sum, mut count) = (vec![DVec3::ZERO; n], vec![0usize; n]);
    for (v, &c) in piece_of.iter().enumerate().filter(|(_, &c)| c != NONE) {
        sum[c as usize] += mesh.positions()[v].as_dvec3();
        count[c as usize] += 1;
    }
    let centre: Vec<DVec3> = sum.iter().zip(&count).map(|(&s, &k)| s / k as f64).collect();
    let mut radius = vec![0f64; n];
    for (v, &c) in piece_of.iter().enumerate().filter(|(_, &c)| c != NONE) {
        let d = mesh.positions()[v].as_dvec3().distance(centre[c as usize]);
        if d > radius[c as usize] {
            radius[c as usize] = d;
        }
    }
    let diag = mesh.bbox().diagonal();
    let size = radius.iter().map(|&r| if diag > 0.0 { r / diag } else { 0.0 }).collect();
    let of_triangle: Vec<u32> = mesh.triangles().iter().map(|t| piece_of[t[0] as usize]).collect();
    let mut triangles = vec![0usize; n];
    for &c in &of_triangle {
        triangles[c as usize] += 1;
    }
    Some(Pieces { of_triangle, size, triangles })
}

/// Which pieces are small at error `error` (relative): at or under it, the largest never.
pub(super) fn small(p: &Pieces, error: f64) -> Vec<bool> {
    let largest = (0..p.size.len()).max_by(|&a, &b| p.size[a].total_cmp(&p.size[b]));
    (0..p.size.len()).map(|c| Some(c) != largest && p.size[c] <= error).collect()
}

/// `engine` on `mesh`, with prune as the module comment says when `options.prune`.
pub(super) fn run(
    mesh: &Mesh,
    count: Option<usize>,
    options: &Options,
    progress: &mut Progress,
    engine: &mut dyn FnMut(&Mesh, &Options, &mut Progress) -> Result<Simplified>,
) -> Result<Simplified> {
    let first = engine(mesh, options, progress)?;
    let Some(count) = count.filter(|_| options.prune && options.target.max_error.is_none()) else {
        return Ok(first);
    };
    if options.target.max_error_absolute.is_some() {
        return Ok(first);
    }
    let Some(p) = pieces(mesh) else {
        return Ok(first);
    };
    let drop = small(&p, first.max_error_estimate);
    let pruned = Pruned {
        parts: drop.iter().filter(|&&d| d).count(),
        triangles: (0..drop.len()).filter(|&c| drop[c]).map(|c| p.triangles[c]).sum(),
    };
    if pruned.parts == 0 {
        return Ok(first);
    }
    let alive: Vec<bool> = p.of_triangle.iter().map(|&c| !drop[c as usize]).collect();
    let rest = super::collapse::compact(mesh, mesh.positions(), mesh.triangles(), &alive);
    let again = Options { target: Target { ratio: None, triangles: Some(count), ..options.target }, ..options.clone() };
    let mut r = engine(&rest, &again, progress)?;
    r.triangles_in = mesh.triangles().len();
    if r.stop == super::StopReason::AtOrAboveInput {
        r.stop = super::StopReason::TargetReached;
    }
    r.pruned = pruned;
    Ok(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::collapse::tests::grid;

    #[test]
    fn pieces_are_vertex_connected_with_their_bounding_radius() {
        // Two grids side by side, far apart: two pieces of 8 triangles.
        let a = grid(3, 3);
        let mut p = a.positions().to_vec();
        p.extend(a.positions().iter().map(|q| *q + glam::Vec3::new(100.0, 0.0, 0.0)));
        let mut t = a.triangles().to_vec();
        t.extend(a.triangles().iter().map(|tri| tri.map(|v| v + 9)));
        let n = t.len();
        let m = Mesh::new(p, t, vec![0; n], a.parts().to_vec()).unwrap();
        assert!(pieces(&a).is_none(), "one piece: nothing to prune, nothing measured");
        let s = pieces(&m).unwrap();
        assert_eq!(s.triangles, vec![8, 8]);
        assert_eq!(&s.of_triangle[..8], &[0; 8]);
        let diag = m.bbox().diagonal();
        // Centre (1, 1): the corners are √2 away.
        assert!((s.size[0] * diag - 2f64.sqrt()).abs() < 1e-9, "{}", s.size[0] * diag);
        assert_eq!(small(&s, 1.0), vec![true, false], "of equal sizes the last stays");
        assert_eq!(small(&s, 0.0), vec![false, false]);
    }
}
