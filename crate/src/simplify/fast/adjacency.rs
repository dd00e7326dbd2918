//! Vertex → triangle lists in one flat CSR array, rebuilt from the index buffer at the start of
//! every pass. A pass collapses at most one edge per vertex (`collapse.rs`), so a vertex the
//! pass may still touch has its pass-start list with the pass's remap applied: the guards read
//! this table through the remap, nothing rewrites it.
//!
//! Each entry of `v`'s list is the other two corners of one of its triangles in cyclic order
//! (`[v, a, b]` is the triangle): the guards walk a vertex's ring from this array alone, with no
//! trip through the index buffer (meshoptimizer's edge adjacency). The triangle's slot sits in
//! a parallel array, read only where its region matters and filled only when asked (a mesh of
//! one region never needs it after classification: 7% of a pass's time was filling it).

use super::candidates::sized;
use crate::simplify::state::prefix_sums;

/// `ring[offsets[v]..offsets[v + 1]]`: `v`'s triangles as `[a, b]` (the triangle `[v, a, b]`),
/// `slot[..]` the same range's slots in the pass's index buffer.
#[derive(Default)]
pub(super) struct Adjacency {
    offsets: Vec<u32>,
    ring: Vec<[u32; 2]>,
    slot: Vec<u32>,
}

impl Adjacency {
    /// The lists of `indices` over `nv` vertices, with the slots if `with_slots`; the arrays
    /// keep their capacity across passes.
    #[inline(never)]
    pub(super) fn rebuild(&mut self, nv: usize, indices: &[[u32; 3]], with_slots: bool) {
        // Counted one entry up and summed, `offsets[v + 1]` is where `v`'s list starts; the
        // fill moves it to where the list ends, which is where `v + 1`'s starts: the starts
        // end one entry down with no copy (the last entry is left over).
        self.offsets.clear();
        self.offsets.resize(nv + 2, 0);
        for tri in indices {
            for &v in tri {
                self.offsets[v as usize + 2] += 1;
            }
        }
        prefix_sums(&mut self.offsets);
        // Every entry is written below.
        sized(&mut self.ring, indices.len() * 3, [0; 2]);
        if with_slots {
            sized(&mut self.slot, indices.len() * 3, 0);
            for (t, &[x, y, z]) in indices.iter().enumerate() {
                for (v, pair) in [(x, [y, z]), (y, [z, x]), (z, [x, y])] {
                    let o = &mut self.offsets[v as usize + 1];
                    self.ring[*o as usize] = pair;
                    self.slot[*o as usize] = t as u32;
                    *o += 1;
                }
            }
        } else {
            self.slot.clear();
            for &[x, y, z] in indices {
                for (v, pair) in [(x, [y, z]), (y, [z, x]), (z, [x, y])] {
                    let o = &mut self.offsets[v as usize + 1];
                    self.ring[*o as usize] = pair;
                    *o += 1;
                }
            }
        }
    }

    #[inline]
    fn range(&self, v: u32) -> std::ops::Range<usize> {
        let v = v as usize;
        self.offsets[v] as usize..self.offsets[v + 1] as usize
    }

    /// `v`'s triangles as the other two corners, in cyclic order.
    #[inline]
    pub(super) fn ring(&self, v: u32) -> &[[u32; 2]] {
        &self.ring[self.range(v)]
    }

    /// Where `v`'s list starts (`ahead.rs` reads it early).
    #[inline]
    pub(super) fn start(&self, v: u32) -> u32 {
        self.offsets[v as usize]
    }

    /// The first corner of `v`'s first triangle, or 0 without one (`ahead.rs`).
    #[inline]
    pub(super) fn first(&self, v: u32) -> u32 {
        self.ring.get(self.offsets[v as usize] as usize).map_or(0, |p| p[0])
    }

    /// `v`'s triangles as slots, in the order of [`Adjacency::ring`] (empty if built without).
    #[inline]
    pub(super) fn slots(&self, v: u32) -> &[u32] {
        if self.slot.is_empty() {
            return &[];
        }
        &self.slot[self.range(v)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_every_triangle_of_every_vertex_in_order_with_its_other_corners() {
        let mut a = Adjacency::default();
        let tris = [[0, 1, 2], [2, 1, 3], [3, 4, 2]];
        a.rebuild(6, &tris, true);
        assert_eq!(a.slots(0), &[0]);
        assert_eq!(a.slots(1), &[0, 1]);
        assert_eq!(a.slots(2), &[0, 1, 2]);
        assert_eq!(a.slots(3), &[1, 2]);
        assert_eq!(a.slots(4), &[2]);
        assert_eq!(a.ring(2), &[[0, 1], [1, 3], [3, 4]]);
        assert_eq!(a.ring(1), &[[2, 0], [3, 2]]);
        assert!(a.slots(5).is_empty() && a.ring(5).is_empty(), "an unused vertex has no triangles");
        assert_eq!((a.start(0), a.start(1), a.start(2), a.start(3)), (0, 1, 3, 6));
        // Vertex 3's ring is [[2, 1], [4, 2]]: its first corner is 2.
        assert_eq!((a.first(1), a.first(3), a.first(5)), (2, 2, 0), "0 where there is no triangle");
        a.rebuild(3, &tris[..1], true);
        assert_eq!((a.slots(0), a.slots(2)), (&[0u32][..], &[0u32][..]));
        assert_eq!(a.ring(2), &[[0, 1]]);
        a.rebuild(6, &tris, false);
        assert_eq!(a.ring(2), &[[0, 1], [1, 3], [3, 4]]);
        assert!(a.slots(2).is_empty(), "no slots unless asked");
    }
}
