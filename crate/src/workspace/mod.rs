//! Meshes by id, with what is derived from them and the scene around them. The worker (through
//! `bindings`), the CLI and the tests drive the core through this one type.
//!
//! An entry's mesh never changes: a model is moved by its placement, and an operation that
//! makes new geometry (simplify) makes a new entry that names its source. Copies share the
//! immutable mesh and everything cached from it (BVH, level trees), so copying is cheap and
//! nothing one copy does can change the other. The scene attributes (names, placement,
//! visibility, colour, tombstones) are in `scene`; the recipe that rebuilds it all after a
//! trap, under the same ids, is in `recipe`.
//!
//! Ids are never reused.

// One file per feature, each adding its operations to `Workspace` in its own `impl` block.
pub(crate) mod bounds;
pub(crate) mod check;
pub(crate) mod collide;
pub(crate) mod experiments;
pub(crate) mod export;
pub(crate) mod lineage;
pub(crate) mod proxies;
pub(crate) mod recipe;
pub(crate) mod scene;
pub(crate) mod simplify;

pub use export::{ExportFormat, ExportOptions, ExportedFile};
pub use scene::{CopyOptions, EntryState, LoadOptions, ModelInfo, Origin, Pick, Placement, ScenePatch, Up};

use crate::error::{Error, Result};
use crate::formats::split::DrawArrays;
use crate::formats::Loaded;
use crate::mesh::Mesh;
use crate::obj::MaterialLibraries;
use crate::progress::{Progress, ProgressStage};
use crate::simplify::SimplifyMethod;
use crate::stats::MeshStats;
use glam::{DMat4, DVec3};
use std::collections::BTreeMap;
use std::rc::Rc;

pub type MeshId = u32;

/// The simplification step that made a level: its method and the classic passes it ran.
pub(crate) type LevelStep = (SimplifyMethod, u32);

/// The geometry of an entry and what is computed from it, shared by every copy.
#[derive(Debug)]
pub struct Shared {
    pub mesh: Mesh,
    pub stats: MeshStats,
    pub warnings: Vec<String>,
    pub cache: crate::cache::Cache,
    /// Images the file carried inside it (a GLB's textures); what is made from it draws with them.
    pub images: Vec<crate::formats::Image>,
}

impl Shared {
    pub fn new(mesh: Mesh, warnings: Vec<String>) -> Shared {
        let stats = MeshStats::of(&mesh);
        Shared { mesh, stats, warnings, cache: Default::default(), images: Vec::new() }
    }

    /// A loaded file with the stats of its mesh.
    fn measured(loaded: Loaded, stats: MeshStats) -> Shared {
        Shared { mesh: loaded.mesh, stats, warnings: loaded.warnings, cache: Default::default(), images: loaded.images }
    }
}

#[derive(Debug, Clone)]
pub struct Entry {
    pub name: String,
    pub origin: Origin,
    shared: Rc<Shared>,
    placement: Placement,
    /// Model → scene, always `placement.matrix()`.
    transform: DMat4,
    pub visible: bool,
    pub color: Option<u32>,
    pub up: Up,
    pub state: EntryState,
    /// A loaded entry: how many material libraries were registered when it loaded (a replay
    /// registers as many first).
    libraries: usize,
    /// A simplified entry: the method and the classic passes of the step that made it.
    level: Option<LevelStep>,
}

impl Entry {
    fn new(name: String, origin: Origin, shared: Rc<Shared>, placement: Placement) -> Entry {
        Entry {
            name,
            origin,
            shared,
            placement,
            transform: placement.matrix(),
            visible: true,
            color: None,
            up: Up::Y,
            state: EntryState::Live,
            libraries: 0,
            level: None,
        }
    }

    pub fn mesh(&self) -> &Mesh {
        &self.shared.mesh
    }

    pub fn stats(&self) -> &MeshStats {
        &self.shared.stats
    }

    pub fn warnings(&self) -> &[String] {
        &self.shared.warnings
    }

    pub fn cache(&self) -> &crate::cache::Cache {
        &self.shared.cache
    }

    pub fn shared(&self) -> &Shared {
        &self.shared
    }

    pub fn placement(&self) -> Placement {
        self.placement
    }

    pub fn transform(&self) -> DMat4 {
        self.transform
    }

    fn set_placement(&mut self, p: Placement) {
        self.placement = p;
        self.transform = p.matrix();
    }

    /// Whether two entries hold the very same mesh (a copy and its source).
    pub fn shares_mesh_with(&self, other: &Entry) -> bool {
        Rc::ptr_eq(&self.shared, &other.shared)
    }
}

#[derive(Debug)]
pub struct Workspace {
    entries: BTreeMap<MeshId, Entry>,
    next_id: MeshId,
    libraries: MaterialLibraries,
    /// Names of the material libraries in the order they were registered.
    library_names: Vec<String>,
}

