//! What the tests share (unit tests here and the integration tests in tests/): the shared real
//! models and the closed-form meshes checks are built on. Not part of the product's API.

use crate::mesh::{Mesh, Part};
use glam::Vec3;
use std::fmt::Write;
use std::path::PathBuf;

/// FNV-1a over 64-bit words: the examples' output fingerprints (a change meant to keep an
/// output bit for bit must keep its hash).
pub fn fnv1a(words: impl IntoIterator<Item = u64>) -> u64 {
    words.into_iter().fold(0xcbf2_9ce4_8422_2325, |h, w| (h ^ w).wrapping_mul(0x0100_0000_01b3))
}

/// Marsaglia's xorshift64: the tests' reproducible stream (seeded per test, no dependency).
pub struct Rng(pub u64);

impl Rng {
    // Not `Iterator::next`: the stream never ends, and every caller wants the bits themselves.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    /// Uniform in [0, 1) with 24 random bits.
    pub fn f(&mut self) -> f32 {
        (self.next() >> 40) as f32 / (1u64 << 24) as f32
    }
    pub fn v(&mut self) -> Vec3 {
        Vec3::new(self.f(), self.f(), self.f())
    }
    /// Uniform in [0, 1) with 53 random bits.
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// 0, 1 or 2: coordinates that make ties and coplanar cases common.
    pub fn small(&mut self) -> f64 {
        (self.next() % 3) as f64
    }
}

/// `../shared/models` (or `MESHSCOPE_MODELS`). Absent on a developer's machine it is a skip
/// that says so; under `CI=true` it is a failure, so CI can never pass by skipping.
pub fn models_dir() -> Option<PathBuf> {
    let dir = match std::env::var_os("MESHSCOPE_MODELS") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/models"),
    };
    if dir.join("PROVENANCE.md").is_file() {
        return Some(dir);
    }
    let ci = std::env::var("CI").is_ok_and(|v| !v.is_empty() && v != "false" && v != "0");
    assert!(!ci, "CI is set but the shared models are missing at {}", dir.display());
    eprintln!("skipped: ../shared/models not found (set MESHSCOPE_MODELS)");
    None
}

/// A shared model, loaded as the app loads it.
pub fn load_model(file: &str) -> Option<Mesh> {
    let dir = models_dir()?;
    let bytes = std::fs::read(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"));
    let loaded = crate::obj::load(&bytes, &crate::MaterialLibraries::default(), &mut crate::Progress::none());
    Some(loaded.unwrap_or_else(|e| panic!("{file}: {e}")).mesh)
}

/// One unnamed part holding every triangle.
pub fn single_part(positions: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Mesh {
    let n = triangles.len();
    Mesh::new(positions, triangles, vec![0; n], vec![Part { name: None, color: None }]).unwrap()
}

/// The cube [0, side]³ + offset, 12 outward-facing triangles.
pub fn cube(side: f32, offset: Vec3) -> Mesh {
    let p = (0..8)
        .map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32) * side + offset)
        .collect();
    #[rustfmt::skip]
    let t = vec![
        [0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
        [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5],
    ];
    single_part(p, t)
}

/// A closed, finely tessellated sphere (UV grid), as OBJ text.
pub fn uv_sphere_obj(nu: usize, nv: usize) -> String {
    let mut s = String::new();
    writeln!(s, "v 0 1 0").unwrap();
    for i in 1..nv {
        let th = std::f64::consts::PI * i as f64 / nv as f64;
        for j in 0..nu {
            let ph = 2.0 * std::f64::consts::PI * j as f64 / nu as f64;
            writeln!(s, "v {} {} {}", th.sin() * ph.cos(), th.cos(), th.sin() * ph.sin()).unwrap();
        }
    }
    writeln!(s, "v 0 -1 0").unwrap();
    let ring = |i: usize, j: usize| 2 + (i - 1) * nu + j % nu;
    for j in 0..nu {
        writeln!(s, "f 1 {} {}", ring(1, j + 1), ring(1, j)).unwrap();
    }
    for i in 1..nv - 1 {
        for j in 0..nu {
            let (a, b, c, d) = (ring(i, j), ring(i, j + 1), ring(i + 1, j + 1), ring(i + 1, j));
            writeln!(s, "f {a} {b} {c}\nf {a} {c} {d}").unwrap();
        }
    }
    let south = 2 + (nv - 1) * nu;
    for j in 0..nu {
        writeln!(s, "f {south} {} {}", ring(nv - 1, j), ring(nv - 1, j + 1)).unwrap();
    }
    s
}

/// A workspace holding one closed 528-triangle ball per name (`uv_sphere_obj(24, 12)`).
pub fn balls(names: &[&str]) -> (crate::Workspace, Vec<crate::workspace::MeshId>) {
    let mut ws = crate::Workspace::new();
    let ball = uv_sphere_obj(24, 12);
    let ids = names.iter().map(|n| ws.load_obj(n, ball.as_bytes(), &mut crate::Progress::none()).unwrap()).collect();
    (ws, ids)
}

/// Octahedron subdivided `n` times, vertices projected on the unit sphere, as OBJ.
pub fn octa_ball_obj(n: u32) -> String {
    use glam::DVec3;
    let mut v = vec![DVec3::X, DVec3::NEG_X, DVec3::Y, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z];
    let mut f: Vec<[usize; 3]> =
        vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    for _ in 0..n {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::new();
        let mut m = |a: usize, b: usize, v: &mut Vec<DVec3>| {
            *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                v.push(((v[a] + v[b]) * 0.5).normalize());
                v.len() - 1
            })
        };
        for [a, b, c] in f {
            let (ab, bc, ca) = (m(a, b, &mut v), m(b, c, &mut v), m(c, a, &mut v));
            next.extend([[a, ab, ca], [ab, b, bc], [ca, bc, c], [ab, bc, ca]]);
        }
        f = next;
    }
    let mut s = String::new();
    for p in &v {
        s.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    for [a, b, c] in f {
        s.push_str(&format!("f {} {} {}\n", a + 1, b + 1, c + 1));
    }
    s
}
