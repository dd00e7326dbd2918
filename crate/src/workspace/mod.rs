//! Meshes by id, with what is derived from them. The worker (through `bindings`) and the tests
//! drive the core through this one type.
//!
//! An entry's mesh never changes: a model is moved by its transform, and an operation that
//! makes new geometry (simplify) makes a new entry that names its source. Copies share the
//! immutable mesh and everything cached from it (BVH, level trees), so copying is cheap and
//! nothing one copy does can change the other.
//!
//! Ids are never reused. `restore_next_id` lets the worker rebuild a trapped instance with the
//! very ids the UI already holds, so one id space spans restarts.

// One file per feature, each adding its operations to `Workspace` in its own `impl` block.
mod bounds;
mod check;
mod collide;
mod simplify;

use crate::error::{Error, Result};
use crate::mesh::Mesh;
use crate::obj::{self, MaterialLibraries};
use crate::progress::Progress;
use crate::stats::MeshStats;
use glam::{DMat4, DVec3};
use serde::Serialize;
use std::collections::BTreeMap;
use std::rc::Rc;
use tsify_next::Tsify;

pub type MeshId = u32;

/// Where an entry's mesh came from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(tag = "kind", rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub enum Origin {
    Loaded,
    CopyOf { source: MeshId },
    SimplifiedFrom { source: MeshId },
}

/// What the UI and the CLI are told about an entry (bulk arrays go separately, as typed arrays).
#[derive(Debug, Clone, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct ModelInfo {
    pub id: MeshId,
    pub name: String,
    pub origin: Origin,
    pub stats: MeshStats,
    pub warnings: Vec<String>,
}

/// The geometry of an entry and what is computed from it, shared by every copy.
#[derive(Debug)]
pub struct Shared {
    pub mesh: Mesh,
    pub stats: MeshStats,
    pub warnings: Vec<String>,
    pub cache: crate::cache::Cache,
}

#[derive(Debug, Clone)]
pub struct Entry {
    pub name: String,
    pub origin: Origin,
    shared: Rc<Shared>,
    /// Model → scene: translation, rotation and uniform scale only (checked on the way in).
    transform: DMat4,
}

impl Entry {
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

    pub fn transform(&self) -> DMat4 {
        self.transform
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
}

impl Default for Workspace {
    fn default() -> Self {
        Self::new()
    }
}

impl Workspace {
    pub fn new() -> Self {
        Self { entries: BTreeMap::new(), next_id: 1, libraries: MaterialLibraries::default() }
    }

    /// Makes an `.mtl` the user supplied available to later loads that name it.
    pub fn add_material_library(&mut self, name: &str, bytes: Vec<u8>) {
        self.libraries.insert(name, bytes);
    }

    /// Parses an OBJ and keeps it. On error (or cancel) nothing is added.
    pub fn load_obj(&mut self, name: &str, bytes: &[u8], progress: &mut Progress) -> Result<MeshId> {
        let loaded = obj::load(bytes, &self.libraries, progress)?;
        progress.report("measuring", 0.0)?;
        let stats = MeshStats::of(&loaded.mesh);
        progress.report("measuring", 1.0)?;
        Ok(self.insert_mesh(name, Origin::Loaded, loaded.mesh, stats, loaded.warnings))
    }

    /// Keeps a mesh made by an operation on `source` (e.g. simplification), placed where the
    /// source stands.
    pub fn add_derived(
        &mut self,
        source: MeshId,
        name: &str,
        origin: Origin,
        mesh: Mesh,
        warnings: Vec<String>,
    ) -> Result<MeshId> {
        let transform = self.get(source)?.transform;
        let stats = MeshStats::of(&mesh);
        let id = self.insert_mesh(name, origin, mesh, stats, warnings);
        self.entries.get_mut(&id).expect("just inserted").transform = transform;
        Ok(id)
    }

    fn insert_mesh(
        &mut self,
        name: &str,
        origin: Origin,
        mesh: Mesh,
        stats: MeshStats,
        warnings: Vec<String>,
    ) -> MeshId {
        let shared = Rc::new(Shared { mesh, stats, warnings, cache: Default::default() });
        self.insert(Entry { name: name.to_string(), origin, shared, transform: DMat4::IDENTITY })
    }