impl Default for Workspace {
    fn default() -> Self {
        Self::new()
    }
}

impl Workspace {
    pub fn new() -> Self {
        Self {
            entries: BTreeMap::new(),
            next_id: 1,
            libraries: MaterialLibraries::default(),
            library_names: Vec::new(),
        }
    }

    /// Makes a companion file the user supplied (an `.mtl`, a glTF `.bin`, a texture image)
    /// available, by its file name, to later loads and exports that name it.
    pub fn add_material_library(&mut self, name: &str, bytes: Vec<u8>) {
        self.libraries.insert(name, bytes);
        self.library_names.push(name.to_string());
    }

    /// [`Workspace::load`] in the file's own coordinates.
    pub fn load_obj(&mut self, file: &str, bytes: &[u8], progress: &mut Progress) -> Result<MeshId> {
        self.load(file, bytes, &LoadOptions::default(), progress)
    }

    /// Reads a mesh file of any format the core reads ([`crate::formats::load`]: by content,
    /// then by `file`'s extension) and keeps it, named after its file (numbered if the name is
    /// taken). On error (or cancel) nothing is added and no id is used.
    pub fn load(&mut self, file: &str, bytes: &[u8], options: &LoadOptions, progress: &mut Progress) -> Result<MeshId> {
        if let Some(p) = &options.placement {
            p.check()?;
        }
        let shared = load_shared(file, bytes, &self.libraries, progress)?;
        Ok(self.add_loaded(file, shared, options))
    }

    /// [`Workspace::load`] for a viewer: the file's bytes are freed once parsed, and the arrays
    /// it draws the mesh from are made while the stats are measured (on the pool, beside them).
    pub fn load_drawn(
        &mut self,
        file: &str,
        bytes: Vec<u8>,
        options: &LoadOptions,
        progress: &mut Progress,
    ) -> Result<(MeshId, DrawArrays)> {
        if let Some(p) = &options.placement {
            p.check()?;
        }
        let loaded = read_file(file, &bytes, &self.libraries, progress)?;
        drop(bytes);
        progress.report(ProgressStage::Measuring, 0.0)?;
        let (stats, draw) = crate::par::join(|| MeshStats::of(&loaded.mesh), || DrawArrays::of(&loaded.mesh));
        let shared = Shared::measured(loaded, stats);
        progress.report(ProgressStage::Measuring, 1.0)?;
        Ok((self.add_loaded(file, shared, options), draw))
    }

    fn add_loaded(&mut self, file: &str, shared: Shared, options: &LoadOptions) -> MeshId {
        let placement = match options.placement {
            Some(p) => p,
            None if options.arrange => self.arranged(&shared.stats),
            None => Placement::IDENTITY,
        };
        let name = self.unique_name(file, None);
        let mut entry = Entry::new(name, Origin::Loaded { file: file.to_string() }, Rc::new(shared), placement);
        entry.color = options.color;
        entry.up = options.up.unwrap_or_default();
        entry.libraries = self.library_names.len();
        self.insert(entry)
    }

    fn insert(&mut self, entry: Entry) -> MeshId {
        let id = self.next_id;
        self.next_id += 1;
        self.entries.insert(id, entry);
        id
    }

    /// A new entry showing the same mesh, with its own name ("spot.obj (2)"), placement
    /// (beside its source unless given) and colour (its source's unless given).
    pub fn copy(&mut self, id: MeshId, options: &CopyOptions) -> Result<MeshId> {
        if let Some(p) = &options.placement {
            p.check()?;
        }
        let placement = match options.placement {
            Some(p) => p,
            None => self.beside(id)?,
        };
        let source = self.get(id)?;
        let mut entry = Entry::new(
            self.unique_name(&source.name, None),
            Origin::CopyOf { source: id },
            source.shared.clone(),
            placement,
        );
        entry.color = options.color.or(source.color);
        entry.up = source.up;
        Ok(self.insert(entry))
    }

    /// A live entry (what every operation on a model works on).
    pub fn get(&self, id: MeshId) -> Result<&Entry> {
        self.entries.get(&id).filter(|e| e.state == EntryState::Live).ok_or(Error::UnknownMesh(id))
    }

    /// An entry in any state (lineage walks through deleted and retained ones).
    fn any(&self, id: MeshId) -> Result<&Entry> {
        self.entries.get(&id).ok_or(Error::UnknownMesh(id))
    }

    /// The live entries' ids, ascending.
    pub fn ids(&self) -> impl Iterator<Item = MeshId> + '_ {
        self.entries.iter().filter(|(_, e)| e.state == EntryState::Live).map(|(id, _)| *id)
    }
}

