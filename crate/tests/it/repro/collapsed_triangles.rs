//! `f 1 1 2` reported closed with volume 0; a collapsed triangle on a tetrahedron made it
//! non-manifold with no volume.
use super::common::{stats, TETRA};

#[test]
fn a_lone_collapsed_triangle_is_open_and_has_no_volume() {
    let s = stats("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 1 2\n");
    assert!(!s.closed);
    assert_eq!(s.volume, None);
    assert!(s.volume_reason.is_some());
    assert_eq!((s.degenerate_triangles, s.collapsed_triangles), (1, 1));
    assert_eq!((s.boundary_edges, s.non_manifold_edges), (0, 0));
}

#[test]
fn a_tetrahedron_with_a_collapsed_triangle_keeps_its_volume() {
    let s = stats(&format!("{TETRA}f 1 2 2\nf 3 3 3\n"));
    assert!(s.closed);
    assert_eq!((s.boundary_edges, s.non_manifold_edges, s.inconsistent_edges), (0, 0, 0));
    assert_eq!(s.collapsed_triangles, 2);
    assert!((s.volume.unwrap() - 1.0 / 6.0).abs() < 1e-15);
}
