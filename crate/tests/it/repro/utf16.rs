//! UTF-16 text with a BOM was refused as binary.
use super::common::{stats_with, TETRA};

#[test]
fn utf16_le_with_bom_loads() {
    let mut bytes = vec![0xff, 0xfe];
    bytes.extend(TETRA.encode_utf16().flat_map(u16::to_le_bytes));
    let (s, warnings) = stats_with(&bytes, &[]);
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!((s.vertices, s.triangles), (4, 4));
    assert!((s.volume.unwrap() - 1.0 / 6.0).abs() < 1e-15);
}