/// Bytes → mesh, stats and warnings, within the limits (`crate::limits`).
fn load_shared(file: &str, bytes: &[u8], libraries: &MaterialLibraries, progress: &mut Progress) -> Result<Shared> {
    let loaded = read_file(file, bytes, libraries, progress)?;
    progress.report(ProgressStage::Measuring, 0.0)?;
    let stats = MeshStats::of(&loaded.mesh);
    let shared = Shared::measured(loaded, stats);
    progress.report(ProgressStage::Measuring, 1.0)?;
    Ok(shared)
}

/// Bytes → mesh and warnings, within the limits.
fn read_file(file: &str, bytes: &[u8], libraries: &MaterialLibraries, progress: &mut Progress) -> Result<Loaded> {
    crate::limits::check_before_parse(file, bytes)?;
    let loaded = crate::formats::load(file, bytes, libraries, progress)?;
    crate::limits::check_mesh(loaded.mesh.triangles().len())?;
    Ok(loaded)
}

impl Workspace {
    /// The nearest model under a scene-space ray, among `candidates` (the visible ones), through
    /// each model's cached BVH: the ray goes into the model's frame, the mesh stays put.
    pub fn pick(&self, candidates: &[MeshId], origin: DVec3, dir: DVec3) -> Option<Pick> {
        let mut best: Option<Pick> = None;
        for &id in candidates {
            let Ok(e) = self.get(id) else { continue };
            let inv = e.transform.inverse();
            let o = inv.transform_point3(origin).as_vec3();
            let d = inv.transform_vector3(dir).as_vec3();
            let bvh = e.cache().bvh(e.mesh());
            if let Some((t, triangle)) = bvh.ray_first_hit(e.mesh(), o, d) {
                let t = t as f64;
                if best.is_none_or(|b| t < b.t) {
                    best = Some(Pick { id, t, triangle });
                }
            }
        }
        best
    }

    /// Moves a live entry (the tests' and the CLI's shorthand for an `update` of its placement).
    pub fn place(&mut self, id: MeshId, placement: Placement) -> Result<()> {
        self.update(id, &ScenePatch { placement: Some(placement), ..ScenePatch::default() }).map(|_| ())
    }

    /// The mesh as OBJ text, in file coordinates or as placed in the scene.
    pub fn export_obj(&self, id: MeshId, placed: bool) -> Result<String> {
        let e = self.get(id)?;
        Ok(crate::export::to_obj(e.mesh(), &e.name, placed.then_some(e.transform)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

    fn none() -> Progress<'static> {
        Progress::none()
    }

    fn at(x: f64, y: f64, z: f64) -> Placement {
        Placement { position: [x, y, z], ..Placement::IDENTITY }
    }

    #[test]
    fn a_failed_load_keeps_the_others() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let err = ws.load_obj("bad.obj", b"v 0 0 nan\n", &mut none()).unwrap_err();
        assert_eq!(err.line(), Some(1));
        assert_eq!(err.code(), crate::error::ErrorCode::BadInput);
        let b = ws.load_obj("b.obj", TRI, &mut none()).unwrap();
        assert_ne!(a, b);
        assert_eq!(ws.ids().collect::<Vec<_>>(), vec![a, b]);
        assert_eq!(ws.get(a).unwrap().stats().triangles, 1);
    }

    #[test]
    fn purged_ids_are_not_reused() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        assert!(ws.purge(a));
        assert!(!ws.purge(a), "purged twice: nothing to free");
        assert_eq!(ws.get(a).map(|_| ()), Err(Error::UnknownMesh(a)));
        let b = ws.load_obj("b.obj", TRI, &mut none()).unwrap();
        assert!(b > a);
    }

    #[test]
    fn a_cancelled_load_adds_nothing() {
        let mut ws = Workspace::new();
        let mut stop = |_: ProgressStage, _: f64| false;
        assert_eq!(ws.load_obj("a.obj", TRI, &mut Progress::new(&mut stop)), Err(Error::Cancelled));
        assert_eq!(ws.ids().count(), 0);
        assert_eq!(ws.load_obj("a.obj", TRI, &mut none()).unwrap(), 1, "the cancelled load used no id");
    }

    #[test]
    fn files_past_the_limits_are_refused_with_code_limit() {
        let mut ws = Workspace::new();
        let big = vec![b' '; crate::schema::LIMITS.max_file_bytes + 1];
        let e = ws.load_obj("big.obj", &big, &mut none()).unwrap_err();
        assert_eq!(e.code(), crate::error::ErrorCode::Limit, "{e}");
        assert_eq!(ws.ids().count(), 0);
    }

