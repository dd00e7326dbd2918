//! Native timing/quality driver for the simplifier.
//!
//! `cargo run --release --example simplify -- FILE RATIO [OUT.obj] [--classic[=PASSES]] [--lock-border] [--max-error=E] [--fast] [--trace]`
//! (`--fast`: the fast engine, `quality: "fast"`)
//! prints the triangle counts, the stop reason, QEM's error estimate and the simplify time alone
//! (best of a few runs; no I/O), and writes OUT.obj (with the mesh's `vt`/`vn`) for ../shared/tools/hausdorff.py.
//! `--max-error=E` replaces the ratio by a bound E (relative to the bbox diagonal) and prints
//! the distance the engine measured to hold it. `--trace` first prints the CPU time spent in each progress stage of one run (one row per
//! report: the batched passes report once each), the profile a change should be judged by.

use meshscope::simplify::{self, Method, Options, Target};
use meshscope::{MaterialLibraries, Progress};
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flags: Vec<&String> = args.iter().filter(|a| a.starts_with("--")).collect();
    let plain: Vec<&String> = args.iter().filter(|a| !a.starts_with("--")).collect();
    let file = plain.first().expect("usage: simplify FILE RATIO [OUT.obj] [--classic[=PASSES]] [--lock-border]");
    let ratio: f64 = plain.get(1).map_or(0.1, |r| r.parse().expect("ratio"));
    let out = plain.get(2);
    let bytes = std::fs::read(file).expect("read");
    let mesh = meshscope::obj::load(&bytes, &MaterialLibraries::default(), &mut Progress::none()).expect("load").mesh;
    let mut options = Options { target: Target { ratio: Some(ratio), ..Target::default() }, ..Options::default() };
    for f in &flags {
        if let Some(rest) = f.strip_prefix("--classic") {
            options.method = Method::Classic;
            options.passes = rest.strip_prefix('=').map(|p| p.parse().expect("passes"));
        } else if *f == "--fast" {
            options.quality = simplify::SimplifyQuality::Fast;
        } else if *f == "--lock-border" {
            options.lock_border = true;
        } else if let Some(e) = f.strip_prefix("--max-error=") {
            options.target = Target { max_error: Some(e.parse().expect("max error")), ..Target::NONE };
        }
    }
    if flags.iter().any(|f| *f == "--trace") {
        // CPU time between progress reports, by stage: where a run spends its time.
        let mut last = cpu_ns();
        let mut last_stage = String::from("start");
        let mut rows: Vec<(String, f64)> = Vec::new();
        let mut f = |stage: meshscope::progress::ProgressStage, _: f64| {
            let now = cpu_ns();
            rows.push((std::mem::replace(&mut last_stage, stage.label().to_string()), (now - last) as f64 / 1e6));
            last = now;
            true
        };
        simplify::simplify(&mesh, &options, &mut Progress::new(&mut f)).expect("simplify");
        rows.push((last_stage.clone(), (cpu_ns() - last) as f64 / 1e6));
        for (stage, ms) in rows {
            println!("  {stage:<12} {ms:8.2} ms");
        }
    }
    let runs = std::env::var("RUNS").ok().and_then(|r| r.parse().ok()).unwrap_or(if mesh.triangles().len() > 200_000 {
        1
    } else {
        3
    });
    let mut best = f64::INFINITY;
    let mut best_cpu = f64::INFINITY;
    let mut result = None;
    for _ in 0..runs {
        let c0 = cpu_ns();
        let t0 = Instant::now();
        let r = simplify::simplify(&mesh, &options, &mut Progress::none()).expect("simplify");
        best = best.min(t0.elapsed().as_secs_f64() * 1e3);
        best_cpu = best_cpu.min((cpu_ns() - c0) as f64 / 1e6);
        result = Some(r);
    }
    let r = result.unwrap();
    println!(
        "{file}: {} -> {} triangles ({:.2}%), {} collapses, stop: {}, error estimate {:.5}%, {:.1} ms wall, {:.1} ms CPU ({:.2} M input tris/s of CPU)",
        r.triangles_in,
        r.triangles_out,
        100.0 * r.triangles_out as f64 / r.triangles_in as f64,
        r.collapses,
        r.stop,
        100.0 * r.max_error_estimate,
        best,
        best_cpu,
        r.triangles_in as f64 / best_cpu / 1e3
    );
    // The output's fingerprint: a change meant to keep the result bit for bit must keep it.
    let words = r
        .mesh
        .triangles()
        .iter()
        .flatten()
        .copied()
        .chain(r.mesh.positions().iter().flat_map(|p| p.to_array().map(f32::to_bits)));
    let h = meshscope::testing::fnv1a(words.map(u64::from));
    println!("  output hash {h:016x}, pruned {} pieces ({} triangles)", r.pruned.parts, r.pruned.triangles);
    if let Some(d) = r.measured_error {
        println!(
            "  measured (two-sided sampled, as the report): max {:.4}% mean {:.5}%",
            100.0 * d.max,
            100.0 * d.mean
        );
    }
    for s in &r.stages {
        println!(
            "  pass {}: {} triangles ({:.1}%), folds {}, non-manifold edges created {}",
            s.pass,
            s.triangles,
            100.0 * s.triangles as f64 / r.triangles_in as f64,
            s.folds,
            s.non_manifold_created
        );
    }
    if let Some(path) = out {
        // The app's own OBJ writer: `vt`/`vn` and `usemtl` come along where the input had them.
        std::fs::write(path, meshscope::export::to_obj(&r.mesh, "simplified", None)).expect("write");
    }
}

/// This thread's CPU time in ns (Linux schedstat), so a busy machine does not inflate timings;
/// 0 where unavailable.
fn cpu_ns() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse().ok())
        .unwrap_or(0)
}
