//! Vertex welding ("merge identical points"): positions with the same value get one id, so
//! part borders and UV seams, where exporters repeat positions, are not counted as holes.
//! Identity is the exact f32 value with -0.0 folded into 0.0 (they compare equal but differ
//! in bits). Ids are handed out in order of first use, and unused positions get none.

use glam::Vec3;

/// The id of a raw position no face used.
pub const NONE: u32 = u32::MAX;

/// Raw positions in file order, welded lazily as faces refer to them: each raw position is
/// looked up once, at its first use, and later uses are an array read.
///
/// The lookup is an open-addressing table of welded ids (linear probing, at most half full),
/// compared through `positions`: 4 bytes a slot where a general map stores key and value
/// (16 bytes and a control byte), so a million-vertex weld touches a quarter of the memory, and
/// a new position (the usual case) costs one probe.
#[derive(Debug, Default)]
pub struct Welder {
    raw: Vec<Vec3>,
    remap: Vec<u32>,
    table: Vec<u32>,
    /// 64 − log2(table length): the hash's top bits pick the slot.
    shift: u32,
    positions: Vec<Vec3>,
}

/// The hash key of a position: its bits, with -0.0 folded into 0.0 by `+ 0.0`.
pub fn key(p: Vec3) -> [u32; 3] {
    p.to_array().map(|c| (c + 0.0).to_bits())
}

/// Mixes all 96 bits into the top ones (Fibonacci hashing after a multiply-xorshift), so
/// coordinates differing only in low mantissa bits spread over the table.
#[inline]
fn hash(k: [u32; 3]) -> u64 {
    let h = (u64::from(k[0]) | u64::from(k[1]) << 32).wrapping_mul(0x9e37_79b9_7f4a_7c15)
        ^ u64::from(k[2]).wrapping_mul(0xc2b2_ae3d_27d4_eb4f);
    (h ^ h >> 29).wrapping_mul(0xbf58_476d_1ce4_e5b9)
}

impl Welder {
    pub fn new() -> Self {
        Self::default()
    }

    /// Room for `raw` positions up front: growing by doubling copies each array and touches
    /// twice its memory, which a fresh WASM instance pays for in page faults.
    pub fn with_capacity(raw: usize) -> Self {
        Welder { raw: Vec::with_capacity(raw), remap: Vec::with_capacity(raw), positions: Vec::with_capacity(raw), ..Self::default() }
    }

    /// Adds the next raw position (raw index = number of earlier pushes).
    pub fn push(&mut self, p: Vec3) {
        self.raw.push(p);
        self.remap.push(NONE);
    }

    /// Adds raw positions in order, as that many [`Welder::push`]es.
    pub fn extend(&mut self, raw: &[Vec3]) {
        self.raw.extend_from_slice(raw);
        self.remap.resize(self.raw.len(), NONE);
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
        if 2 * (self.positions.len() + 1) > self.table.len() {
            // Never more welded positions than raw ones: one table in the usual file, where
            // every `v` comes before the faces.
            self.grow((2 * self.raw.len()).max(2 * self.table.len()));
        }
        let k = key(p);
        let mask = self.table.len() - 1;
        let mut slot = (hash(k) >> self.shift) as usize;
        let id = loop {
            let there = self.table[slot];
            if there == NONE {
                let next = self.positions.len() as u32;
                self.table[slot] = next;
                self.positions.push(p);
                break next;
            }
            if key(self.positions[there as usize]) == k {
                break there;
            }
            slot = (slot + 1) & mask;
        };
        self.remap[raw] = id;
        id
    }

    /// A table of at least `slots` (a power of two), holding every welded id so far.
    fn grow(&mut self, slots: usize) {
        let len = slots.next_power_of_two().max(16);
        self.shift = 64 - len.trailing_zeros();
        self.table = vec![NONE; len];
        let mask = len - 1;
        for (id, &p) in self.positions.iter().enumerate() {
            let mut slot = (hash(key(p)) >> self.shift) as usize;
            while self.table[slot] != NONE {
                slot = (slot + 1) & mask;
            }
            self.table[slot] = id as u32;
        }
    }

    /// Per raw position, its welded id, or [`NONE`] if no face used it.
    pub fn remap(&self) -> &[u32] {
        &self.remap
    }

    /// Welded positions, indexed by the ids handed out.
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// Ends the weld: the table and raw positions go, the welded positions stay.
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

    /// Growth keeps every earlier id: positions pushed after the first lookups (a `v` after an
    /// `f`) and many repeats, against a plain map.
    #[test]
    fn growth_keeps_ids() {
        let mut w = Welder::new();
        let mut reference = std::collections::HashMap::new();
        let mut expected = Vec::new();
        for i in 0..5000u32 {
            let p = Vec3::new((i % 37) as f32, (i % 101) as f32 * 0.5, if i % 2 == 0 { 0.0 } else { -0.0 });
            w.push(p);
            let n = reference.len() as u32;
            expected.push(*reference.entry(key(p)).or_insert(n));
            assert_eq!(w.id(i as usize), expected[i as usize]);
        }
        for i in (0..5000).rev() {
            assert_eq!(w.id(i), expected[i]);
        }
        assert_eq!(w.positions().len(), reference.len());
    }
}