    fn insert(&mut self, entry: Entry) -> MeshId {
        let id = self.next_id;
        self.next_id += 1;
        self.entries.insert(id, entry);
        id
    }

    /// A new entry showing the same mesh, with its own name and transform.
    pub fn copy(&mut self, id: MeshId, name: &str) -> Result<MeshId> {
        let source = self.get(id)?;
        let entry = Entry { name: name.to_string(), origin: Origin::CopyOf { source: id }, ..source.clone() };
        Ok(self.insert(entry))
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

    pub fn info(&self, id: MeshId) -> Result<ModelInfo> {
        let e = self.get(id)?;
        Ok(ModelInfo {
            id,
            name: e.name.clone(),
            origin: e.origin,
            stats: e.stats().clone(),
            warnings: e.warnings().to_vec(),
        })
    }

    pub fn rename(&mut self, id: MeshId, name: &str) -> Result<()> {
        self.entries.get_mut(&id).ok_or(Error::UnknownMesh(id))?.name = name.to_string();
        Ok(())
    }

    /// Sets the model → scene transform: column-major 4×4 (three.js `Matrix4.elements`).
    /// Only rigid motions with a uniform positive scale are accepted, because collision maps
    /// one model's boxes into another's frame and a shear or mirror would break that.
    pub fn set_transform(&mut self, id: MeshId, columns: &[f64]) -> Result<()> {
        let m = rigid_with_scale(columns)?;
        self.entries.get_mut(&id).ok_or(Error::UnknownMesh(id))?.transform = m;
        Ok(())
    }

    /// The id the next new entry gets. The worker uses it to rebuild a trapped instance with
    /// the ids the UI already holds; an id at or below one in use is refused.
    pub fn restore_next_id(&mut self, id: MeshId) -> Result<()> {
        let last = self.entries.keys().next_back().copied().unwrap_or(0);
        if id <= last || id == 0 {
            return Err(Error::InvalidArgument(format!("id {id} is not above the last id in use ({last})")));
        }
        self.next_id = id;
        Ok(())
    }
}

/// A hit of a pick ray: which model, where along the ray (in units of the ray's direction),
/// and which triangle (file-order id).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct Pick {
    pub id: MeshId,
    pub t: f64,
    pub triangle: u32,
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

    /// The box around the model as placed in the scene (its transform applied to every vertex,
    /// so it is tight whatever the rotation).
    pub fn placed_box(&self, id: MeshId) -> Result<crate::stats::BoxStats> {
        self.placed_box_as(id, self.get(id)?.transform)
    }

    /// The box the model would have under transform `m` (a placement being worked out, e.g.
    /// re-seating on the ground), without moving it.
    pub fn placed_box_as(&self, id: MeshId, m: DMat4) -> Result<crate::stats::BoxStats> {
        let e = self.get(id)?;
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for t in e.mesh().triangles() {
            for &v in t {
                let p = m.transform_point3(e.mesh().positions()[v as usize].as_dvec3());
                lo = lo.min(p);
                hi = hi.max(p);
            }
        }
        if lo.x > hi.x {
            lo = DVec3::ZERO;
            hi = DVec3::ZERO;
        }
        Ok(crate::stats::BoxStats { min: lo.to_array(), max: hi.to_array() })
    }

    /// The transform that puts the model on its principal axes (centroid at the origin, largest
    /// spread along x), keeping its current scale and position of the centroid: what "align to
    /// local axes" sets.
    pub fn aligned_transform(&self, id: MeshId) -> Result<DMat4> {
        let e = self.get(id)?;
        let frame = crate::align::principal_frame(e.mesh())
            .ok_or_else(|| Error::InvalidArgument("the model has no area to align".into()))?;
        let (scale, _, _) = e.transform.to_scale_rotation_translation();
        let placed_centroid = e.transform.transform_point3(frame.centroid);
        Ok(DMat4::from_translation(placed_centroid) * DMat4::from_scale(scale) * frame.to_local())
    }

