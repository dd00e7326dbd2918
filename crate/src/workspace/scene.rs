//! The scene the core owns: each entry's name, lineage, placement, visibility, colour, up axis
//! and whether it is deleted. The page mirrors it from the [`ModelInfo`] every call returns; the
//! worker's crash recovery replays it from [`super::recipe`].
//!
//! - **Names** are unique among the entries that can be shown again (live and deleted ones):
//!   a taken name gets the next free number, "spot.obj (2)". A level is named from lineage (the
//!   nearest entry that is not a level, its method and its share of the original), and its
//!   download name too ([`ModelInfo::file_name`]); no name is ever parsed back into data. Both,
//!   and the lineage they come from, are in `lineage.rs`.
//! - **Placement** is position, rotation (radians, R = Rz·Ry·Rx, three.js Euler order 'ZYX') and
//!   a uniform positive scale; the matrix is derived from it, never stored apart. An *arranged*
//!   load (the page's) stands right of every live model, scaled so its longest side is one scene
//!   unit, on the ground (y = 0), centred in depth; a load without placement keeps its file
//!   coordinates (the CLI's). A copy stands beside its source, a level where its source stands.
//! - **Tombstones**: `delete` hides an entry from the scene but keeps it (and its mesh), so
//!   `restore` brings it back under its id; `purge` frees it, or, when a live entry's lineage
//!   still needs it, keeps it as `retained` (in no list, never restorable) until nothing does.

use super::{Entry, MeshId, Workspace};
use crate::error::{Error, Result};
use crate::schema::DEFAULTS;
use crate::simplify::{SimplifyMethod, SimplifyOptions};
use crate::stats::{BoxStats, MeshStats};
use glam::{DMat4, DQuat, DVec3, EulerRot};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// Where a model stands: scaled about its origin, rotated x then y then z about the fixed axes,
/// then moved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(from_wasm_abi, into_wasm_abi, missing_as_null)]
pub struct Placement {
    pub position: [f64; 3],
    /// Radians about x, y, z (R = Rz·Ry·Rx).
    pub rotation: [f64; 3],
    /// Uniform, positive.
    pub scale: f64,
}

impl Placement {
    /// File coordinates.
    pub const IDENTITY: Placement = Placement { position: [0.0; 3], rotation: [0.0; 3], scale: 1.0 };

    /// Column-major 4×4 (three.js `Matrix4.elements` order): T · Rz · Ry · Rx · S.
    pub fn matrix(&self) -> DMat4 {
        let [x, y, z] = self.rotation;
        let r = DQuat::from_euler(EulerRot::ZYX, z, y, x);
        DMat4::from_scale_rotation_translation(DVec3::splat(self.scale), r, DVec3::from_array(self.position))
    }

    /// The placement of a rigid-with-uniform-scale matrix (see [`rigid_with_scale`]).
    pub fn from_matrix(m: &DMat4) -> Placement {
        let (s, q, t) = m.to_scale_rotation_translation();
        let (z, y, x) = q.to_euler(EulerRot::ZYX);
        Placement { position: t.to_array(), rotation: [x, y, z], scale: s.x }
    }

    /// Finite numbers and a positive scale, or an `invalid-argument` error saying which.
    pub fn check(&self) -> Result<()> {
        let finite = self.position.iter().chain(&self.rotation).all(|v| v.is_finite());
        if !finite {
            return Err(Error::InvalidArgument("placement has a non-finite number".into()));
        }
        if !(self.scale > 0.0 && self.scale.is_finite()) {
            return Err(Error::InvalidArgument(format!("placement scale {} is not a positive number", self.scale)));
        }
        Ok(())
    }

    fn moved_by(mut self, d: DVec3) -> Placement {
        self.position = (DVec3::from_array(self.position) + d).to_array();
        self
    }
}

/// Which file axis points up in the scene (the page turns Z-up files a quarter turn about x).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "lowercase")]
#[tsify(missing_as_null)]
pub enum Up {
    #[default]
    Y,
    Z,
}

