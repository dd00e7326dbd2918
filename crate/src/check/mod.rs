//! Defects by location: what is wrong with a mesh and where, grouped by kind, each item with
//! what a view needs to highlight and frame it (triangle ids, vertex ids, a box).
//!
//! - **Boundary loops** ([`loops`]): the edges with one triangle chained into the rims of the
//!   holes (a closed vertex chain each; an open chain only beside an odd non-manifold edge).
//! - **Non-manifold edges**: edges with three or more triangles (`topology`'s count).
//! - **Non-manifold vertices** ([`pinched`]): vertices whose triangles form two or more fans.
//! - **Inconsistently oriented edges**: edges with two or more triangles not walked equally
//!   often each way (`topology`'s count).
//! - **Degenerate triangles**: zero area, by `stats::is_degenerate` (a repeated index, or three
//!   collinear corners).
//! - **Self-intersections**: the pairs of `collide::self_intersect`.
//!
//! The counts are the ones `MeshStats` reports where both count the same thing (edges and
//! degenerate triangles are counted from the same table and the same predicate).
//!
//! **What prevents a volume.** The exact volume needs every edge walked equally often in each
//! direction (see `volume`): a boundary edge (one use) or an inconsistently oriented edge
//! breaks that; nothing else does (a non-manifold edge used twice each way, a pinched vertex, a
//! self-intersection or a degenerate triangle leave the divergence theorem's sum defined).
//! [`VolumeCheck::blocked_by`] names the groups that do.

pub mod loops;
pub mod pinched;

use crate::mesh::Mesh;
use crate::stats::{is_degenerate, short_f64, BoxStats};
use crate::topology::{EdgeTable, Topology};
use glam::Vec3;
use serde::Serialize;
use tsify_next::Tsify;

/// The kinds of defect, in the order a report lists them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub enum DefectKind {
    BoundaryLoop,
    NonManifoldEdge,
    NonManifoldVertex,
    InconsistentEdge,
    DegenerateTriangle,
    SelfIntersection,
}

/// One defect: where it is.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct Defect {
    /// The triangles to highlight (file-order ids): a loop's rim triangles, an edge's
    /// triangles, a pinched vertex's fans one after another, the degenerate triangle, the
    /// intersecting pair.
    pub triangles: Vec<u32>,
    /// The vertices: a loop's chain in order, an edge's two ends, the pinched vertex, the
    /// triangle's corners; empty for a self-intersecting pair.
    pub vertices: Vec<u32>,
    /// The box of the defect's triangles, to frame it.
    pub bbox: BoxStats,
    /// A boundary chain that does not close (only beside odd non-manifold edges); `true` for
    /// every other defect.
    pub closed: bool,
    /// Extra detail: a pinched vertex's fan count, an edge's triangle count, 1 for a
    /// collapsed triangle (repeated index) and 0 for a sliver; 0 otherwise.
    pub detail: u32,
}

/// Every defect of one kind.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct DefectGroup {
    pub kind: DefectKind,
    pub items: Vec<Defect>,
}

/// Whether the mesh encloses a volume, and which groups prevent it.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct VolumeCheck {
    pub volume: Option<f64>,
    /// `MeshStats`' reason when there is no volume.
    pub reason: Option<String>,
    /// The groups with items that prevent a volume (boundary loops, inconsistent edges).
    pub blocked_by: Vec<DefectKind>,
}

/// Every defect of a mesh, by kind (all six groups, in [`DefectKind`] order, empty ones too).
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null, into_wasm_abi)]
pub struct Defects {
    pub groups: Vec<DefectGroup>,
    pub volume: VolumeCheck,
}

/// The counts `meshscope check --json` prints.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct DefectCounts {
    pub self_intersections: usize,
    pub boundary_loops: usize,
    pub non_manifold_edges: usize,
    pub non_manifold_vertices: usize,
    pub inconsistent_edges: usize,
    pub degenerate: usize,
}

impl Defects {
    pub fn group(&self, kind: DefectKind) -> &[Defect] {
        self.groups.iter().find(|g| g.kind == kind).map_or(&[], |g| &g.items)
    }

    pub fn counts(&self) -> DefectCounts {
        let n = |k| self.group(k).len();
        DefectCounts {
            self_intersections: n(DefectKind::SelfIntersection),
            boundary_loops: n(DefectKind::BoundaryLoop),
            non_manifold_edges: n(DefectKind::NonManifoldEdge),
            non_manifold_vertices: n(DefectKind::NonManifoldVertex),
            inconsistent_edges: n(DefectKind::InconsistentEdge),
            degenerate: n(DefectKind::DegenerateTriangle),
        }
    }
}

