//! Edge table: how many triangles walk each undirected edge in each direction, in CSR form
//! (row = the lower vertex id, items sorted by the higher one), and the counts derived from it.
//!
//! What counts as an edge:
//! - A triangle with a repeated vertex index (`f 1 1 2`, or two corners welded into one) is
//!   *collapsed*: it has no interior and no edges of its own, so it is left out of the table
//!   entirely and only counted. Before, its `a→b` and `b→a` paired up with each other and made
//!   a lone collapsed triangle look closed, or pushed real edges over two uses (spider.obj's
//!   16 "non-manifold" edges all came from its 56 collapsed triangles).
//! - A zero-area *sliver* with three distinct vertices (collinear corners) stays in the table.
//!   It is real connectivity: fan triangulation of a polygon with collinear corners makes them,
//!   and a sliver is what joins an edge `a–c` to the split edges `a–b`, `b–c` at a T-junction
//!   (wallhole.obj's 11 slivers close the seams around its hole exactly this way; drop them
//!   and 27 edges open). Its determinant is zero, so it adds no volume either way. Slivers are
//!   reported as degenerate triangles by the stats, not treated as holes.
//!
//! Closed means no boundary edge: every edge has at least two uses. Manifoldness (exactly two)
//! is reported, not required; whether a volume exists is decided by the direction balance of
//! each edge (see `volume`).

use crate::mesh::Mesh;

/// One undirected edge `lo–hi` (`lo < hi`) with how often triangles walk it each way.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Edge {
    pub hi: u32,
    /// Uses as `lo → hi`.
    pub forward: u32,
    /// Uses as `hi → lo`.
    pub backward: u32,
}

impl Edge {
    pub fn uses(&self) -> u32 {
        self.forward + self.backward
    }
}

/// Every undirected edge once, grouped by its lower vertex: `row(lo)` lists the edges
/// `lo–hi` with `hi > lo`, sorted by `hi`. Collapsed triangles are left out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EdgeTable {
    offsets: Vec<u32>,
    edges: Vec<Edge>,
    collapsed_triangles: usize,
}

impl EdgeTable {
    pub fn of(mesh: &Mesh) -> EdgeTable {
        // Items pack the higher vertex shifted left once with the low bit saying "walked
        // lo → hi": in a u32 (half the scratch memory and a faster row sort) whenever the ids
        // leave that bit free, which every mesh under LIMITS does.
        if mesh.positions().len() < 1 << 31 {
            Self::build::<u32>(mesh)
        } else {
            Self::build::<u64>(mesh)
        }
    }

    fn build<T: Copy + Ord + Default + TryFrom<u64> + Into<u64>>(mesh: &Mesh) -> EdgeTable {
        let n = mesh.positions().len();
        let mut table = Rows { offsets: Vec::with_capacity(n + 1), edges: Vec::new() };
        table.offsets.push(0u32);
        let collapsed = walk_edges::<T>(mesh, &mut table);
        let Rows { offsets, mut edges } = table;
        edges.shrink_to_fit();
        EdgeTable { offsets, edges, collapsed_triangles: collapsed }
    }

    /// The edges `lo–hi` with `hi > lo`.
    pub fn row(&self, lo: usize) -> &[Edge] {
        &self.edges[self.offsets[lo] as usize..self.offsets[lo + 1] as usize]
    }

    pub fn rows(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// All edges as `(lo, edge)`, by increasing `lo` then `hi`.
    pub fn iter(&self) -> impl Iterator<Item = (u32, &Edge)> + '_ {
        (0..self.rows()).flat_map(move |lo| self.row(lo).iter().map(move |e| (lo as u32, e)))
    }

    /// The edge between two vertices, in either order.
    pub fn find(&self, a: u32, b: u32) -> Option<&Edge> {
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if lo as usize >= self.rows() {
            return None;
        }
        let row = self.row(lo as usize);
        row.binary_search_by_key(&hi, |e| e.hi).ok().map(|i| &row[i])
    }

    pub fn len(&self) -> usize {
        self.edges.len()
    }

    pub fn is_empty(&self) -> bool {
        self.edges.is_empty()
    }