/// Where an entry came from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(tag = "kind", rename_all = "camelCase", rename_all_fields = "camelCase")]
#[tsify(missing_as_null)]
pub enum Origin {
    /// `file`: the file name as opened.
    Loaded {
        file: String,
    },
    CopyOf {
        source: MeshId,
    },
    SimplifiedFrom {
        source: MeshId,
        options: SimplifyOptions,
    },
}

impl Origin {
    pub fn source(&self) -> Option<MeshId> {
        match self {
            Origin::Loaded { .. } => None,
            Origin::CopyOf { source } | Origin::SimplifiedFrom { source, .. } => Some(*source),
        }
    }
}

/// Whether an entry is in the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub enum EntryState {
    Live,
    /// A tombstone: out of the scene, restorable.
    Deleted,
    /// Purged, kept only because a live or deleted entry's lineage needs it.
    Retained,
}

/// What a simplified entry (or a copy of one) is, computed from lineage.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct LevelInfo {
    pub method: SimplifyMethod,
    /// Classic passes from the original along the chain of levels (qem levels add none).
    pub passes: u32,
    pub triangles: usize,
    /// Of the lineage root, even after the root was deleted or purged.
    pub original_triangles: usize,
    /// 0…100.
    pub percent_of_original: f64,
}

/// What the page and the CLI are told about an entry (bulk arrays go separately).
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct ModelInfo {
    pub id: MeshId,
    pub name: String,
    pub origin: Origin,
    /// The lineage root: the loaded entry the chain of copies and levels started from.
    pub original: MeshId,
    pub level: Option<LevelInfo>,
    pub placement: Placement,
    /// 16 numbers, column-major, derived from `placement`.
    pub matrix: Vec<f64>,
    pub visible: bool,
    /// 0xRRGGBB, chosen by the page.
    pub color: Option<u32>,
    pub up: Up,
    pub deleted: bool,
    pub stats: MeshStats,
    pub warnings: Vec<String>,
    /// A download name from lineage: "cow.obj", "cow-qem-10pct.obj", "rocker-arm-classic-5.obj".
    pub file_name: String,
}

/// The live entries, in id order.
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct SceneInfo {
    pub models: Vec<ModelInfo>,
}

/// How a load is placed and shown.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(from_wasm_abi, missing_as_null)]
pub struct LoadOptions {
    /// Where it stands; without it, see `arrange`.
    pub placement: Option<Placement>,
    /// Without a placement: right of the live models, one scene unit long, on the ground
    /// (`true`, the page), or the file's own coordinates (`false`, the CLI).
    pub arrange: bool,
    pub color: Option<u32>,
    pub up: Option<Up>,
}

/// How a copy is placed and shown.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(from_wasm_abi, missing_as_null)]
pub struct CopyOptions {
    /// Default: beside its source (right of it, with `DEFAULTS.placement.copy_gap`).
    pub placement: Option<Placement>,
    /// Default: its source's colour.
    pub color: Option<u32>,
}

/// One change of an entry's attributes: every field given is set, the others stay.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase", default)]
#[tsify(from_wasm_abi, missing_as_null)]
pub struct ScenePatch {
    /// Trimmed; a name another entry holds gets a number.
    pub name: Option<String>,
    pub placement: Option<Placement>,
    pub visible: Option<bool>,
    /// `null` clears the colour.
    #[serde(deserialize_with = "present")]
    #[tsify(type = "number | null")]
    pub color: Option<Option<u32>>,
    pub up: Option<Up>,
}

