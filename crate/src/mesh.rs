//! The indexed triangle mesh every other module works on.
//!
//! Triangle ids are positions in `triangles`: the OBJ file order after fan triangulation. Every
//! API (and the CLI) reports triangles by that id, so nothing may reorder them.
//!
//! Besides positions a mesh may carry what the file said about its surface: per-corner UVs and
//! normals ([`CornerAttribute`], indexed separately from positions so a UV seam or a crease is
//! corners of one position with different values) and per-vertex colours. Each is `None` when
//! the file has none, so a plain mesh pays one empty `Option` per attribute and nothing else.

pub use crate::bounds::Aabb;
use crate::error::{Error, Result};
use glam::{DVec3, Vec3};

#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The `o`/`g` name, or `None` for faces before any name.
    pub name: Option<String>,
    /// Diffuse colour of the part's first material, when its library was given.
    pub color: Option<[f32; 3]>,
}

/// A material a run of triangles uses (`usemtl`): colours follow these, not the parts, since
/// one `o` may hold several `usemtl` runs.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Material {
    /// The `usemtl` name, or `None` for triangles before any `usemtl` (or built without one).
    pub name: Option<String>,
    /// Its diffuse colour (`Kd`), when a supplied library defines it.
    pub color: Option<[f32; 3]>,
    /// Image file names its library gives, by what three.js does with them.
    pub maps: TextureMaps,
}

/// The texture images a material names, as written in its library (an MTL's `map_Kd` and
/// kin, a glTF's image URI or name), without the MTL's `-s 1 1 1`-style options. Each slot is
/// one three.js material map, so the viewer can hand them over without knowing the format.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TextureMaps {
    /// `map_Kd`; glTF `baseColorTexture` (three.js `map`).
    pub diffuse: Option<String>,
    /// `map_Ks` (`specularMap`).
    pub specular: Option<String>,
    /// `map_Ke`; glTF `emissiveTexture` (`emissiveMap`).
    pub emissive: Option<String>,
    /// `norm`; glTF `normalTexture` (`normalMap`).
    pub normal: Option<String>,
    /// `map_Bump`, `bump` (`bumpMap`).
    pub bump: Option<String>,
    /// `map_d` (`alphaMap`).
    pub alpha: Option<String>,
    /// `disp` (`displacementMap`).
    pub displacement: Option<String>,
}

impl TextureMaps {
    /// Every slot: the three.js material property it feeds, its MTL keyword, its file.
    pub fn slots(&self) -> [(&'static str, &'static str, Option<&str>); 7] {
        [
            ("map", "map_Kd", self.diffuse.as_deref()),
            ("specularMap", "map_Ks", self.specular.as_deref()),
            ("emissiveMap", "map_Ke", self.emissive.as_deref()),
            ("normalMap", "norm", self.normal.as_deref()),
            ("bumpMap", "map_Bump", self.bump.as_deref()),
            ("alphaMap", "map_d", self.alpha.as_deref()),
            ("displacementMap", "disp", self.displacement.as_deref()),
        ]
    }

    /// Every named map with the three.js material property it feeds.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &str)> {
        self.slots().into_iter().filter_map(|(k, _, v)| v.map(|v| (k, v)))
    }

    pub fn is_empty(&self) -> bool {
        self.iter().next().is_none()
    }
}

/// `values[index[t][k]]` is the value at corner k of triangle t; a position with several values
/// (a UV seam, a crease) simply has corners with different indices.
#[derive(Debug, Clone, PartialEq)]
pub struct CornerAttribute<const N: usize> {
    pub values: Vec<[f32; N]>,
    pub index: Vec<[u32; 3]>,
}

/// A corner index meaning "no value": only in what [`Mesh::with_partial_uvs`] and
/// [`Mesh::with_partial_normals`] take, never in a mesh.
pub const MISSING: u32 = u32::MAX;

impl<const N: usize> CornerAttribute<N> {
    pub fn new(values: Vec<[f32; N]>, index: Vec<[u32; 3]>) -> Self {
        CornerAttribute { values, index }
    }

    /// One value per position, no seams: corner k of triangle t takes the value of its vertex.
    pub fn per_vertex(values: Vec<[f32; N]>, triangles: &[[u32; 3]]) -> Self {
        CornerAttribute { values, index: triangles.to_vec() }
    }

    /// The three values of triangle `t`.
    pub fn triangle(&self, t: usize) -> [[f32; N]; 3] {
        self.index[t].map(|i| self.values[i as usize])
    }

