//! The OBJ's optional per-corner streams (`vt`, `vn`) and per-vertex colours, gathered during
//! the one parsing pass. A stream costs a cleared `Vec` per face until a face first uses one of
//! its records; only then is its index made (back-filled with [`MISSING`] for the triangles
//! before), so a file of `v`/`f` only allocates nothing for attributes.

use super::prepass::Tally;
use crate::mesh::{CornerAttribute, MISSING};
use crate::weld::NONE;

/// One corner stream: the records in file order and, once used, one index triple per triangle.
pub(crate) struct Stream<const N: usize> {
    pub values: Vec<[f32; N]>,
    /// Value index of each corner of the face being read ([`MISSING`]: none usable).
    face: Vec<u32>,
    index: Vec<[u32; 3]>,
    /// Faces with a corner that has no usable record, whether or not the stream is in use yet.
    pub faces_without: Tally,
}

impl<const N: usize> Stream<N> {
    pub fn new() -> Self {
        Stream { values: Vec::new(), face: Vec::new(), index: Vec::new(), faces_without: Tally::default() }
    }

    pub fn begin_face(&mut self) {
        self.face.clear();
    }

    /// Corner `k`'s slot (`None`: the corner has no such slot, or it is empty). Returns whether
    /// the slot names a record that does not exist (a dangling reference). Corners without a
    /// usable record are not stored: a `v`-only face costs nothing here.
    pub fn corner(&mut self, k: usize, slot: Option<&str>) -> bool {
        let Some(s) = slot.filter(|s| !s.is_empty()) else { return false };
        let defined = self.values.len();
        self.corner_at(k, slot_index(s), defined)
    }

    /// [`Stream::corner`] for a slot already read (`None`: not a number) against the `defined`
    /// records before its line.
    pub fn corner_at(&mut self, k: usize, index: Option<i64>, defined: usize) -> bool {
        match index.and_then(|i| resolve(i, defined)) {
            Some(i) => {
                self.face.resize(k, MISSING);
                self.face.push(i);
                false
            }
            None => true,
        }
    }

    /// Ends the face of `corners` corners on `line` whose fan starts at triangle `first_triangle`.
    pub fn end_face(&mut self, line: usize, first_triangle: usize, corners: usize) {
        if self.face.len() < corners || self.face.contains(&MISSING) {
            self.faces_without.add(line);
        }
        if self.face.is_empty() {
            if !self.index.is_empty() {
                self.index.extend(std::iter::repeat_n([MISSING; 3], corners - 2));
            }
            return;
        }
        self.face.resize(corners, MISSING);
        self.index.resize(first_triangle, [MISSING; 3]);
        let f = &self.face;
        for k in 2..f.len() {
            self.index.push([f[0], f[k - 1], f[k]]);
        }
    }

    /// `faces` faces of `triangles` triangles in all, none naming a record of this stream:
    /// [`Stream::end_face`] after an empty face, for each.
    pub fn skip_faces(&mut self, first_line: usize, faces: usize, triangles: usize) {
        self.faces_without.add_many(first_line, faces);
        if !self.index.is_empty() {
            self.index.extend(std::iter::repeat_n([MISSING; 3], triangles));
        }
    }

    /// The attribute, with [`MISSING`] corners, if any face used the stream.
    pub fn finish(self, triangles: usize) -> Option<CornerAttribute<N>> {
        if self.index.is_empty() {
            return None;
        }
        let mut index = self.index;
        index.resize(triangles, [MISSING; 3]);
        Some(CornerAttribute::new(self.values, index))
    }
}

/// The 0-based record a `vt`/`vn` slot names among the `defined` ones before the face
/// (negative: counted back), or `None` when there is no such record.
#[cfg(test)]
fn reference(slot: &str, defined: usize) -> Option<u32> {
    resolve(slot_index(slot)?, defined)
}

/// A non-empty `vt`/`vn` slot's number, if it is one.
pub(crate) fn slot_index(slot: &str) -> Option<i64> {
    super::number::fast_index(slot).or_else(|| slot.parse::<i64>().ok())
}

/// The 0-based record index `i` names among `defined` records, if there is one.
fn resolve(i: i64, defined: usize) -> Option<u32> {
    let d = defined as i64;
    let resolved = match i {
        i if i > 0 && i <= d => i - 1,
        i if i < 0 && -i <= d => d + i,
        _ => return None,
    };
    Some(resolved as u32)
}

/// Colours of `v x y z r g b` lines, per raw vertex, made at the first coloured vertex.
#[derive(Default)]
pub(crate) struct Colors {
    /// NaN in the first channel: that vertex had no colour.
    raw: Vec<[f32; 3]>,
    pub colorless: Tally,
}

