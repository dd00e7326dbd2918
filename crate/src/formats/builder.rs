//! What every non-OBJ reader shares: raw positions welded as triangles use them
//! ([`crate::weld`]), parts and materials, and optional per-corner UVs and normals and
//! per-vertex colours, which come into being at their first value so a plain file pays nothing.
//! Readers feed raw vertices (with their attribute values, if any) and triangles over raw
//! indices; [`Builder::finish`] makes the checked [`Mesh`].

use crate::error::{Error, Result};
use crate::mesh::{CornerAttribute, Material, Mesh, Part, MISSING};
use crate::obj::attributes::Colors;
use crate::weld::Welder;
use glam::Vec3;

#[derive(Default)]
pub(crate) struct Builder {
    welder: Welder,
    triangles: Vec<[u32; 3]>,
    triangle_parts: Vec<u32>,
    triangle_materials: Vec<u32>,
    parts: Vec<Part>,
    materials: Vec<Material>,
    part: u32,
    material: u32,
    uv_values: Vec<[f32; 2]>,
    uv_index: Vec<[u32; 3]>,
    normal_values: Vec<[f32; 3]>,
    normal_index: Vec<[u32; 3]>,
    colors: Colors,
    pub warnings: Vec<String>,
}

/// Per-corner values of one triangle, as indices into what [`Builder::uv`] / [`Builder::normal`]
/// returned, or `None` when the triangle has none.
pub(crate) type Corners = Option<[u32; 3]>;

impl Builder {
    pub fn with_capacity(vertices: usize, triangles: usize) -> Self {
        let mut b = Builder::default();
        b.triangles.reserve(triangles);
        b.triangle_parts.reserve(triangles);
        b.triangle_materials.reserve(triangles);
        let _ = vertices;
        b
    }

    /// Starts a new part (every later triangle belongs to it).
    pub fn part(&mut self, name: Option<String>) {
        self.parts.push(Part { name, color: None });
        self.part = self.parts.len() as u32 - 1;
    }

    /// Adds a material and returns its id (select it with [`Builder::use_material`]).
    pub fn material(&mut self, material: Material) -> u32 {
        self.materials.push(material);
        self.materials.len() as u32 - 1
    }

    pub fn use_material(&mut self, id: u32) {
        self.material = id;
    }

    /// The next raw vertex; its index is the number of earlier ones.
    pub fn vertex(&mut self, p: Vec3, color: Option<[f32; 3]>) {
        self.colors.push(self.welder.raw_len(), color, 0);
        self.welder.push(p);
    }

    pub fn raw_vertices(&self) -> usize {
        self.welder.raw_len()
    }

    /// Adds a UV value and returns its index.
    pub fn uv(&mut self, uv: [f32; 2]) -> u32 {
        self.uv_values.push(uv);
        self.uv_values.len() as u32 - 1
    }

    pub fn normal(&mut self, n: [f32; 3]) -> u32 {
        self.normal_values.push(n);
        self.normal_values.len() as u32 - 1
    }

    pub fn uv_count(&self) -> usize {
        self.uv_values.len()
    }

    pub fn normal_count(&self) -> usize {
        self.normal_values.len()
    }

    /// A triangle over raw vertex indices, with its corners' UV and normal indices when it has
    /// them. An index beyond the raw vertices is returned as the error, for the reader to say
    /// where it was.
    pub fn triangle(&mut self, raw: [u32; 3], uvs: Corners, normals: Corners) -> std::result::Result<(), u32> {
        let n = self.welder.raw_len();
        if let Some(&bad) = raw.iter().find(|&&i| i as usize >= n) {
            return Err(bad);
        }
        let t = self.triangles.len();
        push_corners(&mut self.uv_index, t, uvs);
        push_corners(&mut self.normal_index, t, normals);
        let ids = raw.map(|i| self.welder.id(i as usize));
        self.triangles.push(ids);
        if self.parts.is_empty() {
            self.part(None);
        }
        self.triangle_parts.push(self.part);
        if self.materials.is_empty() {
            self.material(Material::default());
        }
        self.triangle_materials.push(self.material);
        Ok(())
    }

