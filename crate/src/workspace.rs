//! Meshes by id, with what is derived from them. The worker (through `wasm`) and the tests
//! drive the core through this one type, so later features (BVHs, simplification results,
//! transforms) hang off an entry here rather than new globals.

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::obj::{self, MaterialLibraries};
use crate::progress::Progress;
use crate::stats::MeshStats;
use std::collections::BTreeMap;

pub type MeshId = u32;

#[derive(Debug)]
pub struct Entry {
    pub name: String,
    pub mesh: Mesh,
    pub stats: MeshStats,
    pub warnings: Vec<String>,
}

#[derive(Debug, Default)]
pub struct Workspace {
    entries: BTreeMap<MeshId, Entry>,
    next_id: MeshId,
    libraries: MaterialLibraries,
}

impl Workspace {
    pub fn new() -> Self {
        Self { next_id: 1, ..Default::default() }
    }

    /// Makes an `.mtl` the user supplied available to later loads that name it.
    pub fn add_material_library(&mut self, name: &str, bytes: Vec<u8>) {
        self.libraries.insert(name, bytes);
    }

    /// Parses an OBJ and keeps it. On error nothing is added, so other meshes are untouched.
    pub fn load_obj(&mut self, name: &str, bytes: &[u8], progress: &mut Progress) -> Result<MeshId> {
        let loaded = obj::load(bytes, &self.libraries, progress)?;
        progress.report("measuring", 0.0)?;
        let stats = MeshStats::of(&loaded.mesh);
        progress.report("measuring", 1.0)?;
        Ok(self.insert(Entry { name: name.to_string(), mesh: loaded.mesh, stats, warnings: loaded.warnings }))
    }

    fn insert(&mut self, entry: Entry) -> MeshId {
        let id = self.next_id;
        self.next_id += 1;
        self.entries.insert(id, entry);
        id
    }

    pub fn remove(&mut self, id: MeshId) -> Result<()> {
        self.entries.remove(&id).map(|_| ()).ok_or(Error::UnknownMesh(id))
    }

    pub fn get(&self, id: MeshId) -> Result<&Entry> {
        self.entries.get(&id).ok_or(Error::UnknownMesh(id))
    }

    pub fn ids(&self) -> impl Iterator<Item = MeshId> + '_ {
        self.entries.keys().copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

    #[test]
    fn a_failed_load_keeps_the_others() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut Progress::none()).unwrap();
        let err = ws.load_obj("bad.obj", b"v 0 0 nan\n", &mut Progress::none()).unwrap_err();
        assert_eq!(err.line(), Some(1));
        let b = ws.load_obj("b.obj", TRI, &mut Progress::none()).unwrap();
        assert_ne!(a, b);
        assert_eq!(ws.ids().collect::<Vec<_>>(), vec![a, b]);
        assert_eq!(ws.get(a).unwrap().stats.triangles, 1);
    }

    #[test]
    fn removed_ids_are_not_reused() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut Progress::none()).unwrap();
        ws.remove(a).unwrap();
        assert_eq!(ws.remove(a), Err(Error::UnknownMesh(a)));
        assert!(ws.get(a).is_err());
        let b = ws.load_obj("b.obj", TRI, &mut Progress::none()).unwrap();
        assert!(b > a);
    }

    #[test]
    fn libraries_added_first_colour_later_loads() {
        let mut ws = Workspace::new();
        ws.add_material_library("m.mtl", b"newmtl g\nKd 0 1 0\n".to_vec());
        let obj = b"mtllib m.mtl\nusemtl g\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let id = ws.load_obj("x.obj", obj, &mut Progress::none()).unwrap();
        assert_eq!(ws.get(id).unwrap().mesh.parts()[0].color, Some([0.0, 1.0, 0.0]));
    }
}
