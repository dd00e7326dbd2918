//! The one result schema: every struct the binding hands to JavaScript derives `Tsify`, and
//! tsify's TypeScript declaration must describe what serde-wasm-bindgen really produces. The
//! runtime encoding follows the top-level type's settings while each declaration follows its
//! own, so one setting must hold everywhere: `missing_as_null` (a `None` arrives as `null`,
//! declared `T | null`, as JSON.stringify and the CLI expect). This test fails when a type
//! forgets it, before the app meets an `undefined` its types say cannot happen.

use std::fs;
use std::path::Path;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn every_tsify_type_encodes_none_as_null() {
    let mut files = Vec::new();
    rust_files(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"), &mut files);
    let mut missing = Vec::new();
    let mut seen = 0;
    for file in files {
        let text = fs::read_to_string(&file).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let t = line.trim();
            if !(t.starts_with("#[derive(") && t.contains("Tsify")) {
                continue;
            }
            seen += 1;
            let attrs = lines[i + 1..].iter().take_while(|l| l.trim().starts_with("#["));
            if !attrs.clone().any(|l| l.trim().starts_with("#[tsify(") && l.contains("missing_as_null")) {
                missing.push(format!("{}:{}", file.display(), i + 1));
            }
        }
    }
    assert!(seen > 5, "found only {seen} Tsify types: is the scan looking in the right place?");
    assert!(missing.is_empty(), "Tsify types without #[tsify(missing_as_null)]:\n{}", missing.join("\n"));
}
