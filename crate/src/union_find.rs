//! Union–find (disjoint sets) over the ids `0..n`, for the passes that group triangles or
//! vertices by what they share: prune's pieces, attribute charts, pinched-vertex fans.
//!
//! A set's root is always its lowest id (a union hangs the higher root under the lower): the
//! callers number groups by their roots, so the numbering does not depend on the order the
//! unions came in, and a group's id is where it first appears. Path halving in `find`.

/// Disjoint sets over `0..len()`.
#[derive(Clone, Debug, Default)]
pub struct UnionFind {
    parent: Vec<u32>,
}

impl UnionFind {
    /// `n` singletons.
    pub fn new(n: usize) -> UnionFind {
        let mut u = UnionFind::default();
        u.reset(n);
        u
    }

    /// Back to `n` singletons, keeping the allocation (scratch reused per vertex).
    pub fn reset(&mut self, n: usize) {
        self.parent.clear();
        self.parent.extend(0..n as u32);
    }

    pub fn len(&self) -> usize {
        self.parent.len()
    }

    pub fn is_empty(&self) -> bool {
        self.parent.is_empty()
    }

    /// The root of `x`'s set: its lowest id.
    pub fn find(&mut self, mut x: u32) -> u32 {
        let p = &mut self.parent;
        while p[x as usize] != x {
            p[x as usize] = p[p[x as usize] as usize];
            x = p[x as usize];
        }
        x
    }

    /// Joins the sets of `a` and `b`; the joined set's root.
    pub fn union(&mut self, a: u32, b: u32) -> u32 {
        let (ra, rb) = (self.find(a), self.find(b));
        let (lo, hi) = if ra < rb { (ra, rb) } else { (rb, ra) };
        self.parent[hi as usize] = lo;
        lo
    }

    /// `n` ids no union has reached yet: each becomes a singleton at the first
    /// [`UnionFind::union3_reached`] that names it, so the sets are those of the ids some union
    /// named (prune's pieces: the vertices a triangle uses) with no array of marks beside.
    pub fn unreached(n: usize) -> UnionFind {
        UnionFind { parent: vec![UNREACHED; n] }
    }

    /// Whether a union has named `x` (always, after [`UnionFind::new`]).
    pub fn reached(&self, x: u32) -> bool {
        self.parent[x as usize] != UNREACHED
    }

    /// Joins the sets of `a`, `b` and `c` (a triangle's corners), reaching those not reached
    /// yet; the change in the number of sets: +1 an id reached, −1 a set joined to another.
    /// Summed over the unions, the number of sets, so a caller learns "one set" without a
    /// walk over the ids. Three finds, where two unions were four.
    pub fn union3_reached(&mut self, a: u32, b: u32, c: u32) -> i32 {
        // Most triangles of a surface land inside one set already: corners of one parent are
        // of one set, no find needed.
        let p = &self.parent;
        let r = p[a as usize];
        if r != UNREACHED && p[b as usize] == r && p[c as usize] == r {
            return 0;
        }
        let mut change = 0;
        for x in [a, b, c] {
            if self.parent[x as usize] == UNREACHED {
                self.parent[x as usize] = x;
                change += 1;
            }
        }
        let (ra, rb, rc) = (self.find(a), self.find(b), self.find(c));
        let lo = ra.min(rb).min(rc);
        for r in [ra, rb, rc] {
            self.parent[r as usize] = lo;
        }
        // Distinct roots less one: the sets joined away.
        change - i32::from(rb != ra) - i32::from(rc != ra && rc != rb)
    }
}

/// [`UnionFind::unreached`]'s mark: no id reaches `u32::MAX` (ids are below `len()`).
const UNREACHED: u32 = u32::MAX;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn singletons_are_their_own_roots() {
        let mut u = UnionFind::new(4);
        assert_eq!(u.len(), 4);
        assert!((0..4).all(|x| u.find(x) == x));
        assert!(UnionFind::new(0).is_empty());
    }

    #[test]
    fn a_set_is_rooted_at_its_lowest_id_whatever_the_order_of_unions() {
        let mut u = UnionFind::new(8);
        assert_eq!(u.union(6, 3), 3);
        assert_eq!(u.union(7, 6), 3);
        assert_eq!(u.union(5, 1), 1);
        assert_eq!(u.union(7, 5), 1);
        assert_eq!((0..8).map(|x| u.find(x)).collect::<Vec<_>>(), [0, 1, 2, 1, 4, 1, 1, 1]);
        // Joining within a set changes nothing.
        assert_eq!(u.union(3, 5), 1);
        assert_eq!(u.find(6), 1);
    }

    #[test]
    fn a_long_chain_is_found_and_halved() {
        let n = 1000u32;
        let mut u = UnionFind::new(n as usize);
        // Each new id under the previous: a chain n deep before any find.
        for x in 1..n {
            u.parent[x as usize] = x - 1;
        }
        assert_eq!(u.find(n - 1), 0);
        // Halving: the walk left every other node on it pointing two up.
        assert_eq!(u.parent[n as usize - 1], n - 3);
        assert!((0..n).all(|x| u.find(x) == 0));
    }

    #[test]
    fn three_sets_join_under_the_lowest_root_and_count_the_sets() {
        let mut u = UnionFind::unreached(10);
        assert!(!u.reached(0));
        // Reached: 5, 8, 2, 6 (two sets).
        assert_eq!(u.union3_reached(8, 5, 5), 1);
        assert_eq!(u.union3_reached(6, 2, 6), 1);
        assert!(u.reached(5) && !u.reached(4));
        // Roots 4 (new), 5 and 2: all under 2, whichever corner it came from: 1 in, 2 joined.
        assert_eq!(u.union3_reached(4, 8, 6), -1);
        assert_eq!([2, 4, 5, 6, 8].map(|x| u.find(x)), [2; 5]);
        assert_eq!(u.union3_reached(7, 7, 3), 1, "a repeated id is one set");
        assert_eq!(u.find(7), 3);
        assert_eq!(u.union3_reached(1, 8, 7), -1);
        assert_eq!(u.union3_reached(3, 4, 8), 0, "within a set: no change");
        assert!(!u.reached(0) && !u.reached(9));
        assert_eq!(u.union3_reached(9, 9, 9), 1, "a new id alone is a new set");
        assert_eq!((1..9).map(|x| u.find(x)).collect::<Vec<_>>(), [1; 8]);
        // Two triangles apart (+1, +1), one of a repeated corner (0), one joining them (−1).
        let mut v = UnionFind::unreached(6);
        let sum: i32 =
            [[0, 1, 2], [3, 4, 5], [2, 2, 2], [5, 1, 4]].iter().map(|&[a, b, c]| v.union3_reached(a, b, c)).sum();
        assert_eq!(sum, 1);
    }

    #[test]
    fn reset_makes_singletons_again() {
        let mut u = UnionFind::new(3);
        u.union(0, 2);
        u.reset(5);
        assert!((0..5).all(|x| u.find(x) == x));
    }
}
