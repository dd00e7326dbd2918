//! Workspace operations for files out: any model or level in any format the core writes, as
//! placed in the scene or in its file's coordinates, and the texture images its materials name
//! (for the viewer and for the files beside an OBJ).
//!
//! Images come from the lineage root (a GLB carries its own; a level draws with its original's)
//! or else from the companion files the user opened ([`Workspace::add_material_library`] takes
//! any file by name: `.mtl`, glTF `.bin`, images). What is in neither is left out; the load
//! said so in its warnings.

use super::{MeshId, Workspace};
use crate::error::Result;
use crate::formats::{self, Image};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// The file kinds the core writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "lowercase")]
#[tsify(missing_as_null)]
pub enum ExportFormat {
    /// OBJ text, its MTL when a material has a name, colour or map, and the texture images.
    #[default]
    Obj,
    /// Binary STL (positions only).
    Stl,
    /// Binary little-endian PLY (colours, per-corner UVs).
    Ply,
    /// GLB with its textures embedded.
    Glb,
}

impl ExportFormat {
    pub fn extension(self) -> &'static str {
        match self {
            ExportFormat::Obj => "obj",
            ExportFormat::Stl => "stl",
            ExportFormat::Ply => "ply",
            ExportFormat::Glb => "glb",
        }
    }

    /// The format a file name asks for, by its extension.
    pub fn from_name(name: &str) -> Option<ExportFormat> {
        let ext = name.rsplit_once('.')?.1.to_ascii_lowercase();
        [ExportFormat::Obj, ExportFormat::Stl, ExportFormat::Ply, ExportFormat::Glb]
            .into_iter()
            .find(|f| f.extension() == ext)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(from_wasm_abi, missing_as_null)]
pub struct ExportOptions {
    pub format: ExportFormat,
    /// As placed in the scene (`true`) or in the file's own coordinates.
    pub placed: bool,
}

/// One written file: its name and bytes.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportedFile {
    pub name: String,
    pub bytes: Vec<u8>,
}

impl Workspace {
    /// The files that make up entry `id` in `options.format`: the model file first, then (OBJ)
    /// its MTL and the images its materials name, each under its file name.
    pub fn export(&self, id: MeshId, options: &ExportOptions) -> Result<Vec<ExportedFile>> {
        let e = self.get(id)?;
        let file_name = self.info(id)?.file_name;
        let stem = file_name.rsplit_once('.').map_or(file_name.as_str(), |(s, _)| s);
        let transform = options.placed.then_some(e.transform());
        let mesh = e.mesh();
        let main = format!("{stem}.{}", options.format.extension());
        Ok(match options.format {
            ExportFormat::Obj => {
                let mtl_name = format!("{stem}.mtl");
                let files = formats::obj_out::write(mesh, &e.name, transform, Some(&mtl_name));
                let mut out = vec![ExportedFile { name: main, bytes: files.obj.into_bytes() }];
                if let Some(mtl) = files.mtl {
                    out.push(ExportedFile { name: mtl_name, bytes: mtl.into_bytes() });
                    for img in self.textures(id)? {
                        out.push(ExportedFile { name: formats::obj_out::map_file_name(&img.name), bytes: img.bytes });
                    }
                }
                out
            }
            ExportFormat::Stl => {
                vec![ExportedFile { name: main, bytes: formats::stl::write(mesh, &e.name, transform) }]
            }
            ExportFormat::Ply => {
                vec![ExportedFile { name: main, bytes: formats::ply::write(mesh, &e.name, transform) }]
            }
            ExportFormat::Glb => {
                let images = self.textures(id)?;
                vec![ExportedFile { name: main, bytes: formats::gltf::write_glb(mesh, &e.name, transform, &images) }]
            }
        })
    }

