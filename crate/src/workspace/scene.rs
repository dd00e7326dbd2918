//! The scene the core owns: each entry's name, lineage, placement, visibility, colour, up axis
//! and whether it is deleted. The page mirrors it from the [`ModelInfo`] every call returns; the
//! worker's crash recovery replays it from [`super::recipe`].
//!
//! - **Names** are unique among the entries that can be shown again (live and deleted ones):
//!   a taken name gets the next free number, "spot.obj (2)". A level is named from lineage (the
//!   nearest entry that is not a level, its method and its share of the original), and its
//!   download name too ([`ModelInfo::file_name`]); no name is ever parsed back into data.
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

    /// `wanted`, or "wanted (2)", "wanted (3)"…: the first no other live or deleted entry holds.
    pub(super) fn unique_name(&self, wanted: &str, except: Option<MeshId>) -> String {
        let taken = |n: &str| {
            self.entries.iter().any(|(id, e)| Some(*id) != except && e.state != EntryState::Retained && e.name == n)
        };
        if !taken(wanted) {
            return wanted.to_string();
        }
        let base = strip_number(wanted);
        (2..).map(|k| format!("{base} ({k})")).find(|n| !taken(n)).expect("a free number")
    }

    /// The loaded entry a chain of copies and levels started from (kept while anything descends
    /// from it, so this is always the true root).
    pub fn original_of(&self, id: MeshId) -> Result<MeshId> {
        let mut current = id;
        // Sources have smaller ids, so this ends; the bound guards against a broken entry.
        for _ in 0..=self.entries.len() {
            match self.any(current)?.origin.source() {
                None => return Ok(current),
                Some(s) => current = s,
            }
        }
        Err(Error::Internal(format!("entry {id} has a lineage cycle")))
    }

    /// Method and classic passes of a level (or of a copy of one), from lineage.
    pub fn level_info(&self, id: MeshId) -> Result<Option<LevelInfo>> {
        let Some((method, _)) = self.level_step(id)? else { return Ok(None) };
        let mut passes = 0;
        let mut current = Some(id);
        while let Some(c) = current {
            if let Some((SimplifyMethod::Classic, p)) = self.any(c)?.level {
                passes += p;
            }
            current = self.any(c)?.origin.source();
        }
        let triangles = self.any(id)?.stats().triangles;
        let original_triangles = self.any(self.original_of(id)?)?.stats().triangles;
        let percent_of_original =
            if original_triangles > 0 { 100.0 * triangles as f64 / original_triangles as f64 } else { 0.0 };
        Ok(Some(LevelInfo { method, passes, triangles, original_triangles, percent_of_original }))
    }

    /// The simplification step that made this entry's mesh: its own, or (a copy) its source's.
    fn level_step(&self, id: MeshId) -> Result<Option<super::LevelStep>> {
        let mut current = id;
        loop {
            let e = self.any(current)?;
            match (&e.origin, e.level) {
                (_, Some(step)) => return Ok(Some(step)),
                (Origin::CopyOf { source }, None) => current = *source,
                _ => return Ok(None),
            }
        }
    }

    /// The name a level of `source` gets: "spot.obj · qem 10%", from the nearest entry of the
    /// chain that is not a level (a loaded model or a copy of one).
    pub(super) fn level_name(&self, source: MeshId, method: SimplifyMethod, triangles: usize) -> Result<String> {
        let mut base = source;
        while self.level_step(base)?.is_some() {
            base = self.any(base)?.origin.source().ok_or_else(|| Error::Internal("a level without a source".into()))?;
        }
        let original = self.any(self.original_of(source)?)?.stats().triangles;
        let pct = if original > 0 { 100.0 * triangles as f64 / original as f64 } else { 0.0 };
        let pct = if pct >= 10.0 || pct == 0.0 { format!("{pct:.0}%") } else { format!("{pct:.2}%") };
        let method = match method {
            SimplifyMethod::Qem => "qem",
            SimplifyMethod::Classic => "classic",
        };
        Ok(format!("{} · {method} {pct}", self.any(base)?.name))
    }

    /// "cow.obj" for a loaded model and its copies; "cow-qem-10pct.obj" for a qem level,
    /// "cow-classic-5.obj" for five classic passes (from the root's file name).
    fn file_name(&self, id: MeshId) -> Result<String> {
        let Origin::Loaded { file } = &self.any(self.original_of(id)?)?.origin else {
            return Err(Error::Internal("a lineage root that was not loaded".into()));
        };
        let stem = file.rsplit_once('.').map_or(file.as_str(), |(s, _)| s);
        let stem: String =
            stem.chars().map(|c| if c.is_alphanumeric() || "-_.".contains(c) { c } else { '_' }).collect();
        let stem = if stem.is_empty() { "model".to_string() } else { stem };
        Ok(match self.level_info(id)? {
            None => format!("{stem}.obj"),
            Some(l) if l.method == SimplifyMethod::Classic && l.passes > 0 => {
                format!("{stem}-classic-{}.obj", l.passes)
            }
            Some(l) => {
                let p = l.percent_of_original;
                let p = if p >= 10.0 || p == 0.0 { format!("{p:.0}") } else { format!("{p:.2}") };
                let p = if p.contains('.') { p.trim_end_matches('0').trim_end_matches('.').to_string() } else { p };
                let method = if l.method == SimplifyMethod::Qem { "qem" } else { "classic" };
                format!("{stem}-{method}-{p}pct.obj")
            }
        })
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

/// "spot.obj (3)" → "spot.obj": the base a new number goes on.
fn strip_number(name: &str) -> &str {
    if let Some(open) = name.strip_suffix(')').and_then(|n| n.rfind(" (").map(|i| (i, n))) {
        let (i, n) = open;
        if n[i + 2..].chars().all(|c| c.is_ascii_digit()) && i + 2 < n.len() {
            return &n[..i];
        }
    }
    name
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Progress;
    use crate::simplify::Target;

    const TETRA: &[u8] = b"v 0 0 0\nv 2 0 0\nv 0 1 0\nv 0 0 4\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";

    /// Loads of a closed 528-triangle ball.
    fn ws_with(names: &[&str]) -> (Workspace, Vec<MeshId>) {
        let mut ws = Workspace::new();
        let ball = crate::testing::uv_sphere_obj(24, 12);
        let ids = names.iter().map(|n| ws.load_obj(n, ball.as_bytes(), &mut Progress::none()).unwrap()).collect();
        (ws, ids)
    }

    fn name(ws: &Workspace, id: MeshId) -> String {
        ws.info(id).unwrap().name
    }

    fn qem(ratio: f64) -> SimplifyOptions {
        SimplifyOptions { target: Target::ratio(ratio), ..SimplifyOptions::default() }
    }

    #[test]
    fn names_are_numbered_among_live_and_deleted_entries() {
        let (mut ws, ids) = ws_with(&["spot.obj", "spot.obj", "spot.obj"]);
        assert_eq!(ids.iter().map(|&i| name(&ws, i)).collect::<Vec<_>>(), ["spot.obj", "spot.obj (2)", "spot.obj (3)"]);
        // A deleted entry keeps its name taken (it can come back); a purged one frees it.
        ws.delete(ids[1]).unwrap();
        let d = ws.copy(ids[0], &CopyOptions::default()).unwrap();
        assert_eq!(name(&ws, d), "spot.obj (4)");
        ws.purge(ids[1]);
        let e = ws.copy(ids[0], &CopyOptions::default()).unwrap();
        assert_eq!(name(&ws, e), "spot.obj (2)");
        // A rename to a taken name is numbered; to its own name, unchanged; to nothing, refused.
        let r = ws.update(ids[2], &ScenePatch { name: Some("  spot.obj ".into()), ..ScenePatch::default() }).unwrap();
        assert_eq!(r.name, "spot.obj (3)", "its own number is free to it");
        let same = ws.update(ids[0], &ScenePatch { name: Some("spot.obj".into()), ..ScenePatch::default() }).unwrap();
        assert_eq!(same.name, "spot.obj");
        let blank = ScenePatch { name: Some(" ".into()), ..ScenePatch::default() };
        assert!(matches!(ws.update(ids[0], &blank), Err(Error::InvalidArgument(_))));
        assert_eq!(strip_number("a (2) (12)"), "a (2)");
        assert_eq!(strip_number("a ()"), "a ()");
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
    fn lineage_survives_the_original() {
        let (mut ws, ids) = ws_with(&["cow.obj"]);
        let a = ids[0];
        let (l1, _) = ws.simplify(a, &qem(0.5), &mut Progress::none()).unwrap();
        let c = ws.copy(l1, &CopyOptions::default()).unwrap();
        let (l2, r2) = ws.simplify(c, &qem(0.5), &mut Progress::none()).unwrap();
        for id in [l1, c, l2] {
            assert_eq!(ws.info(id).unwrap().original, a);
        }
        let before = ws.info(l2).unwrap().level.unwrap();
        assert_eq!(before.original_triangles, 528);
        assert_eq!(before.triangles, r2.triangles_out);
        // The smell: after the original went, "% of original" had no original. It is retained.
        ws.delete(a).unwrap();
        ws.purge(a);
        assert_eq!(ws.original_of(l2).unwrap(), a, "the root is kept while its levels live");
        assert_eq!(ws.info(l2).unwrap().level.unwrap(), before);
        assert!(ws.scene().models.iter().all(|m| m.id != a));
        assert_eq!(ws.restore(a).map(|_| ()), Err(Error::UnknownMesh(a)), "retained is not restorable");
        // Once nothing descends from it, it goes for good.
        for id in [l1, c, l2] {
            ws.purge(id);
        }
        assert!(ws.entries.is_empty());
    }

    #[test]
    fn levels_are_named_and_downloaded_from_lineage() {
        let (mut ws, ids) = ws_with(&["rocker arm.obj"]);
        let a = ids[0];
        let o = SimplifyOptions { method: SimplifyMethod::Classic, passes: Some(1), ..SimplifyOptions::default() };
        let (l1, _) = ws.simplify(a, &o, &mut Progress::none()).unwrap();
        let i1 = ws.info(l1).unwrap();
        let l = i1.level.unwrap();
        assert_eq!((l.method, l.passes), (SimplifyMethod::Classic, 1));
        assert!(i1.name.starts_with("rocker arm.obj · classic "), "{}", i1.name);
        assert_eq!(i1.file_name, "rocker_arm-classic-1.obj");
        // A pass from the level: two passes from the original. A rename changes no file name.
        ws.update(a, &ScenePatch { name: Some("Bob".into()), ..ScenePatch::default() }).unwrap();
        let (l2, _) = ws.simplify(l1, &o, &mut Progress::none()).unwrap();
        let i2 = ws.info(l2).unwrap();
        assert_eq!(i2.level.unwrap().passes, 2);
        assert_eq!(i2.file_name, "rocker_arm-classic-2.obj");
        assert!(i2.name.starts_with("Bob · classic "), "named from the nearest non-level: {}", i2.name);
        // qem: the share of the original, in the name and the file name.
        let (q, _) = ws.simplify(a, &qem(0.5), &mut Progress::none()).unwrap();
        let iq = ws.info(q).unwrap();
        assert_eq!(iq.level.unwrap().passes, 0);
        assert_eq!(iq.level.unwrap().percent_of_original, 50.0);
        assert_eq!((iq.name.as_str(), iq.file_name.as_str()), ("Bob · qem 50%", "rocker_arm-qem-50pct.obj"));
        // A copy of a level is that level too.
        let c = ws.copy(q, &CopyOptions::default()).unwrap();
        assert_eq!(ws.info(c).unwrap().level, iq.level);
        assert_eq!(ws.info(c).unwrap().file_name, iq.file_name);
        assert_eq!(ws.info(a).unwrap().file_name, "rocker_arm.obj");
        assert_eq!(ws.info(a).unwrap().level, None);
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
