//! Native profile of the draw arrays a load makes (`DrawArrays::of`) on the 1M torus (or N),
//! min of R, same process; with a hash of every array so two builds can be compared.
//! `cargo run --release --example draw_arrays [N] [R]` (`--features threads`
//! too for the pool).
fn main() {
    use meshscope::formats::split::DrawArrays;
    use meshscope::obj::{load, torus_text, MaterialLibraries};
    use meshscope::Progress;
    use std::hint::black_box;
    use std::time::Instant;
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let reps: usize = std::env::args().nth(2).and_then(|a| a.parse().ok()).unwrap_or(15);
    let text = torus_text(n);
    let mesh = load(text.as_bytes(), &MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh;
    let mut best = f64::INFINITY;
    for _ in 0..reps {
        let t = Instant::now();
        drop(black_box(DrawArrays::of(black_box(&mesh))));
        best = best.min(t.elapsed().as_secs_f64() * 1e3);
    }
    let d = DrawArrays::of(&mesh);
    // Every array's bits, in a fixed order.
    let floats = d
        .positions
        .iter()
        .chain(&d.normals)
        .chain(d.uvs.iter().flatten())
        .chain(d.colors.iter().flatten())
        .map(|v| u64::from(v.to_bits()));
    let ints = d.indices.iter().chain(d.vertex_map.iter().flatten()).chain(&d.groups).map(|&v| u64::from(v));
    let h = meshscope::testing::fnv1a(floats.chain(ints).chain(d.bounds.to_array().map(f64::to_bits)));
    println!(
        "{} triangles, {} threads: draw arrays {best:.1} ms (min of {reps}), hash {h:016x}",
        mesh.triangles().len(),
        meshscope::par::threads()
    );
}
