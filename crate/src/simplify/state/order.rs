//! Where the state's coordinates and numbering come from: the [`Frame`] (model units ↔ a
//! cube about the origin) and the [`Renumbering`] (a Morton order of the vertices).

use crate::mesh::{Aabb, Mesh};
use glam::{DVec3, Vec3};

/// Model units ↔ the state's coordinates: `(p − centre) · scale`, `scale` a power of two.
#[derive(Clone, Copy, Debug)]
pub(in crate::simplify) struct Frame {
    centre: DVec3,
    scale: f64,
}

impl Frame {
    pub(super) fn of(bbox: &Aabb) -> Frame {
        if bbox.is_empty() {
            return Frame { centre: DVec3::ZERO, scale: 1.0 };
        }
        let half = (bbox.max.as_dvec3() - bbox.min.as_dvec3()).max_element() * 0.5;
        let scale = if half > 0.0 { (-half.log2().ceil()).exp2() } else { 1.0 };
        Frame { centre: bbox.center(), scale }
    }

    pub(in crate::simplify) fn inward(&self, p: Vec3) -> DVec3 {
        (p.as_dvec3() - self.centre) * self.scale
    }

    pub(in crate::simplify) fn outward(&self, x: DVec3) -> Vec3 {
        (x / self.scale + self.centre).as_vec3()
    }

    /// A length in model units, in the state's.
    pub(in crate::simplify) fn length_in(&self, l: f64) -> f64 {
        l * self.scale
    }
}

/// The order the state keeps vertices and triangles in: vertices along a Morton curve of their
/// positions, triangles by their lowest vertex. Scanned meshes come in no useful order (a third
/// of the armadillo's and the bunny's edges join vertices over a thousand apart in the file), so
/// each step of a walk over the surface missed the cache; in this order a vertex's neighbours,
/// their quadrics and their triangles mostly sit a few cache lines away. Invisible outside:
/// the output is in the input's order.
#[derive(Clone)]
pub(in crate::simplify) struct Renumbering {
    /// Internal vertex id → the mesh's.
    pub(in crate::simplify) vertex_old: Vec<u32>,
    /// The mesh's vertex id → internal.
    pub(in crate::simplify) vertex_new: Vec<u32>,
    /// Internal triangle id → the mesh's.
    pub(in crate::simplify) tri_orig: Vec<u32>,
}

impl Renumbering {
    #[inline(never)]
    pub(in crate::simplify) fn spatial(mesh: &Mesh, bbox: &Aabb) -> Renumbering {
        let (vertex_old, vertex_new) = morton_order(mesh.positions(), bbox);
        let nv = vertex_new.len();
        // Triangles by their lowest new vertex (a counting sort, stable: file order within).
        let low: Vec<u32> = mesh.triangles().iter().map(|t| lowest(t.map(|v| vertex_new[v as usize]))).collect();
        let mut first = vec![0u32; nv + 1];
        for &l in &low {
            first[l as usize + 1] += 1;
        }
        prefix_sums(&mut first);
        let mut tri_orig = vec![0u32; low.len()];
        for (t, &l) in low.iter().enumerate() {
            tri_orig[first[l as usize] as usize] = t as u32;
            first[l as usize] += 1;
        }
        Renumbering { vertex_old, vertex_new, tri_orig }
    }
}

/// [`Renumbering`]'s vertex order: by Morton code of the position in `bbox` (10 bits an
/// axis), ties by id. Internal id → the mesh's, and the mesh's → internal.
pub(in crate::simplify) fn morton_order(p: &[Vec3], bbox: &Aabb) -> (Vec<u32>, Vec<u32>) {
    let nv = p.len();
    let (lo, size) = (bbox.min.as_dvec3(), (bbox.max - bbox.min).as_dvec3());
    let scale = DVec3::select(size.cmpgt(DVec3::ZERO), 1023.0 / size, DVec3::ZERO);
    let mut keys: Vec<u64> = p
        .iter()
        .enumerate()
        .map(|(v, q)| {
            // Unreferenced vertices may lie outside the bbox (or make NaN of an empty one):
            // clamped, or 0.
            let c = ((q.as_dvec3() - lo) * scale).clamp(DVec3::ZERO, DVec3::splat(1023.0));
            let axis = |x: f64| SPREAD[(x as u32 & 0x3ff) as usize];
            let m = axis(c.x) | axis(c.y) << 1 | axis(c.z) << 2;
            u64::from(m) << 32 | v as u64
        })
        .collect();
    sort_by_code(&mut keys);
    let vertex_old: Vec<u32> = keys.iter().map(|&k| k as u32).collect();
    let mut vertex_new = vec![0u32; nv];
    for (new, &old) in vertex_old.iter().enumerate() {
        vertex_new[old as usize] = new as u32;
    }
    (vertex_old, vertex_new)
}

