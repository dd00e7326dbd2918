//! The mesh as the QEM strategies see it while they collapse edges: built once, changed only
//! through [`State::try_collapse`], read through the plans.
//!
//! - Coordinates: the bbox centre moved to the origin and the longest side scaled to about 1 (by
//!   a power of two). Quadric costs then stay far from f32's range whatever the model's units
//!   (a model at 1e9 scale ordered its costs as infinities once), and a model far from the
//!   origin keeps its digits. The output keeps each unmoved vertex's input position bit for bit
//!   and gives each placed one the f32 nearest its placement in model units.
//! - Quadrics (`quadric.rs`), each triangle's plane weighted by its area. Boundary edges (one
//!   triangle) and part-border edges (two triangles of different parts) add a penalty plane
//!   through the edge, perpendicular to its triangle, weighted by `BORDER_WEIGHT`·|edge|².
//!   The reported error divides a cost by the total weight (area plus penalty weights): a
//!   weighted RMS distance to the merged planes.
//! - Vertex classes: *free* (interior of one part), *border* (on exactly two boundary or
//!   part-border edges and nothing else), *fixed* (border corners, vertices on non-manifold
//!   edges, vertices where parts meet at a point, every border vertex with `lock_border`, and
//!   the vertices the caller locks). A free vertex may go into anything; a border vertex only
//!   into a border or fixed neighbour along a border edge (so borders and part borders keep
//!   their shape and parts never merge); a fixed vertex never moves or goes; a collapse into a
//!   border/fixed vertex keeps its position.
//! - Placement: the quadric's regularised minimiser, snapped to the output's f32 grid before
//!   any guard looks at it, so the guards hold for the output exactly.
//! - Guards ([`State::try_collapse`]): the link condition (the common neighbours of the two
//!   vertices are exactly the edge's opposite vertices: no edge gets a third triangle), no
//!   triangle turns more than `max_normal_change_deg` (so none flips), no new triangle has
//!   (near) zero area, no duplicate triangle, no component vanishes.
//! - Flat arrays throughout: per-vertex triangle lists live in one `refs` array (a vertex's
//!   merged list is appended at its end), marks are stamped, not cleared: no allocation per
//!   collapse beyond the amortised growth of `refs`.
//! - Internal order: vertices along a Morton curve, triangles by their lowest vertex (see
//!   [`Renumbering`]); invisible outside.
//!
//! The state's parts, one file each: `order.rs` (the frame and the spatial renumbering),
//! `adjacency.rs` (the per-vertex triangle lists), `classes.rs` (vertex classes and border
//! planes), `plan.rs` (quadrics and the cost of a collapse), `step.rs` (one collapse: its
//! guards and its bookkeeping).

mod adjacency;
mod classes;
mod order;
mod plan;
mod step;

use super::attribute_cost::AttributeCost;
use super::collapse::{compact, has_repeat};
use super::quadric::Quadric;
use crate::mesh::{Aabb, Mesh};
use adjacency::vertex_lists;
use glam::{DVec3, Vec3};
pub(super) use order::{lowest, morton_order, prefix_sums, Frame, Renumbering};
use plan::face_quadrics;
pub(super) use plan::Plan;
pub(super) use step::Logged;

pub(super) const FREE: u8 = 0;
pub(super) const BORDER: u8 = 1;
pub(super) const FIXED: u8 = 2;

/// A live triangle of a vertex's list, with its corners (the guards and the collapse read
/// each list once).
type Corner = (u32, [u32; 3]);

#[derive(Clone)]
pub(super) struct State {
    /// Positions, normalised; each the image of `out`'s f32 position.
    pos: Vec<DVec3>,
    /// Positions in model units, as the output will have them.
    out: Vec<Vec3>,
    quad: Vec<Quadric>,
    class: Vec<u8>,
    /// Bumped by every collapse that moves or removes the vertex (the heap's staleness test).
    pub(super) version: Vec<u32>,
    tris: Vec<[u32; 3]>,
    part: Vec<u32>,
    alive: Vec<bool>,
    start: Vec<u32>,
    /// Entries of the vertex's list in `refs` (dead triangles included until compaction);
    /// 0 once the vertex is gone.
    count: Vec<u32>,
    refs: Vec<u32>,
    /// Live entries of `refs` when it was last compacted.
    compacted_refs: usize,
    mark: Vec<u32>,
    stamp: u32,
    /// Live triangles.
    pub(super) live: usize,
    cos_limit: f64,
    pub(super) frame: Frame,
    order: Renumbering,
    /// Scratch for [`State::try_collapse`]: the live triangles of keep and remove.
    keep_tris: Vec<Corner>,
    remove_tris: Vec<Corner>,
    /// Every collapse applied, in order, when asked for (`bound.rs` replays prefixes of it).
    pub(super) log: Option<Vec<Logged>>,
    /// The vertex each removed vertex went into (itself while live): with [`State::root`],
    /// which output vertex an input vertex became (`relax.rs`).
    parent: Vec<u32>,
    /// Attribute error added to every plan's cost (`attribute_cost.rs`); `None`: positions only.
    attr: Option<AttributeCost<f64>>,
}

