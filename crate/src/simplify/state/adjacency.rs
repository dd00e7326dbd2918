//! The per-vertex triangle lists (one flat `refs` array, a merged list appended at its end)
//! and the walks over them.

use super::{Corner, State};

impl State {
    pub(super) fn list(&self, v: u32) -> std::ops::Range<usize> {
        let s = self.start[v as usize] as usize;
        s..s + self.count[v as usize] as usize
    }

    pub(super) fn next_stamp(&mut self, n: u32) -> u32 {
        if self.stamp > u32::MAX - 8 {
            self.mark.fill(0);
            self.stamp = 0;
        }
        let s = self.stamp + 1;
        self.stamp += n;
        s
    }

    /// The neighbours `u` of `v` over its live triangles that `keep(u)` accepts, each once, in
    /// the order its list meets them. This is the one loop that enumerates edges: with `u < v`
    /// as `v` runs over all vertices, every edge once (the first batched pass, the heap), from
    /// its higher end, so walking `v` upwards the lower neighbours' quadrics and triangles were
    /// just visited and are still in the cache (in the spatial order, neighbours are close by);
    /// around a changed vertex, the edges to plan anew.
    pub(in crate::simplify) fn neighbours_where(&mut self, v: u32, out: &mut Vec<u32>, keep: impl Fn(u32) -> bool) {
        out.clear();
        if self.count[v as usize] == 0 {
            return;
        }
        let s = self.next_stamp(1);
        self.mark[v as usize] = s;
        let (refs, tris, alive, mark) = (&self.refs, &self.tris, &self.alive, &mut self.mark);
        for &t in &refs[self.start[v as usize] as usize..][..self.count[v as usize] as usize] {
            if !alive[t as usize] {
                continue;
            }
            for u in tris[t as usize] {
                if mark[u as usize] != s {
                    mark[u as usize] = s;
                    if keep(u) {
                        out.push(u);
                    }
                }
            }
        }
    }

    /// The live triangles of `v`'s list.
    pub(super) fn gather(&self, v: u32, out: &mut Vec<Corner>) {
        out.clear();
        let (tris, alive) = (&self.tris[..], &self.alive[..]);
        for &t in &self.refs[self.list(v)] {
            if alive[t as usize] {
                out.push((t, tris[t as usize]));
            }
        }
    }

    /// Rewrites the lists compactly when the appended lists outgrow the live ones.
    pub(in crate::simplify) fn maybe_compact_refs(&mut self) {
        if self.refs.len() >= 3 * self.compacted_refs.max(1024) {
            self.compact_refs();
        }
    }

    /// Rewrites the per-vertex lists with their live triangles only, in vertex order.
    pub(in crate::simplify) fn compact_refs(&mut self) {
        let mut fresh = Vec::with_capacity(self.refs.len() / 2 + 1024);
        for v in 0..self.start.len() {
            let s = fresh.len() as u32;
            for &t in &self.refs[self.list(v as u32)] {
                if self.alive[t as usize] {
                    fresh.push(t);
                }
            }
            self.start[v] = s;
            self.count[v] = fresh.len() as u32 - s;
        }
        self.compacted_refs = fresh.len();
        self.refs = fresh;
    }

    /// The live triangles around `v` (corners only).
    pub(in crate::simplify) fn triangles_of(&self, v: u32, out: &mut Vec<[u32; 3]>) {
        out.clear();
        for &t in &self.refs[self.list(v)] {
            if self.alive[t as usize] {
                out.push(self.tris[t as usize]);
            }
        }
    }
}

/// Per-vertex lists of the live triangles (CSR: `refs[start[v]..][..count[v]]`), with room for
/// as much again to append merged lists.
#[inline(never)]
pub(super) fn vertex_lists(tris: &[[u32; 3]], alive: &[bool], nv: usize) -> (Vec<u32>, Vec<u32>, Vec<u32>) {
    let mut count = vec![0u32; nv];
    for (tri, _) in tris.iter().zip(alive).filter(|(_, &a)| a) {
        for &v in tri {
            count[v as usize] += 1;
        }
    }
    let mut start = vec![0u32; nv];
    let mut acc = 0u32;
    for (s, &c) in start.iter_mut().zip(&count) {
        *s = acc;
        acc += c;
    }
    let mut refs = vec![0u32; acc as usize];
    refs.reserve(acc as usize);
    let mut fill = start.clone();
    for (t, tri) in tris.iter().enumerate().filter(|&(t, _)| alive[t]) {
        for &v in tri {
            refs[fill[v as usize] as usize] = t as u32;
            fill[v as usize] += 1;
        }
    }
    (start, count, refs)
}
