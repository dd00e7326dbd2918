//! A closed tetrahedron near 3e38 gave closed: true, volume: null, and no reason (NaN inside).
use super::common::stats;

#[test]
fn a_tetrahedron_near_the_f32_limit_has_a_finite_volume() {
    let s = stats("v -3e38 -3e38 -3e38\nv 3e38 -3e38 -3e38\nv -3e38 3e38 -3e38\nv -3e38 -3e38 3e38\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
    assert!(s.closed);
    let v = s.volume.unwrap_or_else(|| panic!("no volume: {:?}", s.volume_reason));
    let edge = 2.0 * 3.0e38f32 as f64;
    assert!(v.is_finite() && (v / (edge * edge * edge / 6.0) - 1.0).abs() < 1e-6, "{v}");
    assert!(s.area.is_finite());
    assert_eq!(s.bbox.min, [-3e38; 3]);
    assert_eq!(s.bbox.max, [3e38; 3]);
}