    /// Positions whose corners carry more than one distinct value (by value, with -0.0 equal
    /// to 0.0, so a file repeating a value under two indices makes no seam).
    pub fn seam_vertices(&self, triangles: &[[u32; 3]], positions: usize) -> usize {
        const NONE: u32 = u32::MAX;
        let key = |i: u32| self.values[i as usize].map(|c| (c + 0.0).to_bits());
        let mut first = vec![NONE; positions];
        let mut seam = vec![false; positions];
        for (tri, idx) in triangles.iter().zip(&self.index) {
            for (&v, &i) in tri.iter().zip(idx) {
                let f = &mut first[v as usize];
                if *f == NONE {
                    *f = i;
                } else if *f != i && key(*f) != key(i) {
                    seam[v as usize] = true;
                }
            }
        }
        seam.into_iter().filter(|&s| s).count()
    }

    /// Corners whose index is [`MISSING`].
    pub fn missing_corners(&self) -> usize {
        self.index.iter().flatten().filter(|&&i| i == MISSING).count()
    }

    fn check(&self, triangles: usize, what: &str) -> Result<()> {
        if self.index.len() != triangles {
            return Err(Error::InvalidMesh(format!(
                "{} {what} index triples for {triangles} triangles",
                self.index.len()
            )));
        }
        if let Some(i) = self.values.iter().position(|v| v.iter().any(|c| !c.is_finite())) {
            return Err(Error::InvalidMesh(format!("{what} value {i} is not finite")));
        }
        let n = self.values.len() as u64;
        if let Some(t) = self.index.iter().position(|t| t.iter().any(|&i| i as u64 >= n)) {
            return Err(Error::InvalidMesh(format!("triangle {t} refers to a {what} value beyond the {n} given")));
        }
        Ok(())
    }
}