/// A field that is present (even as `null`) is `Some`, so `null` and "absent" differ.
fn present<'de, D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Option<Option<u32>>, D::Error> {
    Option::<u32>::deserialize(d).map(Some)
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
    /// An entry that is live or deleted (what `info`, `update`, `restore` and `purge` accept).
    pub(super) fn shown(&self, id: MeshId) -> Result<&Entry> {
        self.any(id).ok().filter(|e| e.state != EntryState::Retained).ok_or(Error::UnknownMesh(id))
    }

    fn shown_mut(&mut self, id: MeshId) -> Result<&mut Entry> {
        match self.entries.get_mut(&id) {
            Some(e) if e.state != EntryState::Retained => Ok(e),
            _ => Err(Error::UnknownMesh(id)),
        }
    }

    pub fn info(&self, id: MeshId) -> Result<ModelInfo> {
        let e = self.shown(id)?;
        Ok(ModelInfo {
            id,
            name: e.name.clone(),
            origin: e.origin.clone(),
            original: self.original_of(id)?,
            level: self.level_info(id)?,
            placement: e.placement,
            matrix: e.transform.to_cols_array().to_vec(),
            visible: e.visible,
            color: e.color,
            up: e.up,
            deleted: e.state == EntryState::Deleted,
            stats: e.stats().clone(),
            warnings: e.warnings().to_vec(),
            file_name: self.file_name(id)?,
        })
    }

    /// The live entries in id order.
    pub fn scene(&self) -> SceneInfo {
        let models = self.ids().filter_map(|id| self.info(id).ok()).collect();
        SceneInfo { models }
    }

    /// Sets what `patch` gives (all or nothing: a bad field changes nothing).
    pub fn update(&mut self, id: MeshId, patch: &ScenePatch) -> Result<ModelInfo> {
        self.shown(id)?;
        if let Some(p) = &patch.placement {
            p.check()?;
        }
        let name = match &patch.name {
            Some(n) => {
                let n = n.trim();
                if n.is_empty() {
                    return Err(Error::InvalidArgument("a model needs a name".into()));
                }
                Some(self.unique_name(n, Some(id)))
            }
            None => None,
        };
        let e = self.shown_mut(id)?;
        if let Some(n) = name {
            e.name = n;
        }
        if let Some(p) = patch.placement {
            e.set_placement(p);
        }
        if let Some(v) = patch.visible {
            e.visible = v;
        }
        if let Some(c) = patch.color {
            e.color = c;
        }
        if let Some(u) = patch.up {
            e.up = u;
        }
        self.info(id)
    }

    /// Takes a live entry out of the scene, keeping it for `restore` (a deleted one stays so).
    pub fn delete(&mut self, id: MeshId) -> Result<ModelInfo> {
        self.shown_mut(id)?.state = EntryState::Deleted;
        self.info(id)
    }

    /// Brings a deleted entry back under its id (a live one stays so).
    pub fn restore(&mut self, id: MeshId) -> Result<ModelInfo> {
        self.shown_mut(id)?.state = EntryState::Live;
        self.info(id)
    }

    /// Frees a live or deleted entry; `false` when there was none (purged twice, never made).
    /// What a remaining entry's lineage needs is kept as `retained` until nothing needs it.
    pub fn purge(&mut self, id: MeshId) -> bool {
        if self.shown(id).is_err() {
            return false;
        }
        self.entries.get_mut(&id).expect("checked").state = EntryState::Retained;
        self.collect_retained();
        true
    }

    /// Drops the retained entries no live or deleted entry descends from.
    fn collect_retained(&mut self) {
        let mut needed = std::collections::BTreeSet::new();
        for (&id, e) in &self.entries {
            if e.state == EntryState::Retained {
                continue;
            }
            let mut source = e.origin.source();
            while let Some(s) = source.filter(|s| needed.insert(*s) && s != &id) {
                source = self.entries.get(&s).and_then(|e| e.origin.source());
            }
        }
        self.entries.retain(|id, e| e.state != EntryState::Retained || needed.contains(id));
    }

    /// An arranged load's placement: right of every live entry (their placed boxes), scaled to
    /// `DEFAULTS.placement.model_size`, on the ground, centred in depth.
    pub(super) fn arranged(&self, stats: &MeshStats) -> Placement {
        let d = DEFAULTS.placement;
        let right = self
            .entries
            .values()
            .filter(|e| e.state == EntryState::Live)
            .filter_map(|e| e.stats().aabb.transformed(&e.transform))
            .map(|(_, hi)| hi.x)
            .fold(f64::NEG_INFINITY, f64::max);
        let [min, max] = [DVec3::from_array(stats.bbox.min), DVec3::from_array(stats.bbox.max)];
        let longest = (max - min).max_element();
        let scale = if longest > 0.0 { d.model_size / longest } else { 1.0 };
        let left = if right == f64::NEG_INFINITY { 0.0 } else { right + d.load_gap };
        let centre_z = (min.z + max.z) / 2.0;
        Placement { position: [left - min.x * scale, -min.y * scale, -centre_z * scale], rotation: [0.0; 3], scale }
    }

    /// A copy's placement: its source's, moved right by the source's placed width and a gap.
    pub(super) fn beside(&self, source: MeshId) -> Result<Placement> {
        let e = self.get(source)?;
        let b = self.placed_box(source)?;
        Ok(e.placement.moved_by(DVec3::X * (b.max[0] - b.min[0] + DEFAULTS.placement.copy_gap)))
    }

    /// The box around the model as placed (its transform applied to every vertex, so it is tight
    /// whatever the rotation), or as it would be under `placement` (nothing moves).
    pub fn placed_box(&self, id: MeshId) -> Result<BoxStats> {
        self.placed_box_as(id, self.get(id)?.transform)
    }

    pub fn placed_box_at(&self, id: MeshId, placement: &Placement) -> Result<BoxStats> {
        placement.check()?;
        self.placed_box_as(id, placement.matrix())
    }

    pub(super) fn placed_box_as(&self, id: MeshId, m: DMat4) -> Result<BoxStats> {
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
        Ok(BoxStats { min: lo.to_array(), max: hi.to_array() })
    }

    /// The placement that puts the model on its principal axes (centroid where it stands now,
    /// largest spread along x), keeping its scale: what "align to local axes" sets.
    pub fn aligned_placement(&self, id: MeshId) -> Result<Placement> {
        let e = self.get(id)?;
        let frame = crate::align::principal_frame(e.mesh())
            .ok_or_else(|| Error::InvalidArgument("the model has no area to align".into()))?;
        let placed_centroid = e.transform.transform_point3(frame.centroid);
        let m = DMat4::from_translation(placed_centroid)
            * DMat4::from_scale(DVec3::splat(e.placement.scale))
            * frame.to_local();
        Ok(Placement::from_matrix(&m))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Progress;
    use crate::simplify::Target;

    const TETRA: &[u8] = b"v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 4\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

    use crate::testing::balls as ws_with;

    fn qem(ratio: f64) -> SimplifyOptions {
        SimplifyOptions { target: Target::ratio(ratio), ..SimplifyOptions::default() }
    }

    #[test]
    fn one_update_sets_every_attribute_it_names_and_only_those() {
        let (mut ws, ids) = ws_with(&["a.obj"]);
        let p = Placement { position: [1.0, 2.0, 3.0], rotation: [0.1, 0.2, 0.3], scale: 2.0 };
        let patch = ScenePatch {
            placement: Some(p),
            visible: Some(false),
            color: Some(Some(0xff8800)),
            up: Some(Up::Z),
            ..ScenePatch::default()
        };
        let i = ws.update(ids[0], &patch).unwrap();
        assert_eq!(
            (i.placement, i.visible, i.color, i.up, i.name.as_str()),
            (p, false, Some(0xff8800), Up::Z, "a.obj")
        );
        assert_eq!(i.matrix, p.matrix().to_cols_array().to_vec());
        let i = ws.update(ids[0], &ScenePatch { color: Some(None), ..ScenePatch::default() }).unwrap();
        assert_eq!((i.color, i.visible, i.placement), (None, false, p));
        // `null` and "absent" differ on the way in.
        let absent: ScenePatch = serde_json::from_str("{}").unwrap();
        let null: ScenePatch = serde_json::from_str(r#"{"color":null}"#).unwrap();
        assert_eq!((absent.color, null.color), (None, Some(None)));
    }

    #[test]
    fn delete_restore_and_purge() {
        let (mut ws, ids) = ws_with(&["a.obj", "b.obj"]);
        let (a, b) = (ids[0], ids[1]);
        let gone = ws.delete(a).unwrap();
        assert!(gone.deleted);
        assert_eq!(ws.scene().models.iter().map(|m| m.id).collect::<Vec<_>>(), [b]);
        assert_eq!(ws.get(a).map(|_| ()), Err(Error::UnknownMesh(a)), "operations see only live models");
        assert!(ws.collide(a, b, Default::default(), &mut Progress::none()).is_err());
        let back = ws.restore(a).unwrap();
        assert!(!back.deleted);
        assert_eq!(ws.scene().models.len(), 2);
        // Deleting twice and restoring a live one are no-ops, not errors.
        ws.delete(a).unwrap();
        ws.delete(a).unwrap();
        assert!(ws.purge(a));
        assert_eq!(ws.restore(a).map(|_| ()), Err(Error::UnknownMesh(a)));
        assert!(!ws.purge(a));
        assert_eq!(ws.info(a).map(|_| ()), Err(Error::UnknownMesh(a)));
    }

    #[test]
    fn arranged_loads_stand_in_a_row_on_the_ground_and_copies_beside_their_source() {
        let mut ws = Workspace::new();
        let arrange = LoadOptions { arrange: true, color: Some(0x123456), ..LoadOptions::default() };
        let a = ws.load("a.obj", TETRA, &arrange, &mut Progress::none()).unwrap();
        let b = ws.load("b.obj", TETRA, &arrange, &mut Progress::none()).unwrap();
        let (ba, bb) = (ws.placed_box(a).unwrap(), ws.placed_box(b).unwrap());
        // Longest side (4, along z) is one unit; on the ground; centred in depth; b right of a.
        assert!((ba.max[2] - ba.min[2] - 1.0).abs() < 1e-12 && ba.min[1].abs() < 1e-12, "{ba:?}");
        assert!((ba.min[2] + ba.max[2]).abs() < 1e-12 && ba.min[0].abs() < 1e-12);
        assert!((bb.min[0] - ba.max[0] - DEFAULTS.placement.load_gap).abs() < 1e-12, "{ba:?} {bb:?}");
        assert_eq!(ws.info(a).unwrap().color, Some(0x123456));
        let c = ws.copy(a, &CopyOptions { color: Some(7), ..CopyOptions::default() }).unwrap();
        let bc = ws.placed_box(c).unwrap();
        assert!((bc.min[0] - ba.max[0] - DEFAULTS.placement.copy_gap).abs() < 1e-12);
        assert_eq!(ws.info(c).unwrap().color, Some(7));
        // Without `arrange`, a load keeps its file coordinates.
        let d = ws.load_obj("d.obj", TETRA, &mut Progress::none()).unwrap();
        assert_eq!(ws.info(d).unwrap().placement, Placement::IDENTITY);
    }

    #[test]
    fn a_level_stands_where_its_source_stands_in_its_colour() {
        let (mut ws, ids) = ws_with(&["a.obj"]);
        let p = Placement { position: [3.0, 0.0, 0.0], ..Placement::IDENTITY };
        let patch = ScenePatch { placement: Some(p), color: Some(Some(9)), up: Some(Up::Z), ..ScenePatch::default() };
        ws.update(ids[0], &patch).unwrap();
        let (l, _) = ws.simplify(ids[0], &qem(0.5), &mut Progress::none()).unwrap();
        let i = ws.info(l).unwrap();
        assert_eq!((i.placement, i.color, i.up, i.visible), (p, Some(9), Up::Z, true));
        assert_eq!(ws.get(l).unwrap().transform(), p.matrix());
    }
}