impl Colors {
    /// The colour of raw vertex `raw_index` (the next one pushed), from `line`.
    pub fn push(&mut self, raw_index: usize, color: Option<[f32; 3]>, line: usize) {
        match color {
            Some(c) => {
                self.raw.resize(raw_index, [f32::NAN; 3]);
                self.raw.push(c);
            }
            None => {
                self.colorless.add(line);
                if !self.raw.is_empty() {
                    self.raw.push([f32::NAN; 3]);
                }
            }
        }
    }

    /// Whether any vertex had a colour.
    pub fn any(&self) -> bool {
        !self.raw.is_empty()
    }

    /// Appends a later piece's colours: `raw_before` raw vertices came before it, `raw_len`
    /// are in it, its lines count from `line_base + 1`.
    pub fn merge(&mut self, later: Colors, raw_before: usize, raw_len: usize, line_base: usize) {
        self.colorless.merge(&later.colorless, line_base);
        if !later.raw.is_empty() {
            self.raw.resize(raw_before, [f32::NAN; 3]);
            self.raw.extend(later.raw);
        } else if !self.raw.is_empty() {
            self.raw.resize(raw_before + raw_len, [f32::NAN; 3]);
        }
    }

    /// Per welded position (`remap`: raw → welded id), the colour of its first raw vertex;
    /// colourless positions are white. Also how many positions were given two different
    /// colours. `None` when no vertex had a colour.
    pub fn finish(self, remap: &[u32], positions: usize) -> Option<(Vec<[f32; 3]>, usize)> {
        if self.raw.is_empty() {
            return None;
        }
        let mut out = vec![[f32::NAN; 3]; positions];
        let mut conflicts = 0;
        for (raw, &id) in remap.iter().enumerate() {
            if id == NONE {
                continue;
            }
            let c = self.raw.get(raw).copied().unwrap_or([f32::NAN; 3]);
            let slot = &mut out[id as usize];
            if slot[0].is_nan() {
                *slot = c;
            } else if !c[0].is_nan() && *slot != c {
                conflicts += 1;
            }
        }
        for c in &mut out {
            if c[0].is_nan() {
                *c = [1.0; 3];
            }
        }
        Some((out, conflicts))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn references_resolve_like_positions() {
        assert_eq!(reference("1", 3), Some(0));
        assert_eq!(reference("3", 3), Some(2));
        assert_eq!(reference("-1", 3), Some(2));
        assert_eq!(reference("-3", 3), Some(0));
        assert_eq!(reference("4", 3), None);
        assert_eq!(reference("-4", 3), None);
        assert_eq!(reference("0", 3), None);
        assert_eq!(reference("x", 3), None);
    }

    #[test]
    fn a_stream_starts_when_first_used_and_back_fills() {
        let mut s = Stream::<2>::new();
        s.values = vec![[0.0, 0.0], [1.0, 0.0]];
        s.begin_face();
        for k in 0..3 {
            s.corner(k, None);
        }
        s.end_face(1, 0, 3);
        s.begin_face();
        for (k, slot) in ["1", "2", "-1", "9"].into_iter().enumerate() {
            s.corner(k, Some(slot));
        }
        s.end_face(2, 1, 4);
        s.begin_face();
        s.corner(0, None);
        s.end_face(3, 3, 3);
        let a = s.finish(5).unwrap();
        assert_eq!(a.index, vec![[MISSING; 3], [0, 1, 1], [0, 1, MISSING], [MISSING; 3], [MISSING; 3]]);
        assert_eq!(a.index.len(), 5);
        let mut empty = Stream::<3>::new();
        empty.begin_face();
        empty.corner(0, Some(""));
        empty.end_face(1, 0, 3);
        assert!(empty.finish(1).is_none());
    }

    #[test]
    fn colours_weld_with_their_positions() {
        let mut c = Colors::default();
        c.push(0, None, 1);
        c.push(1, Some([1.0, 0.0, 0.0]), 2);
        c.push(2, Some([0.0, 1.0, 0.0]), 3);
        // Raw 2 welds into raw 1's position; raw 0 is used and colourless.
        let (colors, conflicts) = c.finish(&[1, 0, 0, NONE], 2).unwrap();
        assert_eq!(colors, vec![[1.0, 0.0, 0.0], [1.0, 1.0, 1.0]]);
        assert_eq!(conflicts, 1);
        assert!(Colors::default().finish(&[0], 1).is_none());
    }
}