    /// Heap bytes: row offsets (4 per vertex) and edges (12 each, about 1.5 per triangle).
    pub fn heap_bytes(&self) -> usize {
        self.offsets.capacity() * 4 + self.edges.capacity() * std::mem::size_of::<Edge>()
    }

    /// Triangles with a repeated vertex index, which the table leaves out.
    pub fn collapsed_triangles(&self) -> usize {
        self.collapsed_triangles
    }
}

/// Triangles (or rows) per call of the loops below.
const CHUNK: usize = 1 << 15;

/// What the rows' edges go to, row after row: the table's arrays, or only the counts.
trait EdgeSink {
    /// Room for about `edges` edges.
    fn reserve(&mut self, edges: usize);
    fn edge(&mut self, e: Edge);
    fn row_end(&mut self);
}

/// The table's CSR arrays.
struct Rows {
    offsets: Vec<u32>,
    edges: Vec<Edge>,
}

impl EdgeSink for Rows {
    fn reserve(&mut self, edges: usize) {
        self.edges.reserve_exact(edges);
    }

    #[inline]
    fn edge(&mut self, e: Edge) {
        self.edges.push(e);
    }

    #[inline]
    fn row_end(&mut self) {
        self.offsets.push(self.edges.len() as u32);
    }
}

impl EdgeSink for Topology {
    fn reserve(&mut self, _: usize) {}

    #[inline]
    fn edge(&mut self, e: Edge) {
        self.edges += 1;
        match e.uses() {
            1 => self.boundary_edges += 1,
            2 => {}
            _ => self.non_manifold_edges += 1,
        }
        if e.uses() >= 2 && e.forward != e.backward {
            self.inconsistent_edges += 1;
        }
    }

    #[inline]
    fn row_end(&mut self) {}
}

/// Every undirected edge of `mesh` once, by increasing `lo` then `hi`, into `sink`; returns
/// the collapsed triangles, which have none.
fn walk_edges<T: Copy + Ord + Default + TryFrom<u64> + Into<u64>>(mesh: &Mesh, sink: &mut impl EdgeSink) -> usize {
    let n = mesh.positions().len();
    let tris = mesh.triangles();
    // Counting sort by the lower vertex, then a small sort per row: linear in the mesh
    // instead of one global sort of 3 keys per triangle. Each loop runs in chunks, one call
    // each, so a fresh WASM instance runs all but the first in optimised code (V8 tiers a
    // function up only between calls).
    let mut counts = vec![0u32; n + 1];
    let collapsed = count_rows_in_chunks(tris, &mut counts);
    for i in 1..counts.len() {
        counts[i] += counts[i - 1];
    }
    let total = counts[n] as usize;
    let mut fill = counts.clone();
    let mut items = vec![T::default(); total];
    for c in tris.chunks(CHUNK) {
        fill_rows(c, &mut fill, |slot, item| items[slot] = T::try_from(item).unwrap_or_default());
    }
    drop(fill);
    sink.reserve(total / 2 + 1);
    merge_rows_in_chunks(&mut items, &counts, sink);
    collapsed
}

fn count_rows_in_chunks(tris: &[[u32; 3]], counts: &mut [u32]) -> usize {
    tris.chunks(CHUNK).map(|c| count_rows(c, counts)).sum()
}

/// Merges every row of `bounds` (row `i` is `items[bounds[i] - bounds[0]..bounds[i + 1] - bounds[0]]`)
/// into `sink`, `CHUNK` rows a call.
fn merge_rows_in_chunks<T: Copy + Ord + Into<u64>>(items: &mut [T], bounds: &[u32], sink: &mut impl EdgeSink) {
    let rows = bounds.len().saturating_sub(1);
    let base = bounds.first().copied().unwrap_or(0);
    for r0 in (0..rows).step_by(CHUNK) {
        let b = &bounds[r0..=(r0 + CHUNK).min(rows)];
        let (start, end) = ((b[0] - base) as usize, (b[b.len() - 1] - base) as usize);
        merge_rows(&mut items[start..end], b, sink);
    }
}

