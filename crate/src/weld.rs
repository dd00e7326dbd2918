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
        Welder {
            raw: Vec::with_capacity(raw),
            remap: Vec::with_capacity(raw),
            positions: Vec::with_capacity(raw),
            ..Self::default()
        }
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

    /// The raw positions pushed so far.
    pub fn raw(&self) -> &[Vec3] {
        &self.raw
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

    /// Welds `indices` (raw positions, none welded yet through [`Welder::id`]) all at once on
    /// the pool ([`weld_indices`]), with the remap only when asked; false when they are too many.
    pub fn weld_all(&mut self, indices: &mut [u32], remap: bool) -> bool {
        let Some((positions, r)) = weld_indices(&self.raw, indices, remap) else { return false };
        self.positions = positions;
        if let Some(r) = r {
            self.remap = r;
        }
        true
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

/// Corners (or raw positions) per task of [`weld_indices`]: a fixed rule, so the pieces never
/// depend on the thread count.
const SPAN: usize = 1 << 16;

/// Corners and raw positions stay below it: a first corner of `u32::MAX` means none.
const LIMIT: usize = 1 << 31;

/// The weld of a whole index list at once, on the pool: `indices` (raw positions, below
/// `raw.len()`) become welded ids numbered in order of first use, exactly as [`Welder::id`]
/// called on each in order would number them, and the welded positions are returned; with
/// `remap`, also each raw position's id ([`NONE`]: unused), as [`Welder::remap`].
///
/// It works in parallel sweeps because the order of first use is a minimum: the raw positions
/// go into one shared table (compare-and-swap on its slots), whose winner per value names its
/// class, whichever thread won; one sweep over the corners turns each into its class and keeps
/// per class its least corner with that corner's raw position (an atomic minimum of both packed
/// in 64 bits); the first corners, marked in a bitmap, number the classes (a class's id is how
/// many first corners come before its own); a last sweep writes the ids. Two sweeps over the
/// corners with one random read each (there were three with two each): the corners are six per
/// raw position, their sweeps the cost. `None` when the corners or raw positions are 2³¹ or more.
pub fn weld_indices(raw: &[Vec3], indices: &mut [u32], remap: bool) -> Option<(Vec<Vec3>, Option<Vec<u32>>)> {
    use std::sync::atomic::{AtomicU64, Ordering::Relaxed};
    if indices.len() >= LIMIT || raw.len() >= LIMIT {
        return None;
    }
    let class = classes(raw);
    const UNUSED: u64 = u64::MAX;
    let first: Vec<AtomicU64> = (0..raw.len()).map(|_| AtomicU64::new(UNUSED)).collect();
    // Raw positions a corner names (only the remap needs them: an unused copy of a used value
    // gets no id, as in the lazy weld).
    let used: Vec<AtomicU64> = (0..if remap { raw.len().div_ceil(64) } else { 0 }).map(|_| AtomicU64::new(0)).collect();
    let spans: Vec<(u64, &mut [u32])> =
        indices.chunks_mut(SPAN).zip((0..).step_by(SPAN)).map(|(c, at)| (at, c)).collect();
    crate::par::map(spans, |(at, span)| {
        for (j, c) in (at..).zip(span) {
            let k = class[*c as usize];
            let mine = j << 32 | u64::from(*c);
            if remap {
                used[*c as usize / 64].fetch_or(1 << (*c % 64), Relaxed);
            }
            *c = k;
            let slot = &first[k as usize];
            if slot.load(Relaxed) > mine {
                slot.fetch_min(mine, Relaxed);
            }
        }
    });
    let marks: Vec<AtomicU64> = (0..indices.len().div_ceil(64)).map(|_| AtomicU64::new(0)).collect();
    crate::par::map(crate::par::ranges(raw.len(), SPAN), |r| {
        for f in &first[r] {
            let j = f.load(Relaxed) >> 32;
            if j != UNUSED >> 32 {
                marks[(j / 64) as usize].fetch_or(1 << (j % 64), Relaxed);
            }
        }
    });
    let marks: Vec<u64> = marks.into_iter().map(AtomicU64::into_inner).collect();
    let mut before = Vec::with_capacity(marks.len());
    let mut n = 0u32;
    for m in &marks {
        before.push(n);
        n += m.count_ones();
    }
    // The welded positions in id order: each first corner's raw position.
    let classes_of: &[u32] = indices;
    let positions: Vec<Vec3> = crate::par::map(crate::par::ranges(marks.len(), SPAN / 64), |words| {
        let mut out = Vec::with_capacity((before.get(words.end).copied().unwrap_or(n) - before[words.start]) as usize);
        for w in words {
            let mut bits = marks[w];
            while bits != 0 {
                let j = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                out.push(raw[(first[classes_of[j] as usize].load(Relaxed) & 0xffff_ffff) as usize]);
            }
        }
        out
    })
    .concat();
    // Each used class's first corner becomes its id.
    crate::par::map(crate::par::ranges(raw.len(), SPAN), |r| {
        for f in &first[r] {
            let j = f.load(Relaxed) >> 32;
            if j != UNUSED >> 32 {
                let (w, bit) = ((j / 64) as usize, j % 64);
                f.store(u64::from(before[w] + (marks[w] & ((1 << bit) - 1)).count_ones()), Relaxed);
            }
        }
    });
    crate::par::map(indices.chunks_mut(SPAN).collect(), |span: &mut [u32]| {
        for c in span {
            *c = first[*c as usize].load(Relaxed) as u32;
        }
    });
    let remap = remap.then(|| {
        crate::par::map(crate::par::ranges(raw.len(), SPAN), |r| {
            r.map(|i| match used[i / 64].load(Relaxed) >> (i % 64) & 1 {
                1 => first[class[i] as usize].load(Relaxed) as u32,
                _ => NONE,
            })
            .collect::<Vec<u32>>()
        })
        .concat()
    });
    Some((positions, remap))
}

/// The class of each raw position: the raw index that claimed its value's slot in one shared
/// table (any of the equal values may win; only the partition matters).
fn classes(raw: &[Vec3]) -> Vec<u32> {
    use std::sync::atomic::{AtomicU32, Ordering::Relaxed};
    let len = (2 * raw.len()).next_power_of_two().max(16);
    let shift = 64 - len.trailing_zeros();
    let mask = len - 1;
    let table: Vec<AtomicU32> = (0..len).map(|_| AtomicU32::new(NONE)).collect();
    crate::par::map(crate::par::ranges(raw.len(), SPAN), |r| {
        r.map(|i| {
            let k = key(raw[i]);
            let mut slot = (hash(k) >> shift) as usize;
            loop {
                let there = match table[slot].compare_exchange(NONE, i as u32, Relaxed, Relaxed) {
                    Ok(_) => break i as u32,
                    Err(there) => there,
                };
                if key(raw[there as usize]) == k {
                    break there;
                }
                slot = (slot + 1) & mask;
            }
        })
        .collect::<Vec<u32>>()
    })
    .concat()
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

    /// The parallel weld numbers as the lazy one does: repeats inside and across spans, a
    /// value first used late but pushed early, -0.0, unused raw positions.
    #[test]
    fn weld_indices_is_the_lazy_weld() {
        let n = 3 * SPAN + 17;
        let raw: Vec<Vec3> = (0..n)
            .map(|i| {
                let v = (i * 7919 % 1013) as f32;
                Vec3::new(if i % 3 == 0 { -0.0 } else { 0.0 }, v, (i % 5) as f32)
            })
            .collect();
        let corners: Vec<u32> = (0..4 * SPAN).map(|j| ((j * 104_729 + j / 3) % (n - 5)) as u32).rev().collect();
        let mut w = Welder::new();
        w.extend(&raw);
        let want: Vec<u32> = corners.iter().map(|&c| w.id(c as usize)).collect();
        let mut got = corners.clone();
        let (positions, remap) = weld_indices(&raw, &mut got, true).unwrap();
        assert_eq!(got, want);
        assert_eq!(
            positions.iter().map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>(),
            w.positions().iter().map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>()
        );
        assert_eq!(remap.unwrap(), w.remap());
        assert!(w.remap()[n - 1] == NONE && w.positions().len() <= 1013 * 5);
    }
}
