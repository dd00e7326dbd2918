//! Vertex → triangle lists in one flat CSR array, rebuilt from the index buffer at the start of
//! every pass. A pass collapses at most one edge per vertex (`collapse.rs`), so a vertex the
//! pass may still touch has its pass-start list with the pass's remap applied: the guards read
//! this table through the remap, nothing rewrites it.

/// `tris[offsets[v]..offsets[v + 1]]`: the slots (in the pass's index buffer) of `v`'s triangles.
#[derive(Default)]
pub(super) struct Adjacency {
    offsets: Vec<u32>,
    tris: Vec<u32>,
}

impl Adjacency {
    /// The lists of `indices` over `nv` vertices; the arrays keep their capacity across passes.
    #[inline(never)]
    pub(super) fn rebuild(&mut self, nv: usize, indices: &[[u32; 3]]) {
        self.offsets.clear();
        self.offsets.resize(nv + 1, 0);
        for tri in indices {
            for &v in tri {
                self.offsets[v as usize + 1] += 1;
            }
        }
        for v in 0..nv {
            self.offsets[v + 1] += self.offsets[v];
        }
        self.tris.clear();
        self.tris.resize(indices.len() * 3, 0);
        // Fill from the back so `offsets[v]` ends where it started (no copy of the offsets).
        for (t, tri) in indices.iter().enumerate().rev() {
            for &v in tri.iter().rev() {
                let o = &mut self.offsets[v as usize + 1];
                *o -= 1;
                self.tris[*o as usize] = t as u32;
            }
        }
        // Now `offsets[v + 1]` is the start of `v`'s list: shift down by one.
        self.offsets.copy_within(1.., 0);
        self.offsets[nv] = self.tris.len() as u32;
    }

    #[inline]
    pub(super) fn of(&self, v: u32) -> &[u32] {
        let v = v as usize;
        &self.tris[self.offsets[v] as usize..self.offsets[v + 1] as usize]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lists_every_triangle_of_every_vertex_in_order() {
        let mut a = Adjacency::default();
        let tris = [[0, 1, 2], [2, 1, 3], [3, 4, 2]];
        a.rebuild(6, &tris);
        assert_eq!(a.of(0), &[0]);
        assert_eq!(a.of(1), &[0, 1]);
        assert_eq!(a.of(2), &[0, 1, 2]);
        assert_eq!(a.of(3), &[1, 2]);
        assert_eq!(a.of(4), &[2]);
        assert!(a.of(5).is_empty(), "an unused vertex has no triangles");
        a.rebuild(3, &tris[..1]);
        assert_eq!((a.of(0), a.of(2)), (&[0u32][..], &[0u32][..]));
    }
}