/// Every defect of `mesh`, given its self-intersecting pairs (from
/// `collide::self_intersect`, which needs the mesh's tree).
pub fn defects(mesh: &Mesh, self_pairs: &[[u32; 2]]) -> Defects {
    let edges = EdgeTable::of(mesh);
    let topology = Topology::from_edges(&edges);
    let boxed = |triangles: Vec<u32>, vertices: Vec<u32>, closed: bool, detail: u32| Defect {
        bbox: triangles_box(mesh, &triangles),
        triangles,
        vertices,
        closed,
        detail,
    };
    let loops =
        loops::boundary_chains(mesh, &edges).into_iter().map(|c| boxed(c.triangles, c.vertices, c.closed, 0)).collect();
    // Edges with three or more uses, and edges walked unequally, with their triangles.
    let fans = mesh.vertex_triangles();
    let tris = mesh.triangles();
    let edge_triangles = |lo: u32, hi: u32| -> Vec<u32> {
        fans.row(lo as usize)
            .iter()
            .copied()
            .filter(|&t| {
                let [a, b, c] = tris[t as usize];
                a != b && b != c && c != a && tris[t as usize].contains(&hi)
            })
            .collect()
    };
    let mut non_manifold = Vec::new();
    let mut inconsistent = Vec::new();
    for (lo, e) in edges.iter() {
        if e.uses() > 2 {
            non_manifold.push(boxed(edge_triangles(lo, e.hi), vec![lo, e.hi], true, e.uses()));
        }
        if e.uses() >= 2 && e.forward != e.backward {
            inconsistent.push(boxed(edge_triangles(lo, e.hi), vec![lo, e.hi], true, e.uses()));
        }
    }
    let pinched = pinched::pinched_vertices(mesh)
        .into_iter()
        .map(|p| {
            let fans = p.fans() as u32;
            boxed(p.triangles, vec![p.vertex], true, fans)
        })
        .collect();
    let degenerate = (0..tris.len())
        .filter(|&t| is_degenerate(mesh, t))
        .map(|t| {
            let [a, b, c] = tris[t];
            let collapsed = a == b || b == c || c == a;
            boxed(vec![t as u32], vec![a, b, c], true, collapsed as u32)
        })
        .collect();
    let pairs = self_pairs.iter().map(|p| boxed(p.to_vec(), Vec::new(), true, 0)).collect();
    let groups = vec![
        DefectGroup { kind: DefectKind::BoundaryLoop, items: loops },
        DefectGroup { kind: DefectKind::NonManifoldEdge, items: non_manifold },
        DefectGroup { kind: DefectKind::NonManifoldVertex, items: pinched },
        DefectGroup { kind: DefectKind::InconsistentEdge, items: inconsistent },
        DefectGroup { kind: DefectKind::DegenerateTriangle, items: degenerate },
        DefectGroup { kind: DefectKind::SelfIntersection, items: pairs },
    ];
    let volume = crate::volume::enclosed_volume(mesh, &topology);
    let mut blocked_by = Vec::new();
    if topology.boundary_edges > 0 {
        blocked_by.push(DefectKind::BoundaryLoop);
    }
    if topology.inconsistent_edges > 0 {
        blocked_by.push(DefectKind::InconsistentEdge);
    }
    let volume = match volume {
        Ok(v) => VolumeCheck { volume: Some(v), reason: None, blocked_by },
        Err(reason) => VolumeCheck { volume: None, reason: Some(reason), blocked_by },
    };
    Defects { groups, volume }
}

/// The box of some triangles' corners, in the shortest decimals (zero for none).
fn triangles_box(mesh: &Mesh, triangles: &[u32]) -> BoxStats {
    let mut lo = Vec3::splat(f32::INFINITY);
    let mut hi = Vec3::splat(f32::NEG_INFINITY);
    for &t in triangles {
        for p in mesh.corners(t as usize) {
            lo = lo.min(p);
            hi = hi.max(p);
        }
    }
    if lo.x > hi.x {
        return BoxStats { min: [0.0; 3], max: [0.0; 3] };
    }
    BoxStats { min: lo.to_array().map(short_f64), max: hi.to_array().map(short_f64) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::MeshStats;
    use crate::testing::{cube, single_part};

    #[test]
    fn a_closed_cube_has_nothing_and_a_volume() {
        let d = defects(&cube(1.0, Vec3::ZERO), &[]);
        assert_eq!(d.counts(), DefectCounts::default());
        assert_eq!(d.groups.len(), 6);
        assert_eq!(d.volume.volume, Some(1.0));
        assert!(d.volume.blocked_by.is_empty());
    }

    #[test]
    fn an_open_and_flipped_cube_names_both_blockers() {
        let c = cube(1.0, Vec3::ZERO);
        let mut t = c.triangles().to_vec();
        t.remove(0); // a hole: three boundary edges
        t[0] = [t[0][0], t[0][2], t[0][1]]; // a flipped neighbour
        let m = single_part(c.positions().to_vec(), t);
        let d = defects(&m, &[]);
        let s = MeshStats::of(&m);
        assert_eq!(d.volume.blocked_by, vec![DefectKind::BoundaryLoop, DefectKind::InconsistentEdge]);
        assert_eq!(d.volume.reason, s.volume_reason);
        assert_eq!(d.counts().inconsistent_edges, s.inconsistent_edges);
        let boundary: usize = d.group(DefectKind::BoundaryLoop).iter().map(|l| l.triangles.len()).sum();
        assert_eq!(boundary, s.boundary_edges, "every boundary edge on one loop");
        // Each item frames its triangles.
        for g in &d.groups {
            for item in &g.items {
                assert!(!item.triangles.is_empty());
                assert!((0..3).all(|k| item.bbox.min[k] <= item.bbox.max[k]));
            }
        }
    }

    #[test]
    fn degenerate_triangles_say_which_kind() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(2., 0., 0.)];
        let m = single_part(p, vec![[0, 1, 2], [0, 1, 3], [0, 0, 2]]);
        let d = defects(&m, &[]);
        let deg = d.group(DefectKind::DegenerateTriangle);
        assert_eq!(deg.iter().map(|x| (x.triangles[0], x.detail)).collect::<Vec<_>>(), vec![(1, 0), (2, 1)]);
        assert_eq!(deg.len(), MeshStats::of(&m).degenerate_triangles);
    }

    #[test]
    fn self_intersecting_pairs_are_framed() {
        let c = cube(1.0, Vec3::ZERO);
        let d = defects(&c, &[[0, 5]]);
        let pairs = d.group(DefectKind::SelfIntersection);
        assert_eq!(pairs.len(), 1);
        assert_eq!(pairs[0].triangles, vec![0, 5]);
        assert_eq!(pairs[0].bbox.min, [0.0; 3]);
    }
}
