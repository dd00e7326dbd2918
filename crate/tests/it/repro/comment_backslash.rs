//! `# exported to C:\models\` swallowed the following `v` and shifted every later index.
use super::common::stats;

#[test]
fn a_windows_path_in_a_comment_drops_no_vertex() {
    let s =
        stats("# exported to C:\\models\\\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n");
    assert_eq!(s.vertices, 4);
    assert!(s.closed);
    assert!((s.volume.unwrap() - 1.0 / 6.0).abs() < 1e-15);
}
