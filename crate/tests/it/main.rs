//! The integration tests as one test binary: each file here was its own crate, compiled and
//! linked on its own (and checked again by clippy --all-targets). A file added to this
//! directory needs its `mod` line below (one in repro/ its `#[path]` line in repro.rs);
//! `every_file_is_a_module` fails until it has one.
//!
//! Two stay their own binaries beside this directory: `footprint.rs` (its counting global
//! allocator would see every other test's allocations) and `threads.rs` (built only with the
//! `threads` feature, run by `cargo test --features threads --test threads`).
//!
//! Proptest keys its regression files by this crate root: tests/proptest-regressions/<file>.txt.

mod bounds;
mod check;
mod claims;
mod collapsed_input;
mod collide;
mod formats;
mod formats_fuzz;
mod fuzz;
mod models;
mod properties;
mod repro;
mod schema;
mod simplify;
mod simplify_attribute_cost;
mod simplify_fast;
mod simplify_prune;

/// The `.rs` file names in `dir` (a directory of this one).
fn sources(dir: &str) -> Vec<String> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it").join(dir);
    let names = std::fs::read_dir(&path).unwrap().map(|e| e.unwrap().file_name().into_string().unwrap());
    names.filter(|n| n.ends_with(".rs")).collect()
}

#[test]
fn every_file_is_a_module() {
    let main = include_str!("main.rs");
    for name in sources(".").iter().filter(|n| *n != "main.rs") {
        let module = name.trim_end_matches(".rs");
        assert!(
            main.contains(&format!("\nmod {module};\n")),
            "tests/it/{name} has no `mod {module};` in tests/it/main.rs"
        );
    }
    let repro = include_str!("repro.rs");
    for name in sources("repro") {
        assert!(
            repro.contains(&format!("#[path = \"repro/{name}\"]")),
            "tests/it/repro/{name} has no `#[path]` line in tests/it/repro.rs"
        );
    }
}
