//! Vertex welding ("merge identical points"): positions with the same value get one id, so
//! part borders and UV seams, where exporters repeat positions, are not counted as holes.
//! Identity is the exact f32 value with -0.0 folded into 0.0 (they compare equal but differ
//! in bits). Ids are handed out in order of first use, and unused positions get none.

use ahash::AHashMap as HashMap;
use glam::Vec3;

/// The id of a raw position no face used.
pub const NONE: u32 = u32::MAX;

/// Raw positions in file order, welded lazily as faces refer to them: each raw position is
/// looked up in the hash once, at its first use, and later uses are an array read.
#[derive(Debug, Default)]
pub struct Welder {
    raw: Vec<Vec3>,
    remap: Vec<u32>,
    map: HashMap<[u32; 3], u32>,
    positions: Vec<Vec3>,
}

/// The hash key of a position: its bits, with -0.0 folded into 0.0 by `+ 0.0`.
pub fn key(p: Vec3) -> [u32; 3] {
    p.to_array().map(|c| (c + 0.0).to_bits())
}

impl Welder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the next raw position (raw index = number of earlier pushes).
    pub fn push(&mut self, p: Vec3) {
        self.raw.push(p);
        self.remap.push(NONE);
    }

    /// Raw positions pushed so far.
    pub fn raw_len(&self) -> usize {
        self.raw.len()
    }

    /// The welded id of raw position `raw` (which must be below [`Welder::raw_len`]).
    #[inline]
    pub fn id(&mut self, raw: usize) -> u32 {
        let id = self.remap[raw];
        if id != NONE {
            return id;
        }
        let p = self.raw[raw];
        if self.map.len() == self.map.capacity() {
            // Never more welded positions than raw ones: one allocation in the usual file,
            // where every `v` comes before the faces.
            let more = self.raw.len() - self.map.len();
            self.map.reserve(more);
        }
        let next = self.positions.len() as u32;
        let id = *self.map.entry(key(p)).or_insert(next);
        if id == next {
            self.positions.push(p);
        }
        self.remap[raw] = id;
        id
    }

    /// Per raw position, its welded id, or [`NONE`] if no face used it.
    pub fn remap(&self) -> &[u32] {
        &self.remap
    }

    /// Welded positions, indexed by the ids handed out.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    pub fn into_positions(self) -> Vec<Vec3> {
        let mut p = self.positions;
        p.shrink_to_fit();
        p
    }
}

/// Welds a whole position list: the distinct positions in order of first appearance and, per
/// input position, its id among them.
pub fn weld(points: &[Vec3]) -> (Vec<Vec3>, Vec<u32>) {
    let mut w = Welder::new();
    for &p in points {
        w.push(p);
    }
    let ids = (0..points.len()).map(|i| w.id(i)).collect();
    (w.into_positions(), ids)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn negative_zero_is_zero() {
        let (p, ids) = weld(&[Vec3::new(0.0, 1.0, 0.0), Vec3::new(-0.0, 1.0, -0.0), Vec3::X]);
        assert_eq!(p.len(), 2);
        assert_eq!(ids, vec![0, 0, 1]);
    }

    #[test]
    fn ids_follow_first_use_and_unused_get_none() {
        let mut w = Welder::new();
        for p in [Vec3::X, Vec3::Y, Vec3::Z, Vec3::Y] {
            w.push(p);
        }
        assert_eq!(w.id(2), 0);
        assert_eq!(w.id(3), 1);
        assert_eq!(w.id(1), 1, "same value as raw 3");
        assert_eq!(w.id(2), 0);
        assert_eq!(w.positions(), &[Vec3::Z, Vec3::Y], "raw 0 is never used");
    }
}