    /// The images entry `id`'s materials name that the core has (its lineage root's own, or
    /// companion files), each once, by the name its material gives.
    pub fn textures(&self, id: MeshId) -> Result<Vec<Image>> {
        let e = self.get(id)?;
        let root = self.any(self.original_of(id)?)?;
        Ok(formats::textures(e.mesh(), &root.shared.images, &self.libraries).0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Progress;
    use crate::workspace::{LoadOptions, Placement};

    const OBJ: &[u8] = b"mtllib quad.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nusemtl skin\nf 1/1 2/2 3/3 4/4\n";
    const MTL: &[u8] = b"newmtl skin\nKd 1 1 1\nmap_Kd tex/skin.png\n";
    const PNG: &[u8] = b"\x89PNG not really";

    fn textured() -> (Workspace, MeshId) {
        let mut ws = Workspace::new();
        ws.add_material_library("quad.mtl", MTL.to_vec());
        ws.add_material_library("skin.png", PNG.to_vec());
        let id = ws.load("quad.obj", OBJ, &LoadOptions::default(), &mut Progress::none()).unwrap();
        (ws, id)
    }

    fn reload(ws: &mut Workspace, files: &[ExportedFile]) -> MeshId {
        for f in &files[1..] {
            ws.add_material_library(&f.name, f.bytes.clone());
        }
        ws.load(&files[0].name, &files[0].bytes, &LoadOptions::default(), &mut Progress::none()).unwrap()
    }

    #[test]
    fn every_format_reads_back_with_the_same_counts() {
        let (mut ws, id) = textured();
        let placed = Placement { position: [1.0, 2.0, 3.0], rotation: [0.0, 1.0, 0.0], scale: 2.0 };
        ws.place(id, placed).unwrap();
        for format in [ExportFormat::Obj, ExportFormat::Stl, ExportFormat::Ply, ExportFormat::Glb] {
            for placed in [false, true] {
                let files = ws.export(id, &ExportOptions { format, placed }).unwrap();
                assert_eq!(files[0].name, format!("quad.{}", format.extension()));
                let back = reload(&mut ws, &files);
                let (a, b) = (ws.info(id).unwrap().stats, ws.info(back).unwrap().stats);
                assert_eq!((a.triangles, a.vertices), (b.triangles, b.vertices), "{format:?}");
                assert_eq!(b.attributes.uvs, format != ExportFormat::Stl, "{format:?}");
                let want = if placed { ws.placed_box(id).unwrap() } else { a.bbox.clone() };
                for k in 0..3 {
                    assert!((b.bbox.min[k] - want.min[k]).abs() < 1e-5 && (b.bbox.max[k] - want.max[k]).abs() < 1e-5);
                }
            }
        }
    }

    #[test]
    fn an_obj_comes_with_its_mtl_and_images_and_a_glb_embeds_them() {
        let (ws, id) = textured();
        let files = ws.export(id, &ExportOptions::default()).unwrap();
        let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["quad.obj", "quad.mtl", "skin.png"]);
        assert!(
            String::from_utf8_lossy(&files[1].bytes).contains("map_Kd skin.png"),
            "the image beside it, by its name"
        );
        assert_eq!(files[2].bytes, PNG);
        let glb = ws.export(id, &ExportOptions { format: ExportFormat::Glb, placed: false }).unwrap();
        let mut fresh = Workspace::new();
        let back = reload(&mut fresh, &glb);
        assert!(fresh.info(back).unwrap().warnings.is_empty());
        let images = fresh.textures(back).unwrap();
        assert_eq!(images.len(), 1);
        assert_eq!(images[0].bytes, PNG);
        // The same UVs (OBJ convention both ways, through glTF's flipped v).
        let (a, b) = (ws.get(id).unwrap().mesh(), fresh.get(back).unwrap().mesh());
        for t in 0..2 {
            for (p, q) in a.uvs().unwrap().triangle(t).iter().zip(b.uvs().unwrap().triangle(t)) {
                assert!((p[0] - q[0]).abs() < 1e-7 && (p[1] - q[1]).abs() < 1e-7, "{p:?} vs {q:?}");
            }
        }
    }

    #[test]
    fn a_missing_image_is_a_warning_and_levels_draw_with_their_originals_images() {
        let mut ws = Workspace::new();
        ws.add_material_library("quad.mtl", MTL.to_vec());
        let id = ws.load("quad.obj", OBJ, &LoadOptions::default(), &mut Progress::none()).unwrap();
        let w = ws.info(id).unwrap().warnings;
        assert!(w.iter().any(|w| w.contains("'tex/skin.png'")), "{w:?}");
        assert!(ws.textures(id).unwrap().is_empty());
        let obj = ws.export(id, &ExportOptions::default()).unwrap();
        assert_eq!(obj.len(), 2, "OBJ and MTL; the image the core does not have is left out");

        // A GLB's own image, found through the lineage root by what is made from it.
        let glb = textured().0.export(1, &ExportOptions { format: ExportFormat::Glb, placed: false }).unwrap();
        let mut ws = Workspace::new();
        let id = reload(&mut ws, &glb);
        let copy = ws.copy(id, &crate::workspace::CopyOptions::default()).unwrap();
        ws.delete(id).unwrap();
        assert_eq!(ws.textures(copy).unwrap().len(), 1);
        assert_eq!(ExportFormat::from_name("X.GLB"), Some(ExportFormat::Glb));
        assert_eq!(ExportFormat::from_name("x.3mf"), None);
    }
}