/// Most pieces [`counts_on_pool`] cuts a mesh into: each keeps a row count per vertex (4 bytes
/// a vertex, about 2 a triangle), so more would cost memory for cores this machine kind lacks.
const MAX_PARTS: usize = 4;

/// [`walk_edges`]'s counts with the work cut into `parts`: the triangles in `parts` ranges,
/// each counted and filled into its own rows' slots (part `k`'s items of a row follow part
/// `k − 1`'s), then the rows merged in `parts` ranges. A row's items are sorted before they
/// are merged, so whatever part wrote which slot, every row — and so every count — is the one
/// pass's; the counts are sums, the same in any order. Part 0 runs on the calling thread.
fn counts_on_pool(tris: &[[u32; 3]], n: usize, parts: usize) -> Topology {
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};
    let parts = parts.max(1);
    let pieces = crate::par::ranges(tris.len(), tris.len().div_ceil(parts).max(1));
    let counted: Vec<(Vec<u32>, usize)> = on_parts(pieces.clone(), |r| {
        let mut counts = vec![0u32; n + 1];
        let collapsed = count_rows_in_chunks(&tris[r], &mut counts);
        (counts, collapsed)
    });
    let collapsed = counted.iter().map(|c| c.1).sum();
    let mut fills: Vec<Vec<u32>> = counted.into_iter().map(|c| c.0).collect();
    // Row starts, and each part's first slot in every row (where its count was).
    let mut bounds = vec![0u32; n + 1];
    for r in 0..n {
        let mut at = bounds[r];
        for fill in &mut fills {
            let count = fill[r + 1];
            fill[r] = at;
            at += count;
        }
        bounds[r + 1] = at;
    }
    let items: Vec<AtomicU32> = (0..bounds[n]).map(|_| AtomicU32::new(0)).collect();
    on_parts(pieces.into_iter().zip(fills).collect(), |(r, mut fill)| {
        for c in tris[r].chunks(CHUNK) {
            fill_rows(c, &mut fill, |slot, item| items[slot].store(item as u32, Relaxed));
        }
    });
    let mut items: Vec<u32> = items.into_iter().map(AtomicU32::into_inner).collect();
    // The rows in `parts` ranges, each with its slice of the items.
    let mut rest: &mut [u32] = &mut items;
    let mut slices = Vec::with_capacity(parts);
    for rows in crate::par::ranges(n, n.div_ceil(parts).max(1)) {
        let b = &bounds[rows.start..=rows.end];
        let (here, after) = rest.split_at_mut((b[b.len() - 1] - b[0]) as usize);
        rest = after;
        slices.push((here, b));
    }
    let merged = on_parts(slices, |(items, b)| {
        let mut topo = Topology::default();
        merge_rows_in_chunks(items, b, &mut topo);
        topo
    });
    let mut topo = merged.iter().fold(Topology::default(), |sum, t| sum.plus(t));
    topo.collapsed_triangles = collapsed;
    topo
}

/// `f` over `items`, the first on the calling thread (a thread that only waited for the pool
/// would leave a core idle) and the rest on the pool, the results in order.
fn on_parts<T: Send, R: Send>(mut items: Vec<T>, f: impl Fn(T) -> R + Sync + Send) -> Vec<R> {
    if items.is_empty() {
        return Vec::new();
    }
    let rest = items.split_off(1);
    let first = items.pop().expect("one item");
    let (a, mut b) = crate::par::join(|| f(first), || crate::par::map(rest, &f));
    b.insert(0, a);
    b
}

/// Adds each edge of `tris` to its lower vertex's row count (`counts[lo + 1]`); returns the
/// collapsed triangles, which have none.
#[inline(never)]
fn count_rows(tris: &[[u32; 3]], counts: &mut [u32]) -> usize {
    let mut collapsed = 0;
    for &[a, b, c] in tris {
        if a == b || b == c || c == a {
            collapsed += 1;
            continue;
        }
        counts[a.min(b) as usize + 1] += 1;
        counts[b.min(c) as usize + 1] += 1;
        counts[c.min(a) as usize + 1] += 1;
    }
    collapsed
}