    #[test]
    fn libraries_added_first_colour_later_loads() {
        let mut ws = Workspace::new();
        ws.add_material_library("m.mtl", b"newmtl g\nKd 0 1 0\n".to_vec());
        let obj = b"mtllib m.mtl\nusemtl g\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
        let id = ws.load_obj("x.obj", obj, &mut none()).unwrap();
        assert_eq!(ws.get(id).unwrap().mesh().parts()[0].color, Some([0.0, 1.0, 0.0]));
    }

    #[test]
    fn copies_share_the_mesh_but_not_the_placement() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let b = ws.copy(a, &CopyOptions::default()).unwrap();
        assert!(ws.get(a).unwrap().shares_mesh_with(ws.get(b).unwrap()));
        assert_eq!(ws.get(b).unwrap().origin, Origin::CopyOf { source: a });
        ws.place(b, at(2.0, 0.0, 0.0)).unwrap();
        assert_eq!(ws.get(a).unwrap().transform(), DMat4::IDENTITY);
        assert_eq!(ws.get(b).unwrap().transform(), DMat4::from_translation(DVec3::X * 2.0));
        ws.purge(a);
        assert_eq!(ws.get(b).unwrap().stats().triangles, 1, "the copy outlives its source");
    }

    #[test]
    fn placements_must_be_finite_with_a_positive_scale() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let ok = Placement { position: [0.0, -0.3, 0.0], rotation: [2.0, -1.2, 0.3], scale: 0.02 };
        ws.place(a, ok).unwrap();
        for bad in [
            Placement { scale: 0.0, ..ok },
            Placement { scale: -1.0, ..ok },
            Placement { position: [f64::NAN, 0.0, 0.0], ..ok },
            Placement { rotation: [0.0, f64::INFINITY, 0.0], ..ok },
        ] {
            assert!(matches!(ws.place(a, bad), Err(Error::InvalidArgument(_))), "{bad:?}");
        }
        assert_eq!(ws.get(a).unwrap().placement(), ok, "a refused placement changes nothing");
        assert_eq!(ws.place(99, ok), Err(Error::UnknownMesh(99)));
    }

    #[test]
    fn a_placement_and_its_matrix_agree_both_ways() {
        let p = Placement { position: [1.0, -2.0, 0.5], rotation: [0.3, -1.2, 2.0], scale: 0.02 };
        let m = p.matrix();
        let q = Placement::from_matrix(&m);
        assert!(q.matrix().abs_diff_eq(m, 1e-12), "{q:?}");
        // R = Rz·Ry·Rx: x first, about the fixed axes.
        let r = DMat4::from_rotation_z(2.0) * DMat4::from_rotation_y(-1.2) * DMat4::from_rotation_x(0.3);
        let want = DMat4::from_translation(DVec3::new(1.0, -2.0, 0.5)) * r * DMat4::from_scale(DVec3::splat(0.02));
        assert!(m.abs_diff_eq(want, 1e-12));
    }

    const TETRA: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

    #[test]
    fn pick_finds_the_nearest_model_through_its_placement() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TETRA, &mut none()).unwrap();
        let b = ws.copy(a, &CopyOptions { placement: Some(at(0.0, 0.0, 5.0)), ..CopyOptions::default() }).unwrap();
        // Looking down -z from z = 10 through (0.2, 0.2): b (moved to z 5..6) is in front of a.
        let hit = ws.pick(&[a, b], DVec3::new(0.2, 0.2, 10.0), DVec3::NEG_Z).unwrap();
        assert_eq!(hit.id, b);
        assert!((hit.t - (10.0 - 5.6)).abs() < 1e-5, "{hit:?}");
        assert_eq!(ws.pick(&[a], DVec3::new(0.2, 0.2, 10.0), DVec3::NEG_Z).unwrap().id, a);
        assert!(ws.pick(&[a, b], DVec3::new(3.0, 3.0, 10.0), DVec3::NEG_Z).is_none());
        assert_eq!(ws.get(a).unwrap().cache().builds(), 1, "one BVH for the mesh and its copy");
    }

    #[test]
    fn placed_box_and_alignment() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TETRA, &mut none()).unwrap();
        let p = Placement { scale: 2.0, ..at(1.0, 0.0, 0.0) };
        ws.place(a, p).unwrap();
        let b = ws.placed_box(a).unwrap();
        assert_eq!((b.min, b.max), ([1.0, 0.0, 0.0], [3.0, 2.0, 2.0]));
        let moved = ws.placed_box_at(a, &at(0.0, -1.0, 0.0)).unwrap();
        assert_eq!((moved.min, moved.max), ([0.0, -1.0, 0.0], [1.0, 0.0, 1.0]));
        assert_eq!(ws.get(a).unwrap().placement(), p, "asking about another placement moves nothing");
        let aligned = ws.aligned_placement(a).unwrap();
        assert!((aligned.scale - 2.0).abs() < 1e-9, "alignment keeps the scale");
        ws.place(a, aligned).unwrap();
    }
}
