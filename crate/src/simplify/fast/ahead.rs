//! Reading a later candidate's memory early. A pass takes its candidates by error, so each
//! lands somewhere else in the mesh and its first reads (the quadrics, the adjacency's starts,
//! the rings) miss the cache one after another: natively a profile puts most of the collapses'
//! time on those loads, and WASM has no prefetch instruction. A plain load of the same lines a
//! few candidates ahead starts those misses while the current collapse runs; the loaded values
//! only feed a sum the pass hands to `black_box`, so nothing the pass decides depends on them.

use super::adjacency::Adjacency;
use super::candidates::Candidate;
use super::quadric::Quadric;
use glam::Vec3;

/// Candidates ahead of the one being collapsed whose quadrics, positions and adjacency starts
/// are read (`far`), and whose rings (by then their starts are in cache: `near`).
pub(super) const FAR: usize = 8;
pub(super) const NEAR: usize = 4;

/// Vertices from which the read-ahead runs: below, the arrays a pass reads (about 140 bytes a
/// vertex) fit a 1 MiB L2 and the early loads are only more instructions (+2.7% on fandisk's
/// 6.5k vertices, where they are noise or a loss in WASM; armadillo's 12.5k gain by them).
pub(super) const MIN_VERTICES: usize = 8_000;

/// The per-vertex arrays a collapse reads first.
pub(super) struct Lines<'a> {
    pub(super) locked: &'a [bool],
    pub(super) quad: &'a [Quadric],
    pub(super) pos: &'a [Vec3],
    pub(super) adj: &'a Adjacency,
}

impl Lines<'_> {
    /// Loads `c`'s quadrics, positions and adjacency starts, unless an end is locked (then the
    /// pass skips it: locks last the pass).
    #[inline(always)]
    pub(super) fn far(&self, c: &Candidate) -> u32 {
        let (f, t) = (c.from as usize, c.to as usize);
        if self.locked[f] | self.locked[t] {
            return 0;
        }
        let (qf, qt) = (&self.quad[f], &self.quad[t]);
        qf.first_bits()
            ^ qt.first_bits()
            ^ qf.w.to_bits()
            ^ qt.w.to_bits()
            ^ self.pos[t].x.to_bits()
            ^ self.adj.start(c.from)
            ^ self.adj.start(c.to)
    }

    /// Loads the first entry of each end's ring.
    #[inline(always)]
    pub(super) fn near(&self, c: &Candidate) -> u32 {
        let (f, t) = (c.from as usize, c.to as usize);
        if self.locked[f] | self.locked[t] {
            return 0;
        }
        self.adj.first(c.from) ^ self.adj.first(c.to)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::fast::candidates::Way;

    #[test]
    fn a_locked_end_is_not_read_and_an_open_one_reads_its_lines() {
        let mut adj = Adjacency::default();
        adj.rebuild(3, &[[0, 1, 2]], false);
        let quad = vec![Quadric::plane(Vec3::Z, 0.5, 1.0); 3];
        let pos = vec![Vec3::ONE; 3];
        let c = Candidate { from: 0, to: 1, err: 0.0, way: Way::Onto };
        let locked = [false, true, false];
        let lines = Lines { locked: &locked, quad: &quad, pos: &pos, adj: &adj };
        assert_eq!((lines.far(&c), lines.near(&c)), (0, 0));
        let open = [false; 3];
        let lines = Lines { locked: &open, quad: &quad, pos: &pos, adj: &adj };
        // Equal quadrics cancel; what is left is the position and the starts 0 and 1.
        assert_eq!(lines.far(&c), 1f32.to_bits() ^ 1);
        // Rings [1, 2] and [2, 0]: first corners 1 and 2.
        assert_eq!(lines.near(&c), 1 ^ 2);
    }
}