    /// The mesh as OBJ text, in file coordinates or as placed in the scene.
    pub fn export_obj(&self, id: MeshId, placed: bool) -> Result<String> {
        let e = self.get(id)?;
        Ok(crate::export::to_obj(e.mesh(), &e.name, placed.then_some(e.transform)))
    }
}

/// Checks a column-major 4×4 for translation · rotation · uniform scale (relative tolerance
/// 1e-6, enough for matrices composed in f32 by three.js).
pub fn rigid_with_scale(columns: &[f64]) -> Result<DMat4> {
    let bad = |why: &str| Error::InvalidArgument(format!("transform {why}"));
    let cols: &[f64; 16] = columns.try_into().map_err(|_| bad("needs 16 numbers (a column-major 4×4)"))?;
    if cols.iter().any(|v| !v.is_finite()) {
        return Err(bad("has a non-finite entry"));
    }
    let m = DMat4::from_cols_array(cols);
    if m.row(3) != glam::DVec4::new(0.0, 0.0, 0.0, 1.0) {
        return Err(bad("is projective: its last row must be 0 0 0 1"));
    }
    let [x, y, z] = [m.x_axis.truncate(), m.y_axis.truncate(), m.z_axis.truncate()];
    let s = x.length();
    if s.is_nan() || s <= 0.0 {
        return Err(bad("has a zero scale"));
    }
    let tol = 1e-6 * s * s;
    let uniform = (y.length_squared() - s * s).abs() <= tol * 2.0 && (z.length_squared() - s * s).abs() <= tol * 2.0;
    let orthogonal = x.dot(y).abs() <= tol && y.dot(z).abs() <= tol && z.dot(x).abs() <= tol;
    if !uniform || !orthogonal {
        return Err(bad("must be a rotation, translation and uniform scale (no shear or stretch)"));
    }
    if x.cross(y).dot(z) <= 0.0 {
        return Err(bad("mirrors the model (negative determinant)"));
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TRI: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

    fn none() -> Progress<'static> {
        Progress::none()
    }

    #[test]
    fn a_failed_load_keeps_the_others() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let err = ws.load_obj("bad.obj", b"v 0 0 nan\n", &mut none()).unwrap_err();
        assert_eq!(err.line(), Some(1));
        let b = ws.load_obj("b.obj", TRI, &mut none()).unwrap();
        assert_ne!(a, b);
        assert_eq!(ws.ids().collect::<Vec<_>>(), vec![a, b]);
        assert_eq!(ws.get(a).unwrap().stats().triangles, 1);
    }

