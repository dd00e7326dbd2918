//! OBJ bytes → mesh → stats. A zero byte splits the input into an OBJ and a material library
//! `m.mtl`, so the `.mtl` path is fuzzed too. Either a mesh whose invariants and stats hold
//! (topology recounted independently, volume finite or a reason, no NaN), or one clean error
//! line whose line number is a line of the file.
#![no_main]

use libfuzzer_sys::fuzz_target;
use meshscope::obj::{lines::decode, load};
use meshscope::{MaterialLibraries, MeshStats, Progress};
use meshscope_fuzz::{check_mesh, check_stats};

fn line_count(bytes: &[u8]) -> usize {
    let Ok(text) = decode(bytes) else { return 0 };
    text.replace("\r\n", "\n").split(['\n', '\r']).count()
}

fuzz_target!(|data: &[u8]| {
    let (obj, mtl) = match data.iter().position(|&b| b == 0) {
        Some(k) => (&data[..k], Some(&data[k + 1..])),
        None => (data, None),
    };
    let mut libs = MaterialLibraries::default();
    if let Some(m) = mtl {
        libs.insert("m.mtl", m.to_vec());
    }
    match load(obj, &libs, &mut Progress::none()) {
        Ok(loaded) => {
            let m = &loaded.mesh;
            assert!(!m.triangles().is_empty(), "Ok means at least one triangle");
            check_mesh(m);
            assert_eq!(meshscope::weld::weld(m.positions()).0.len(), m.positions().len(), "identical positions merged");
            check_stats(m, &MeshStats::of(m));
            for w in &loaded.warnings {
                assert!(!w.is_empty() && !w.contains('\n'), "one-line warning {w:?}");
            }
        }
        Err(e) => {
            let msg = e.to_string();
            assert!(!msg.is_empty() && !msg.contains('\n') && !msg.contains("NaN"), "one clean line: {msg:?}");
            if let Some(line) = e.line() {
                let lines = line_count(obj);
                assert!(line >= 1 && line <= lines, "line {line} of a {lines}-line file: {msg}");
                assert!(msg.starts_with(&format!("line {line}: ")), "{msg}");
            }
        }
    }
});
