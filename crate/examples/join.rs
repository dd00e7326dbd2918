//! Native profile of the threaded OBJ parse on a generated closed torus (default 1M triangles):
//! the parse's phases at 1, 2, … threads, min of N, same process.
//! `cargo run --release --features threads --example join -- [TRIANGLES] [N]`.
#[cfg(feature = "threads")]
fn main() {
    use meshscope::obj::{chunked_phases, MaterialLibraries};
    use meshscope::par::with_threads;
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: usize = args.first().and_then(|s| s.parse().ok()).unwrap_or(1_000_000);
    let reps: usize = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(5);
    let text = meshscope::obj::torus_text(n);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("torus {n} triangles, {:.1} MB, {cores} cores; ms, min of {reps}", text.len() as f64 / 1e6);
    for threads in 1..=cores.max(2) {
        let mut best: Vec<(&'static str, f64)> = Vec::new();
        for _ in 0..reps {
            let phases = with_threads(threads, || chunked_phases(&text, &MaterialLibraries::default()));
            if best.is_empty() {
                best = phases;
            } else {
                for (b, p) in best.iter_mut().zip(phases) {
                    b.1 = b.1.min(p.1);
                }
            }
        }
        let line: Vec<String> = best.iter().map(|(k, ms)| format!("{k} {ms:.1}")).collect();
        println!("threads {threads}: {}", line.join(", "));
    }
}

#[cfg(not(feature = "threads"))]
fn main() {
    eprintln!("build with --features threads");
}