/// `keys` (a 30-bit code over a 32-bit id) in order: an LSD radix sort of the code in three
/// 10-bit digits, stable, so ties stay in id order as a sort of the whole key would put them.
/// The three histograms come from one walk of the keys (the general 11-bit sort walked them
/// once a digit, and over two more bits than a code has).
fn sort_by_code(keys: &mut Vec<u64>) {
    const BITS: u32 = 10;
    const BINS: usize = 1 << BITS;
    let mut starts = vec![[0u32; BINS]; 3];
    for &k in keys.iter() {
        for (d, h) in starts.iter_mut().enumerate() {
            h[digit(k, d)] += 1;
        }
    }
    let mut scratch = vec![0u64; keys.len()];
    for (d, h) in starts.iter_mut().enumerate() {
        // Every key in one bin: the pass would copy them in order.
        if h.iter().any(|&c| c as usize == keys.len()) {
            continue;
        }
        let mut acc = 0;
        for c in h.iter_mut() {
            (*c, acc) = (acc, acc + *c);
        }
        for &k in keys.iter() {
            let b = &mut h[digit(k, d)];
            scratch[*b as usize] = k;
            *b += 1;
        }
        std::mem::swap(keys, &mut scratch);
    }
}

/// The `d`-th 10-bit digit of a Morton key's code (above the 32 bits of the id).
#[inline]
fn digit(k: u64, d: usize) -> usize {
    ((k >> (32 + 10 * d)) & 0x3ff) as usize
}

/// A triangle's lowest vertex: the key [`Renumbering`] orders triangles by.
#[inline]
pub(in crate::simplify) fn lowest(t: [u32; 3]) -> u32 {
    t[0].min(t[1]).min(t[2])
}

/// Counts → starts, in place: each entry becomes the sum of those before it and itself
/// (with a leading 0, as the counting sorts keep it, the starts).
#[inline]
pub(in crate::simplify) fn prefix_sums(counts: &mut [u32]) {
    let mut acc = 0;
    for c in counts {
        acc += *c;
        *c = acc;
    }
}

/// [`spread`] of every 10-bit value: a code is three loads (the shifts and masks were half
/// of the keys' instructions).
static SPREAD: [u32; 1024] = {
    let mut t = [0u32; 1024];
    let mut i = 0;
    while i < 1024 {
        t[i] = spread(i as u32);
        i += 1;
    }
    t
};

/// The low 10 bits of `x` spread to every third bit (a Morton code's one axis).
const fn spread(x: u32) -> u32 {
    let mut x = x & 0x3ff;
    x = (x | x << 16) & 0x0300_00ff;
    x = (x | x << 8) & 0x0300_f00f;
    x = (x | x << 4) & 0x030c_30c3;
    (x | x << 2) & 0x0924_9249
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::collapse::tests::grid;

    #[test]
    fn morton_spreads_every_bit_to_every_third() {
        assert_eq!(spread(0), 0);
        assert_eq!(spread(1), 1);
        assert_eq!(spread(2), 8);
        assert_eq!(spread(1023), 0x0924_9249);
        assert_eq!(spread(1024), 0, "only 10 bits");
        assert!((0..1024).all(|x| SPREAD[x as usize] == spread(x)));
    }

    #[test]
    fn renumbering_is_a_permutation_with_triangles_by_their_lowest_vertex() {
        let m = grid(7, 5);
        let o = Renumbering::spatial(&m, &m.bbox());
        let mut seen = vec![false; m.positions().len()];
        for (new, &old) in o.vertex_old.iter().enumerate() {
            assert!(!seen[old as usize]);
            seen[old as usize] = true;
            assert_eq!(o.vertex_new[old as usize], new as u32);
        }
        let mut tris: Vec<u32> = o.tri_orig.clone();
        tris.sort_unstable();
        assert_eq!(tris, (0..m.triangles().len() as u32).collect::<Vec<_>>());
        let low = |t: u32| m.triangles()[t as usize].map(|v| o.vertex_new[v as usize]).into_iter().min().unwrap();
        assert!(o.tri_orig.windows(2).all(|w| low(w[0]) <= low(w[1])));
        // Morton order: the corner vertex (0, 0) comes first.
        assert_eq!(o.vertex_old[0], 0);
    }

    #[test]
    fn codes_sort_as_whole_keys_do() {
        // Codes over every digit, repeats (ties by id), and one digit the same in every key.
        let mut keys: Vec<u64> =
            (0..5000u64).map(|v| ((v * 7919 % 1021) | ((v % 3) << 20) | (5 << 10)) << 32 | v).collect();
        keys.extend((5000..5100u64).map(|v| (0x3ff | (5 << 10) | (0x3ff << 20)) << 32 | v));
        let mut whole = keys.clone();
        whole.sort_unstable();
        sort_by_code(&mut keys);
        assert_eq!(keys, whole);
        let mut one = vec![9 << 32 | 1, 9 << 32, 3 << 32 | 2];
        sort_by_code(&mut one);
        assert_eq!(one, [3 << 32 | 2, 9 << 32 | 1, 9 << 32], "stable: equal codes keep their order");
    }

    #[test]
    fn the_frame_is_a_power_of_two_about_the_centre_and_round_trips() {
        let b = Aabb::new(Vec3::new(1e9, -3e9, 5.0), Vec3::new(3e9, 1e9, 7.0));
        let f = Frame::of(&b);
        assert_eq!(f.scale.log2().fract(), 0.0);
        assert!(f.scale * 2e9 <= 1.0 && f.scale * 2e9 > 0.5, "{}", f.scale);
        for p in [b.min, b.max, Vec3::new(2e9 + 128.0, 0.0, 6.0)] {
            assert_eq!(f.outward(f.inward(p)), p);
        }
        assert_eq!(Frame::of(&Aabb::EMPTY).scale, 1.0);
    }
}