    #[test]
    fn removed_ids_are_not_reused() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        ws.remove(a).unwrap();
        assert_eq!(ws.remove(a), Err(Error::UnknownMesh(a)));
        assert!(ws.get(a).is_err());
        let b = ws.load_obj("b.obj", TRI, &mut none()).unwrap();
        assert!(b > a);
    }

    #[test]
    fn a_cancelled_load_adds_nothing() {
        let mut ws = Workspace::new();
        let mut stop = |_: &str, _: f64| false;
        assert_eq!(ws.load_obj("a.obj", TRI, &mut Progress::new(&mut stop)), Err(Error::Cancelled));
        assert_eq!(ws.ids().count(), 0);
        assert_eq!(ws.load_obj("a.obj", TRI, &mut none()).unwrap(), 1, "the cancelled load used no id");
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
    fn copies_share_the_mesh_but_not_the_transform() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let b = ws.copy(a, "a.obj (copy)").unwrap();
        assert!(ws.get(a).unwrap().shares_mesh_with(ws.get(b).unwrap()));
        assert_eq!(ws.get(b).unwrap().origin, Origin::CopyOf { source: a });
        let moved = DMat4::from_translation(glam::DVec3::new(2.0, 0.0, 0.0));
        ws.set_transform(b, &moved.to_cols_array()).unwrap();
        assert_eq!(ws.get(a).unwrap().transform(), DMat4::IDENTITY);
        assert_eq!(ws.get(b).unwrap().transform(), moved);
        ws.remove(a).unwrap();
        assert_eq!(ws.get(b).unwrap().stats().triangles, 1, "the copy outlives its source");
    }

    #[test]
    fn transforms_must_be_rigid_with_uniform_scale() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let ok = DMat4::from_scale_rotation_translation(
            glam::DVec3::splat(0.02),
            glam::DQuat::from_euler(glam::EulerRot::ZYX, 0.3, -1.2, 2.0),
            glam::DVec3::new(0.0, -0.3, 0.0),
        );
        ws.set_transform(a, &ok.to_cols_array()).unwrap();
        let stretch = DMat4::from_scale(glam::DVec3::new(1.0, 2.0, 1.0));
        let mirror = DMat4::from_scale(glam::DVec3::new(-1.0, 1.0, 1.0));
        let mut nan = DMat4::IDENTITY.to_cols_array();
        nan[12] = f64::NAN;
        for bad in [stretch.to_cols_array(), mirror.to_cols_array(), nan, [0.0; 16]] {
            assert!(matches!(ws.set_transform(a, &bad), Err(Error::InvalidArgument(_))), "{bad:?}");
        }
        assert!(ws.set_transform(a, &[1.0; 3]).is_err());
        assert_eq!(ws.get(a).unwrap().transform(), ok, "a refused transform changes nothing");
        assert_eq!(ws.set_transform(99, &ok.to_cols_array()), Err(Error::UnknownMesh(99)));
    }

    const TETRA: &[u8] = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

    #[test]
    fn pick_finds_the_nearest_model_through_its_transform() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TETRA, &mut none()).unwrap();
        let b = ws.copy(a, "b").unwrap();
        ws.set_transform(b, &DMat4::from_translation(DVec3::new(0.0, 0.0, 5.0)).to_cols_array()).unwrap();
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
        let t =
            DMat4::from_scale_rotation_translation(DVec3::splat(2.0), glam::DQuat::IDENTITY, DVec3::new(1.0, 0.0, 0.0));
        ws.set_transform(a, &t.to_cols_array()).unwrap();
        let b = ws.placed_box(a).unwrap();
        assert_eq!((b.min, b.max), ([1.0, 0.0, 0.0], [3.0, 2.0, 2.0]));
        let moved = ws.placed_box_as(a, DMat4::from_translation(DVec3::new(0.0, -1.0, 0.0))).unwrap();
        assert_eq!((moved.min, moved.max), ([0.0, -1.0, 0.0], [1.0, 0.0, 1.0]));
        assert_eq!(ws.get(a).unwrap().transform(), t, "asking about another placement moves nothing");
        let aligned = ws.aligned_transform(a).unwrap();
        let (s, _, _) = aligned.to_scale_rotation_translation();
        assert!((s - DVec3::splat(2.0)).abs().max_element() < 1e-9, "alignment keeps the scale");
        ws.set_transform(a, &aligned.to_cols_array()).unwrap();
    }

    #[test]
    fn restore_next_id_rebuilds_with_the_same_ids() {
        let mut ws = Workspace::new();
        ws.restore_next_id(7).unwrap();
        assert_eq!(ws.load_obj("a.obj", TRI, &mut none()).unwrap(), 7);
        assert!(ws.restore_next_id(7).is_err());
        ws.restore_next_id(12).unwrap();
        assert_eq!(ws.load_obj("b.obj", TRI, &mut none()).unwrap(), 12);
    }

    #[test]
    fn derived_entries_name_their_source_and_stand_where_it_stands() {
        let mut ws = Workspace::new();
        let a = ws.load_obj("a.obj", TRI, &mut none()).unwrap();
        let t = DMat4::from_translation(glam::DVec3::Y);
        ws.set_transform(a, &t.to_cols_array()).unwrap();
        let mesh = ws.get(a).unwrap().mesh().clone();
        let d = ws.add_derived(a, "a.obj · 50%", Origin::SimplifiedFrom { source: a }, mesh, vec![]).unwrap();
        let e = ws.get(d).unwrap();
        assert_eq!(e.origin, Origin::SimplifiedFrom { source: a });
        assert_eq!(e.transform(), t);
        assert!(!e.shares_mesh_with(ws.get(a).unwrap()));
        assert_eq!(ws.info(d).unwrap().name, "a.obj · 50%");
    }
}