impl State {
    /// The state of `mesh` (whose bbox is `bbox`) before any collapse: lists, quadrics,
    /// classes. `locked` are vertex ids of `mesh` that must neither move nor go.
    pub(super) fn new(
        mesh: &Mesh,
        bbox: &Aabb,
        lock_border: bool,
        locked: &[u32],
        region: Option<&[u32]>,
        max_normal_change_deg: f64,
    ) -> State {
        let nv = mesh.positions().len();
        let frame = Frame::of(bbox);
        let order = Renumbering::spatial(mesh, bbox);
        let tris: Vec<[u32; 3]> = order
            .tri_orig
            .iter()
            .map(|&t| mesh.triangles()[t as usize].map(|v| order.vertex_new[v as usize]))
            .collect();
        // Borders are kept between regions: the parts, or finer ones (`attributes::regions`).
        let region = region.unwrap_or(mesh.triangle_parts());
        let part: Vec<u32> = order.tri_orig.iter().map(|&t| region[t as usize]).collect();
        let alive: Vec<bool> = tris.iter().map(|t| !has_repeat(t)).collect();
        let live = alive.iter().filter(|&&a| a).count();

        let (start, count, refs) = vertex_lists(&tris, &alive, nv);
        let out: Vec<Vec3> = order.vertex_old.iter().map(|&v| mesh.positions()[v as usize]).collect();
        let pos: Vec<DVec3> = out.iter().map(|&p| frame.inward(p)).collect();
        let quad = face_quadrics(&pos, &tris, &alive);
        let cos_limit = max_normal_change_deg.to_radians().cos().min(1.0 - 1e-9);
        let compacted_refs = refs.len();
        let mut st = State {
            pos,
            out,
            quad,
            class: vec![FREE; nv],
            version: vec![0; nv],
            tris,
            part,
            alive,
            start,
            count,
            refs,
            compacted_refs,
            mark: vec![0; nv],
            stamp: 0,
            live,
            cos_limit,
            frame,
            order,
            keep_tris: Vec::with_capacity(32),
            remove_tris: Vec::with_capacity(32),
            log: None,
            parent: (0..nv as u32).collect(),
            attr: None,
        };
        st.classify(lock_border);
        for &v in locked {
            if let Some(&new) = st.order.vertex_new.get(v as usize) {
                st.class[new as usize] = FIXED;
            }
        }
        st
    }

    /// Vertices of the vertex array (live or gone).
    pub(super) fn vertices(&self) -> u32 {
        self.pos.len() as u32
    }

    /// Whether `v` is still in the mesh.
    pub(super) fn is_live(&self, v: u32) -> bool {
        self.count[v as usize] != 0
    }

    /// The mesh's id of vertex `v`.
    pub(super) fn input_id(&self, v: u32) -> u32 {
        self.order.vertex_old[v as usize]
    }

    /// Input vertex `v`'s position (the state's coordinates; `v` in its numbering).
    pub(super) fn input_position(&self, mesh: &Mesh, v: u32) -> DVec3 {
        self.frame.inward(mesh.positions()[self.input_id(v) as usize])
    }

    pub(super) fn quadric(&self, v: u32) -> &Quadric {
        &self.quad[v as usize]
    }

    pub(super) fn position(&self, v: u32) -> DVec3 {
        self.pos[v as usize]
    }

    /// Whether `v` may move (neither border nor fixed).
    pub(super) fn is_free(&self, v: u32) -> bool {
        self.class[v as usize] == FREE
    }

    /// The simplified mesh: live triangles in the input's order, over the vertices they use (in
    /// the input's order).
    pub(super) fn to_mesh(&self, mesh: &Mesh) -> Mesh {
        let mut pos = mesh.positions().to_vec();
        for (new, &old) in self.order.vertex_old.iter().enumerate() {
            pos[old as usize] = self.out[new];
        }
        let n = self.tris.len();
        let mut tris = vec![[0u32; 3]; n];
        let mut alive = vec![false; n];
        for (t, &orig) in self.order.tri_orig.iter().enumerate() {
            tris[orig as usize] = self.tris[t].map(|v| self.order.vertex_old[v as usize]);
            alive[orig as usize] = self.alive[t];
        }
        compact(mesh, &pos, &tris, &alive)
    }
}

/// The running totals of one simplification, shared by the batched passes and the heap.
pub(super) struct Run {
    pub(super) collapses: usize,
    /// Largest error estimate of a collapse made, normalised units.
    pub(super) max_err: f64,
    /// Some collapse was passed over because its error exceeded `max_error`.
    pub(super) skipped_for_error: bool,
    /// Live triangles at the start (for progress).
    pub(super) live_in: usize,
    /// The error-vs-triangles curve so far.
    pub(super) curve: super::curve::ErrorCurve,
}
