//! The indexed triangle mesh every other module works on.
//!
//! Triangle ids are positions in `triangles`: the OBJ file order after fan triangulation. Every
//! API (and the CLI) reports triangles by that id, so nothing may reorder them.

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
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// The `usemtl` name, or `None` for triangles before any `usemtl` (or built without one).
    pub name: Option<String>,
    /// Its diffuse colour (`Kd`), when a supplied library defines it.
    pub color: Option<[f32; 3]>,
}

#[derive(Debug, Clone)]
pub struct Mesh {
    positions: Vec<Vec3>,
    triangles: Vec<[u32; 3]>,
    triangle_parts: Vec<u32>,
    parts: Vec<Part>,
    triangle_materials: Vec<u32>,
    materials: Vec<Material>,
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
        let materials = parts.iter().map(|p| Material { name: p.name.clone(), color: p.color }).collect();
        let triangle_materials = triangle_parts.clone();
        Ok(Mesh { positions, triangles, triangle_parts, parts, triangle_materials, materials })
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
        for t in &self.triangles {
            let [a, b, c] = t.map(|v| self.positions[v as usize].as_dvec3());
            let n = (b - a).cross(c - a);
            for &v in t {
                acc[v as usize] += n;
            }
        }
        acc.into_iter().map(|n| n.try_normalize().map_or(Vec3::Z, |n| n.as_vec3())).collect()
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
        assert_eq!(m.materials()[0], Material { name: Some("a".into()), color: Some([1.0, 0.0, 0.0]) });
        assert_eq!(m.part_triangle_counts(), vec![1, 1]);
        let m = m.with_materials(vec![0, 0], vec![Material { name: None, color: None }]).unwrap();
        assert_eq!(m.material_triangle_counts(), vec![2]);
        assert!(m.clone().with_materials(vec![0], vec![]).is_err());
        assert!(m.with_materials(vec![0, 1], vec![Material { name: None, color: None }]).is_err());
    }

    #[test]
    fn bbox_ignores_unreferenced_vertices() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::splat(100.0)];
        let m = Mesh::new(p, vec![[0, 1, 2]], vec![0], vec![Part { name: None, color: None }]).unwrap();
        assert_eq!(m.bbox().max, Vec3::new(1.0, 1.0, 0.0));
        assert!(Aabb::EMPTY.is_empty());
    }
}