/// Puts each edge of `tris` into its row's next free slot (`put(slot, item)`): the higher
/// vertex shifted left once, the low bit saying "walked lo → hi".
#[inline(never)]
fn fill_rows(tris: &[[u32; 3]], fill: &mut [u32], mut put: impl FnMut(usize, u64)) {
    for &[a, b, c] in tris {
        if a == b || b == c || c == a {
            continue;
        }
        for (x, y) in [(a, b), (b, c), (c, a)] {
            let (lo, hi, forward) = if x < y { (x, y, 1) } else { (y, x, 0) };
            let slot = &mut fill[lo as usize];
            put(*slot as usize, u64::from(hi) << 1 | forward);
            *slot += 1;
        }
    }
}

/// Sorts the rows `bounds` delimits (row `i`: `items[bounds[i] - bounds[0]..bounds[i + 1] - bounds[0]]`)
/// and merges each into its edges with their use counts.
#[inline(never)]
fn merge_rows<T: Copy + Ord + Into<u64>>(items: &mut [T], bounds: &[u32], sink: &mut impl EdgeSink) {
    let base = bounds[0];
    for w in bounds.windows(2) {
        let row = &mut items[(w[0] - base) as usize..(w[1] - base) as usize];
        row.sort_unstable();
        let item = |i: usize| -> u64 { row[i].into() };
        let mut i = 0;
        while i < row.len() {
            let hi = (item(i) >> 1) as u32;
            let mut e = Edge { hi, forward: 0, backward: 0 };
            while i < row.len() && (item(i) >> 1) as u32 == hi {
                if item(i) & 1 == 1 {
                    e.forward += 1;
                } else {
                    e.backward += 1;
                }
                i += 1;
            }
            sink.edge(e);
        }
        sink.row_end();
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Topology {
    /// Distinct undirected edges (collapsed triangles excluded).
    pub edges: usize,
    /// Edges with exactly one incident triangle.
    pub boundary_edges: usize,
    /// Edges with more than two incident triangles (information: a volume may still exist).
    pub non_manifold_edges: usize,
    /// Edges with two or more uses that are not walked equally often in each direction: two
    /// neighbours disagreeing on orientation, or an odd number of sheets meeting. With any of
    /// them the divergence theorem gives no volume, even if no edge is open.
    pub inconsistent_edges: usize,
    /// Triangles with a repeated vertex index: no edges, no area, left out of the table.
    pub collapsed_triangles: usize,
}

impl Topology {
    /// The counts as the edge table's rows are merged, without keeping the table (its edges
    /// are 18 bytes a triangle the stats would build only to count).
    pub fn of(mesh: &Mesh) -> Topology {
        let (n, tris) = (mesh.positions().len(), mesh.triangles());
        let threads = crate::par::threads();
        if threads > 1 && tris.len() >= 2 * CHUNK && n < 1 << 31 {
            return counts_on_pool(tris, n, threads.min(MAX_PARTS));
        }
        let mut topo = Topology::default();
        let collapsed = if mesh.positions().len() < 1 << 31 {
            walk_edges::<u32>(mesh, &mut topo)
        } else {
            walk_edges::<u64>(mesh, &mut topo)
        };
        Topology { collapsed_triangles: collapsed, ..topo }
    }

    fn plus(self, o: &Topology) -> Topology {
        Topology {
            edges: self.edges + o.edges,
            boundary_edges: self.boundary_edges + o.boundary_edges,
            non_manifold_edges: self.non_manifold_edges + o.non_manifold_edges,
            inconsistent_edges: self.inconsistent_edges + o.inconsistent_edges,
            collapsed_triangles: self.collapsed_triangles + o.collapsed_triangles,
        }
    }

    pub fn from_edges(table: &EdgeTable) -> Topology {
        let mut topo = Topology { collapsed_triangles: table.collapsed_triangles(), ..Topology::default() };
        for &e in &table.edges {
            topo.edge(e);
        }
        topo
    }

    /// No boundary edge (and at least one edge): the surface has no hole. It may still be
    /// non-manifold or inconsistently oriented; see `has_balanced_edges`.
    pub fn is_closed(&self) -> bool {
        self.edges > 0 && self.boundary_edges == 0
    }

    /// Closed, and every edge walked equally often in each direction: the divergence theorem
    /// gives a well-defined enclosed volume.
    pub fn has_balanced_edges(&self) -> bool {
        self.is_closed() && self.inconsistent_edges == 0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Part;
    use glam::Vec3;

    fn mesh(tris: Vec<[u32; 3]>) -> Mesh {
        let n = tris.iter().flatten().copied().max().map_or(0, |m| m + 1);
        let positions = (0..n).map(|i| Vec3::new(i as f32, (i * i) as f32, (i % 3) as f32)).collect();
        let parts = vec![0; tris.len()];
        Mesh::new(positions, tris, parts, vec![Part { name: None, color: None }]).unwrap()
    }

    const TETRA: [[u32; 3]; 4] = [[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];

    #[test]
    fn closed_tetrahedron() {
        let t = Topology::of(&mesh(TETRA.to_vec()));
        assert_eq!(
            t,
            Topology {
                edges: 6,
                boundary_edges: 0,
                non_manifold_edges: 0,
                inconsistent_edges: 0,
                collapsed_triangles: 0
            }
        );
        assert!(t.is_closed() && t.has_balanced_edges());
    }

    #[test]
    fn single_triangle_is_all_boundary() {
        let t = Topology::of(&mesh(vec![[0, 1, 2]]));
        assert_eq!(t.boundary_edges, 3);
        assert!(!t.is_closed());
    }

    #[test]
    fn three_triangles_on_one_edge_are_non_manifold() {
        let t = Topology::of(&mesh(vec![[0, 1, 2], [1, 0, 3], [0, 1, 4]]));
        assert_eq!(t.non_manifold_edges, 1);
        assert_eq!(t.boundary_edges, 6);
        assert_eq!(t.inconsistent_edges, 1, "three uses never balance");
    }

    #[test]
    fn flipped_neighbour_is_inconsistent() {
        let t = Topology::of(&mesh(vec![[0, 1, 2], [0, 1, 3]]));
        assert_eq!(t.inconsistent_edges, 1);
        let t = Topology::of(&mesh(vec![[0, 1, 2], [1, 0, 3]]));
        assert_eq!(t.inconsistent_edges, 0);
    }

    /// Regression (issue 5, defect 1): a collapsed triangle's `a→b` and `b→a` used to pair up
    /// into one "closed" edge.
    #[test]
    fn collapsed_triangles_have_no_edges() {
        let t = Topology::of(&mesh(vec![[0, 0, 1]]));
        assert_eq!(t.edges, 0);
        assert_eq!(t.collapsed_triangles, 1);
        assert!(!t.is_closed(), "no edges is not a closed surface");
    }

    /// Regression (issue 5, defect 1): a collapsed triangle on a tetrahedron's edge pushed
    /// that edge to four uses (non-manifold).
    #[test]
    fn collapsed_triangle_on_a_closed_surface_changes_nothing() {
        let mut tris = TETRA.to_vec();
        tris.push([0, 1, 0]);
        let t = Topology::of(&mesh(tris));
        assert_eq!(t.edges, 6);
        assert_eq!((t.boundary_edges, t.non_manifold_edges, t.inconsistent_edges), (0, 0, 0));
        assert_eq!(t.collapsed_triangles, 1);
        assert!(t.has_balanced_edges());
    }

    #[test]
    fn four_uses_two_each_way_are_balanced() {
        // Two tetrahedra hinged on the edge 0–1: non-manifold, but watertight and balanced.
        let tetra = |a: u32, b: u32, c: u32, d: u32| [[a, c, b], [a, b, d], [b, c, d], [a, d, c]];
        let tris: Vec<[u32; 3]> = tetra(0, 1, 2, 3).into_iter().chain(tetra(0, 1, 5, 4)).collect();
        let t = Topology::of(&mesh(tris));
        assert_eq!(t.non_manifold_edges, 1);
        assert_eq!(t.inconsistent_edges, 0);
        assert!(t.is_closed() && t.has_balanced_edges());
    }

    #[test]
    fn table_rows_are_sorted_and_findable() {
        let table = EdgeTable::of(&mesh(TETRA.to_vec()));
        assert_eq!(table.len(), 6);
        assert_eq!(table.row(0).iter().map(|e| e.hi).collect::<Vec<_>>(), vec![1, 2, 3]);
        let e = table.find(2, 0).unwrap();
        assert_eq!((e.forward, e.backward), (1, 1));
        assert!(table.find(0, 0).is_none());
        assert_eq!(table.iter().count(), 6);
    }

    /// Counting while the rows merge is counting the table's edges: the shared models, and
    /// meshes with collapsed, flipped and non-manifold triangles.
    #[test]
    fn counts_without_the_table_are_the_table_counts() {
        let mut meshes: Vec<Mesh> =
            ["spider.obj", "car-infiniti-q50.obj", "wallhole.obj", "regr01.obj", "armadillo.obj"]
                .iter()
                .filter_map(|f| crate::testing::load_model(f))
                .collect();
        meshes.push(mesh(vec![[0, 1, 2], [1, 0, 3], [0, 1, 4], [0, 0, 1], [2, 1, 0], [4, 4, 4]]));
        meshes.push(mesh((0..3 * CHUNK as u32).map(|i| [i % 97, (i * 7 + 1) % 97, (i * 13 + 5) % 97]).collect()));
        meshes.push(mesh(vec![]));
        for m in &meshes {
            let want = Topology::from_edges(&EdgeTable::of(m));
            assert_eq!(Topology::of(m), want);
            // The pool's cut, at every part count (here one after the other).
            for parts in 1..=5 {
                assert_eq!(counts_on_pool(m.triangles(), m.positions().len(), parts), want, "{parts} parts");
            }
        }
    }

    #[test]
    fn empty_mesh_is_not_closed() {
        assert!(!Topology::of(&mesh(vec![])).is_closed());
    }

    /// Goal 5 of issue 14: what stays resident per triangle for a loaded mesh, its edge table
    /// and its BVH, per structure (`cargo test --lib resident -- --nocapture` prints them), on a
    /// closed torus loaded through the OBJ path (so capacities are the loader's).
    #[test]
    fn resident_bytes_per_triangle() {
        use std::fmt::Write as _;
        let (nu, nv) = (250, 200);
        let mut obj = String::new();
        for i in 0..nu {
            for j in 0..nv {
                let (u, v) =
                    (i as f32 / nu as f32 * std::f32::consts::TAU, j as f32 / nv as f32 * std::f32::consts::TAU);
                let r = 2.0 + 0.6 * v.cos();
                let _ = writeln!(obj, "v {:.6} {:.6} {:.6}", r * u.cos(), r * u.sin(), 0.6 * v.sin());
            }
        }
        let id = |i: usize, j: usize| (i % nu) * nv + (j % nv) + 1;
        for i in 0..nu {
            for j in 0..nv {
                let _ = writeln!(
                    obj,
                    "f {} {} {}\nf {} {} {}",
                    id(i, j),
                    id(i + 1, j),
                    id(i + 1, j + 1),
                    id(i, j),
                    id(i + 1, j + 1),
                    id(i, j + 1)
                );
            }
        }
        let mesh = crate::obj::load(obj.as_bytes(), &Default::default(), &mut crate::Progress::none()).unwrap().mesh;
        let n = mesh.triangles().len() as f64;
        assert_eq!(n, (2 * nu * nv) as f64);
        let table = EdgeTable::of(&mesh);
        let bvh = crate::bvh::Bvh::build(&mesh);
        let per = |bytes: usize| bytes as f64 / n;
        let (m, e, b) = (per(mesh.heap_bytes()), per(table.heap_bytes()), per(bvh.heap_bytes()));
        println!("resident B/triangle: mesh {m:.1}, edge table {e:.1}, BVH {b:.1}, sum {:.1}", m + e + b);
        // Positions (6) + triangles (12) + part and material ids (8).
        assert!(m <= 26.5, "mesh {m:.1} B/triangle");
        assert!(m + e + b <= 128.0, "mesh {m:.1} + edges {e:.1} + BVH {b:.1} B/triangle");
    }
}