    /// The mesh: `format` names the file kind in the "no faces" error.
    pub fn finish(mut self, format: &str) -> Result<(Mesh, Vec<String>)> {
        if self.triangles.is_empty() {
            return Err(Error::NoFaces {
                detail: format!("{} vertices and no triangle in the {format} file", self.welder.raw_len()),
            });
        }
        let t = self.triangles.len();
        let colors = std::mem::take(&mut self.colors);
        let colors = colors.finish(self.welder.remap(), self.welder.positions().len());
        if let Some((_, conflicts)) = &colors {
            if *conflicts > 0 {
                self.warnings.push(format!(
                    "vertices at one position with different colours: {conflicts}; merged, the first colour kept"
                ));
            }
        }
        // Parts a reader opened but gave no triangle are dropped, renumbering the others.
        let mut used = vec![false; self.parts.len()];
        for &p in &self.triangle_parts {
            used[p as usize] = true;
        }
        let mut renumber = vec![0u32; self.parts.len()];
        let mut parts = Vec::new();
        for (i, p) in self.parts.into_iter().enumerate() {
            if used[i] {
                renumber[i] = parts.len() as u32;
                parts.push(p);
            }
        }
        let triangle_parts: Vec<u32> = self.triangle_parts.iter().map(|&p| renumber[p as usize]).collect();
        for (&p, &m) in triangle_parts.iter().zip(&self.triangle_materials) {
            let slot = &mut parts[p as usize].color;
            if slot.is_none() {
                *slot = self.materials[m as usize].color;
            }
        }
        let mut mesh = Mesh::new(self.welder.into_positions(), self.triangles, triangle_parts, parts)?
            .with_materials(self.triangle_materials, self.materials)?;
        let mut warnings = self.warnings;
        let uvs = partial(self.uv_values, self.uv_index, t, "texture coordinates", "UV (0, 0)", &mut warnings);
        if let Some(uvs) = uvs {
            mesh = mesh.with_partial_uvs(uvs)?;
        }
        let normals = partial(self.normal_values, self.normal_index, t, "normals", "computed normals", &mut warnings);
        if let Some(normals) = normals {
            mesh = mesh.with_partial_normals(normals)?;
        }
        if let Some((colors, _)) = colors {
            mesh = mesh.with_colors(colors)?;
        }
        Ok((mesh, warnings))
    }
}

fn push_corners(index: &mut Vec<[u32; 3]>, triangle: usize, corners: Corners) {
    match corners {
        Some(c) => {
            index.resize(triangle, [MISSING; 3]);
            index.push(c);
        }
        None if !index.is_empty() => index.push([MISSING; 3]),
        None => {}
    }
}

/// The attribute, if any triangle had one, its index padded with [`MISSING`] to every
/// triangle, and a warning saying how many triangles have none (their corners get `fill`).
fn partial<const N: usize>(
    values: Vec<[f32; N]>,
    mut index: Vec<[u32; 3]>,
    triangles: usize,
    what: &str,
    fill: &str,
    warnings: &mut Vec<String>,
) -> Option<CornerAttribute<N>> {
    if index.is_empty() {
        return None;
    }
    index.resize(triangles, [MISSING; 3]);
    let missing = index.iter().filter(|c| c.contains(&MISSING)).count();
    if missing > 0 {
        warnings.push(format!(
            "triangles without {what} in a file whose others have them: {missing}; their corners get {fill}"
        ));
    }
    Some(CornerAttribute::new(values, index))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welds_and_keeps_what_it_was_given() {
        let mut b = Builder::default();
        for p in [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::X] {
            b.vertex(p, None);
        }
        b.part(Some("a".into()));
        b.triangle([0, 1, 2], None, None).unwrap();
        let uv = b.uv([0.5, 0.5]);
        b.triangle([0, 2, 3], Some([uv; 3]), None).unwrap();
        assert_eq!(b.triangle([0, 1, 9], None, None), Err(9));
        let (m, w) = b.finish("STL").unwrap();
        assert_eq!(m.positions().len(), 3);
        assert_eq!(m.triangles(), &[[0, 1, 2], [0, 2, 1]]);
        assert_eq!(m.uvs().unwrap().triangle(0), [[0.0, 0.0]; 3]);
        assert_eq!(m.uvs().unwrap().triangle(1), [[0.5, 0.5]; 3]);
        assert!(w[0].starts_with("triangles without texture coordinates in a file whose others have them: 1"), "{w:?}");
        assert_eq!(m.parts()[0].name.as_deref(), Some("a"));
    }

    #[test]
    fn no_triangles_is_no_faces() {
        let mut b = Builder::default();
        b.vertex(Vec3::ZERO, None);
        assert!(matches!(b.finish("PLY"), Err(Error::NoFaces { .. })));
    }
}