// Scans of a mesh for its box, per thread, so a test can prove a hot path never makes one.
#[cfg(test)]
thread_local! {
    pub(crate) static BBOX_SCANS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

#[derive(Debug, Clone)]
pub struct Mesh {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    triangle_parts: Vec<u32>,
    parts: Vec<Part>,
    triangle_materials: Vec<u32>,
    materials: Vec<Material>,
    uvs: Option<CornerAttribute<2>>,
    normals: Option<CornerAttribute<3>>,
    colors: Option<Vec<[f32; 3]>>,
}

/// Compressed sparse rows: the items of row `r` are `items[offsets[r]..offsets[r + 1]]`.
/// One allocation for all rows instead of a `Vec` per vertex.
#[derive(Debug, Clone, PartialEq)]
pub struct Csr {
    offsets: Vec<u32>,
    items: Vec<u32>,
}

impl Csr {
    pub fn row(&self, r: usize) -> &[u32] {
        &self.items[self.offsets[r] as usize..self.offsets[r + 1] as usize]
    }

    pub fn rows(&self) -> usize {
        self.offsets.len() - 1
    }
}

impl Mesh {
    /// Checks the invariants the rest of the core relies on: finite positions, indices in range,
    /// one part id per triangle, part ids in range. Without materials of its own (see
    /// [`Mesh::with_materials`]) each part is its own material, with the part's name and colour.
    pub fn new(
        positions: Vec<Vec3>,
        triangles: Vec<[u32; 3]>,
        triangle_parts: Vec<u32>,
        parts: Vec<Part>,
    ) -> Result<Self> {
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(Error::InvalidMesh(format!("vertex {i} has a non-finite coordinate")));
        }
        let n = positions.len() as u64;
        if let Some(t) = triangles.iter().position(|t| t.iter().any(|&v| v as u64 >= n)) {
            return Err(Error::InvalidMesh(format!("triangle {t} refers to a vertex beyond the {n} given")));
        }
        if triangle_parts.len() != triangles.len() {
            return Err(Error::InvalidMesh(format!(
                "{} part ids for {} triangles",
                triangle_parts.len(),
                triangles.len()
            )));
        }
        if let Some(t) = triangle_parts.iter().position(|&p| p as usize >= parts.len()) {
            return Err(Error::InvalidMesh(format!("triangle {t} has a part id beyond the {} parts", parts.len())));
        }
        let materials =
            parts.iter().map(|p| Material { name: p.name.clone(), color: p.color, ..Material::default() }).collect();
        let triangle_materials = triangle_parts.clone();
        Ok(Mesh {
            positions,
            triangles,
            triangle_parts,
            parts,
            triangle_materials,
            materials,
            uvs: None,
            normals: None,
            colors: None,
        })
    }

    /// Adds texture coordinates: one index triple per triangle, every index in range, every
    /// value finite.
    pub fn with_uvs(mut self, uvs: CornerAttribute<2>) -> Result<Self> {
        uvs.check(self.triangles.len(), "UV")?;
        self.uvs = Some(uvs);
        Ok(self)
    }

    /// Adds the file's normals, checked like [`Mesh::with_uvs`]. They are kept as written (not
    /// renormalised): they are what the file said, and [`Mesh::vertex_normals`] stays the
    /// computed ones.
    pub fn with_normals(mut self, normals: CornerAttribute<3>) -> Result<Self> {
        normals.check(self.triangles.len(), "normal")?;
        self.normals = Some(normals);
        Ok(self)
    }

    /// [`Mesh::with_uvs`] for a file where some faces have UVs and others not: corners marked
    /// [`MISSING`] get one shared value (0, 0), a texel the model's other faces do not depend on.
    pub fn with_partial_uvs(self, mut uvs: CornerAttribute<2>) -> Result<Self> {
        if uvs.missing_corners() > 0 {
            let fill = uvs.values.len() as u32;
            uvs.values.push([0.0, 0.0]);
            uvs.index.iter_mut().flatten().filter(|i| **i == MISSING).for_each(|i| *i = fill);
        }
        self.with_uvs(uvs)
    }

    /// [`Mesh::with_normals`] for a file where some faces have normals and others not: corners
    /// marked [`MISSING`] get their vertex's computed normal ([`Mesh::vertex_normals`]), one
    /// value per such vertex, so those faces shade as they would without file normals.
    pub fn with_partial_normals(self, mut normals: CornerAttribute<3>) -> Result<Self> {
        if normals.missing_corners() > 0 {
            let computed = self.vertex_normals();
            let mut added = vec![MISSING; self.positions.len()];
            for (tri, idx) in self.triangles.iter().zip(&mut normals.index) {
                for (&v, i) in tri.iter().zip(idx) {
                    if *i == MISSING {
                        let slot = &mut added[v as usize];
                        if *slot == MISSING {
                            *slot = normals.values.len() as u32;
                            normals.values.push(computed[v as usize].to_array());
                        }
                        *i = *slot;
                    }
                }
            }
        }
        self.with_normals(normals)
    }

    /// Adds per-vertex colours (linear RGB as the file gave it, usually 0..1): one per position,
    /// each finite.
    pub fn with_colors(mut self, colors: Vec<[f32; 3]>) -> Result<Self> {
        if colors.len() != self.positions.len() {
            return Err(Error::InvalidMesh(format!("{} colours for {} vertices", colors.len(), self.positions.len())));
        }
        if let Some(i) = colors.iter().position(|c| c.iter().any(|x| !x.is_finite())) {
            return Err(Error::InvalidMesh(format!("colour of vertex {i} is not finite")));
        }
        self.colors = Some(colors);
        Ok(self)
    }

    /// The file's texture coordinates, per corner.
    pub fn uvs(&self) -> Option<&CornerAttribute<2>> {
        self.uvs.as_ref()
    }

    /// The file's normals, per corner (see [`Mesh::vertex_normals`] for computed ones).
    pub fn file_normals(&self) -> Option<&CornerAttribute<3>> {
        self.normals.as_ref()
    }

    /// Per-vertex colours, indexed like [`Mesh::positions`].
    pub fn vertex_colors(&self) -> Option<&[[f32; 3]]> {
        self.colors.as_deref()
    }

    /// Replaces the materials: one material id per triangle, each in range.
    pub fn with_materials(mut self, triangle_materials: Vec<u32>, materials: Vec<Material>) -> Result<Self> {
        if triangle_materials.len() != self.triangles.len() {
            return Err(Error::InvalidMesh(format!(
                "{} material ids for {} triangles",
                triangle_materials.len(),
                self.triangles.len()
            )));
        }
        if let Some(t) = triangle_materials.iter().position(|&m| m as usize >= materials.len()) {
            return Err(Error::InvalidMesh(format!(
                "triangle {t} has a material id beyond the {} materials",
                materials.len()
            )));
        }
        self.triangle_materials = triangle_materials;
        self.materials = materials;
        Ok(self)
    }

    /// Material id per triangle (an index into [`Mesh::materials`]).
    pub fn triangle_materials(&self) -> &[u32] {
        &self.triangle_materials
    }

    pub fn materials(&self) -> &[Material] {
        &self.materials
    }

    /// Triangles per part, indexed like [`Mesh::parts`].
    pub fn part_triangle_counts(&self) -> Vec<usize> {
        let mut counts = vec![0usize; self.parts.len()];
        for &p in &self.triangle_parts {
            counts[p as usize] += 1;
        }
        counts
    }

    /// Triangles per material, indexed like [`Mesh::materials`].
    pub fn material_triangle_counts(&self) -> Vec<usize> {
        let mut counts = vec![0usize; self.materials.len()];
        for &m in &self.triangle_materials {
            counts[m as usize] += 1;
        }
        counts
    }

    /// Heap bytes the mesh holds (capacities, not lengths: what stays resident), names aside.
    pub fn heap_bytes(&self) -> usize {
        fn attribute<const N: usize>(a: &Option<CornerAttribute<N>>) -> usize {
            a.as_ref().map_or(0, |a| a.values.capacity() * 4 * N + a.index.capacity() * 12)
        }
        self.positions.capacity() * 12
            + self.triangles.capacity() * 12
            + (self.triangle_parts.capacity() + self.triangle_materials.capacity()) * 4
            + self.parts.capacity() * std::mem::size_of::<Part>()
            + self.materials.capacity() * std::mem::size_of::<Material>()
            + attribute(&self.uvs)
            + attribute(&self.normals)
            + self.colors.as_ref().map_or(0, |c| c.capacity() * 12)
    }

    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    pub fn triangle_parts(&self) -> &[u32] {
        &self.triangle_parts
    }

    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    pub fn corners(&self, t: usize) -> [Vec3; 3] {
        self.triangles[t].map(|v| self.positions[v as usize])
    }

    pub fn bbox(&self) -> Aabb {
        #[cfg(test)]
        BBOX_SCANS.with(|n| n.set(n.get() + 1));
        let mut b = Aabb::EMPTY;
        for t in &self.triangles {
            for &v in t {
                b.grow(self.positions[v as usize]);
            }
        }
        b
    }

    /// Triangles around each vertex, in increasing triangle id.
    pub fn vertex_triangles(&self) -> Csr {
        let mut offsets = vec![0u32; self.positions.len() + 1];
        for t in &self.triangles {
            for &v in t {
                offsets[v as usize + 1] += 1;
            }
        }
        for i in 1..offsets.len() {
            offsets[i] += offsets[i - 1];
        }
        let mut fill = offsets.clone();
        let mut items = vec![0u32; self.triangles.len() * 3];
        for (ti, t) in self.triangles.iter().enumerate() {
            for &v in t {
                let slot = &mut fill[v as usize];
                items[*slot as usize] = ti as u32;
                *slot += 1;
            }
        }
        Csr { offsets, items }
    }

    /// Area-weighted vertex normals: the unnormalised cross product already carries twice the
    /// area, so big triangles dominate and slivers do not tilt the normal. Vertices with no
    /// surface around them get +Z rather than NaN, which would poison the renderer's bounds.
    /// Accumulated in f64: near the f32 limit a cross product of f32 edges overflows to
    /// infinity and the sum of two opposite infinities is NaN.
    pub fn vertex_normals(&self) -> Vec<Vec3> {
        let mut acc = vec![DVec3::ZERO; self.positions.len()];
        // In pieces, one call each: V8 tiers a WASM function up only between calls, so one
        // loop over a fresh instance's first big mesh would run in baseline code.
        for tris in self.triangles.chunks(NORMAL_PIECE) {
            add_normals(tris, &self.positions, &mut acc);
        }
        acc.into_iter().map(|n| n.try_normalize().map_or(Vec3::Z, |n| n.as_vec3())).collect()
    }
}

