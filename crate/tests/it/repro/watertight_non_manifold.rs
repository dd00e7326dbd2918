//! A watertight surface with edges shared by four triangles (two each way) had no volume
//! ("non-manifold"): the divergence theorem needs balanced edges, not two-manifoldness.
use super::common::stats;

/// Two unit cubes touching along one edge, written as quads: the shared edge has four
/// triangles on it, two walking it each way.
#[test]
fn two_cubes_sharing_an_edge_have_two_volumes() {
    let mut obj = String::new();
    let mut quads = String::new();
    for (k, off) in [[0.0, 0.0, 0.0], [1.0, 1.0, 0.0]].iter().enumerate() {
        for i in 0..8 {
            let p = [(i & 1) as f64 + off[0], ((i >> 1) & 1) as f64 + off[1], ((i >> 2) & 1) as f64 + off[2]];
            obj.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
        }
        let b = 8 * k + 1;
        for q in [[0, 2, 3, 1], [4, 5, 7, 6], [0, 1, 5, 4], [2, 6, 7, 3], [0, 4, 6, 2], [1, 3, 7, 5]] {
            quads.push_str(&format!("f {} {} {} {}\n", q[0] + b, q[1] + b, q[2] + b, q[3] + b));
        }
    }
    let s = stats(&(obj + &quads));
    assert_eq!(s.vertices, 14, "the shared edge's two points weld");
    assert_eq!(s.non_manifold_edges, 1);
    assert!(s.closed);
    assert_eq!(s.inconsistent_edges, 0);
    assert!((s.volume.unwrap_or_else(|| panic!("{:?}", s.volume_reason)) - 2.0).abs() < 1e-12);
}