/// Triangles per call of [`add_normals`].
const NORMAL_PIECE: usize = 1 << 15;

/// Adds each triangle's cross product to its corners, in triangle order.
#[inline(never)]
fn add_normals(tris: &[[u32; 3]], positions: &[Vec3], acc: &mut [DVec3]) {
    for t in tris {
        let [a, b, c] = t.map(|v| positions[v as usize].as_dvec3());
        let n = (b - a).cross(c - a);
        for &v in t {
            acc[v as usize] += n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tetra() -> Mesh {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z];
        let t = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        Mesh::new(p, t, vec![0; 4], vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn rejects_out_of_range_index() {
        let err = Mesh::new(vec![Vec3::ZERO], vec![[0, 0, 1]], vec![0], vec![Part { name: None, color: None }]);
        assert!(matches!(err, Err(Error::InvalidMesh(_))));
    }

    #[test]
    fn rejects_non_finite_position() {
        let err = Mesh::new(vec![Vec3::new(0.0, f32::NAN, 0.0)], vec![], vec![], vec![]);
        assert!(matches!(err, Err(Error::InvalidMesh(_))));
    }

    #[test]
    fn rejects_part_id_out_of_range() {
        let err = Mesh::new(vec![Vec3::ZERO; 3], vec![[0, 1, 2]], vec![1], vec![Part { name: None, color: None }]);
        assert!(matches!(err, Err(Error::InvalidMesh(_))));
    }

    #[test]
    fn csr_lists_every_incident_triangle_once() {
        let m = tetra();
        let csr = m.vertex_triangles();
        assert_eq!(csr.rows(), 4);
        assert_eq!(csr.row(0), &[0, 1, 3]);
        assert_eq!(csr.row(3), &[1, 2, 3]);
        let total: usize = (0..4).map(|r| csr.row(r).len()).sum();
        assert_eq!(total, 12);
    }

    #[test]
    fn normals_point_outward_on_a_closed_tetrahedron() {
        let m = tetra();
        let n = m.vertex_normals();
        let centroid = m.positions().iter().copied().sum::<Vec3>() / 4.0;
        for (p, n) in m.positions().iter().zip(&n) {
            assert!((*p - centroid).dot(*n) > 0.0, "normal {n} at {p} points inward");
            assert!((n.length() - 1.0).abs() < 1e-6);
        }
    }

    #[test]
    fn isolated_vertex_gets_a_unit_normal() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(5.0)];
        let m = Mesh::new(p, vec![[0, 1, 2]], vec![0], vec![Part { name: None, color: None }]).unwrap();
        assert_eq!(m.vertex_normals()[3], Vec3::Z);
        assert_eq!(m.vertex_normals()[0], Vec3::Z);
    }

    /// Regression (issue 5, defect 2): f32 cross products of edges near 3e38 overflowed and
    /// the normals came out NaN.
    #[test]
    fn normals_stay_finite_near_the_f32_limit() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::Z].into_iter().map(|v| v * 3.0e38 - 1.0e38).collect();
        let t = vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]];
        let m = Mesh::new(p, t, vec![0; 4], vec![Part { name: None, color: None }]).unwrap();
        for (n, unit) in m.vertex_normals().into_iter().zip(tetra().vertex_normals()) {
            assert!(n.is_finite() && (n - unit).length() < 1e-6, "{n} vs {unit}");
        }
    }

    #[test]
    fn parts_are_the_default_materials() {
        let parts =
            vec![Part { name: Some("a".into()), color: Some([1.0, 0.0, 0.0]) }, Part { name: None, color: None }];
        let m = Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![[0, 1, 2], [0, 2, 1]], vec![1, 0], parts).unwrap();
        assert_eq!(m.triangle_materials(), &[1, 0]);
        assert_eq!(
            m.materials()[0],
            Material { name: Some("a".into()), color: Some([1.0, 0.0, 0.0]), ..Material::default() }
        );
        assert_eq!(m.part_triangle_counts(), vec![1, 1]);
        let m = m.with_materials(vec![0, 0], vec![Material::default()]).unwrap();
        assert_eq!(m.material_triangle_counts(), vec![2]);
        assert!(m.clone().with_materials(vec![0], vec![]).is_err());
        assert!(m.with_materials(vec![0, 1], vec![Material::default()]).is_err());
    }

    fn flat_quad() -> Mesh {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        Mesh::new(p, vec![[0, 1, 2], [0, 2, 3]], vec![0; 2], vec![Part { name: None, color: None }]).unwrap()
    }

    #[test]
    fn a_plain_mesh_has_no_attributes() {
        let m = flat_quad();
        assert!(m.uvs().is_none() && m.file_normals().is_none() && m.vertex_colors().is_none());
        assert!(m.materials()[0].maps.is_empty());
    }

    #[test]
    fn uvs_are_checked_and_kept() {
        let uv = CornerAttribute::new(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], vec![[0, 1, 2], [0, 2, 3]]);
        let m = flat_quad().with_uvs(uv.clone()).unwrap();
        assert_eq!(m.uvs(), Some(&uv));
        assert_eq!(m.uvs().unwrap().triangle(1), [[0.0, 0.0], [1.0, 1.0], [0.0, 1.0]]);
        assert_eq!(m.uvs().unwrap().seam_vertices(m.triangles(), 4), 0);

        let short = CornerAttribute::new(uv.values.clone(), vec![[0, 1, 2]]);
        assert!(matches!(flat_quad().with_uvs(short), Err(Error::InvalidMesh(_))));
        let beyond = CornerAttribute::new(uv.values.clone(), vec![[0, 1, 2], [0, 2, 4]]);
        let err = flat_quad().with_uvs(beyond).unwrap_err();
        assert_eq!(err.to_string(), "invalid mesh: triangle 1 refers to a UV value beyond the 4 given");
        let nan = CornerAttribute::new(vec![[0.0, f32::NAN]], vec![[0, 0, 0], [0, 0, 0]]);
        assert!(matches!(flat_quad().with_uvs(nan), Err(Error::InvalidMesh(_))));
    }

    #[test]
    fn seams_are_positions_with_several_distinct_values() {
        // Vertex 0 and 2 are shared by both triangles; the second triangle gives vertex 0 a
        // different UV (a seam) and vertex 2 the same value under another index (no seam).
        let uv = CornerAttribute::new(
            vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5], [1.0, 1.0]],
            vec![[0, 1, 2], [4, 5, 3]],
        );
        let m = flat_quad().with_uvs(uv).unwrap();
        assert_eq!(m.uvs().unwrap().seam_vertices(m.triangles(), 4), 1);
        let negative_zero = CornerAttribute::new(vec![[0.0, 0.0], [-0.0, 0.0]], vec![[0, 0, 0], [1, 1, 1]]);
        assert_eq!(negative_zero.seam_vertices(m.triangles(), 4), 0);
    }

    #[test]
    fn missing_corners_are_filled() {
        let uv = CornerAttribute::new(vec![[0.5, 0.5]], vec![[0, 0, 0], [0, MISSING, 0]]);
        let m = flat_quad().with_partial_uvs(uv).unwrap();
        assert_eq!(m.uvs().unwrap().values, vec![[0.5, 0.5], [0.0, 0.0]]);
        assert_eq!(m.uvs().unwrap().index[1], [0, 1, 0]);
        let n = CornerAttribute::new(vec![[1.0, 0.0, 0.0]], vec![[0, 0, 0], [MISSING, MISSING, MISSING]]);
        let m = flat_quad().with_partial_normals(n).unwrap();
        let n = m.file_normals().unwrap();
        assert_eq!(n.values.len(), 4, "one computed value per vertex of the second triangle");
        assert_eq!(n.triangle(1), [[0.0, 0.0, 1.0]; 3]);
        assert!(flat_quad().with_uvs(CornerAttribute::new(vec![[0.0; 2]], vec![[0, 0, 0], [0, MISSING, 0]])).is_err());
    }

    #[test]
    fn normals_and_colours_are_checked() {
        let n = CornerAttribute::per_vertex(vec![[0.0, 0.0, 1.0]; 4], flat_quad().triangles());
        let m = flat_quad().with_normals(n).unwrap();
        assert_eq!(m.file_normals().unwrap().triangle(0), [[0.0, 0.0, 1.0]; 3]);
        assert!(flat_quad().with_normals(CornerAttribute::new(vec![[0.0; 3]], vec![[0, 0, 0]])).is_err());
        let m = m.with_colors(vec![[1.0, 0.0, 0.0]; 4]).unwrap();
        assert_eq!(m.vertex_colors().unwrap()[3], [1.0, 0.0, 0.0]);
        assert!(flat_quad().with_colors(vec![[1.0, 0.0, 0.0]; 3]).is_err());
        assert!(flat_quad().with_colors(vec![[f32::INFINITY, 0.0, 0.0]; 4]).is_err());
    }

    #[test]
    fn texture_maps_list_their_three_js_slots() {
        let maps = TextureMaps { diffuse: Some("a.png".into()), bump: Some("b.png".into()), ..TextureMaps::default() };
        assert_eq!(maps.iter().collect::<Vec<_>>(), vec![("map", "a.png"), ("bumpMap", "b.png")]);
        assert!(!maps.is_empty());
    }

    #[test]
    fn bbox_ignores_unreferenced_vertices() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(100.0)];
        let m = Mesh::new(p, vec![[0, 1, 2]], vec![0], vec![Part { name: None, color: None }]).unwrap();
        assert_eq!(m.bbox().max, Vec3::new(1.0, 1.0, 0.0));
        assert!(Aabb::EMPTY.is_empty());
    }
}
