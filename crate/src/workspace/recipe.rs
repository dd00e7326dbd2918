//! Crash recovery: the scene as a small recipe, and a replay that rebuilds it under the same
//! ids. After every call that changes the scene the worker keeps [`Workspace::scene_recipe`]
//! (a few numbers and names per entry) and, in JS, only the bytes of the loaded files and the
//! material libraries; after a trap it makes a fresh instance and calls [`Workspace::replay`].
//!
//! A recipe lists every entry the scene needs, in id order (a source before what is made from
//! it): loads by file, copies, levels with their options, each with its attributes and state
//! (live, deleted, or retained for lineage), and the next id. A level is simplified again on
//! replay (the engines are deterministic), without measuring its error: the replayed entry
//! needs only its mesh.

use super::scene::EntryState;
use super::{Entry, LevelStep, MeshId, Origin, Placement, Shared, Up, Workspace};
use crate::error::{Error, Result};
use crate::progress::Progress;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::rc::Rc;
use tsify_next::Tsify;

/// Everything needed to rebuild the scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(from_wasm_abi, into_wasm_abi, missing_as_null)]
pub struct SceneRecipe {
    pub next_id: MeshId,
    /// Material library names in registration order (a name may come twice: the later bytes win).
    pub libraries: Vec<String>,
    pub entries: Vec<RecipeEntry>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct RecipeEntry {
    pub id: MeshId,
    pub origin: Origin,
    /// A load: how many of `libraries` were registered before it.
    pub libraries: usize,
    pub name: String,
    pub placement: Placement,
    pub visible: bool,
    pub color: Option<u32>,
    pub up: Up,
    pub state: EntryState,
}

/// The ids a replay could not rebuild (and every entry made from them).
#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct ReplayReport {
    pub lost: Vec<MeshId>,
}

/// What a replay reads: each loaded entry's file bytes by id, and the material libraries in
/// the recipe's order.
#[derive(Debug, Default)]
pub struct ReplaySources {
    pub files: HashMap<MeshId, Vec<u8>>,
    pub libraries: Vec<(String, Vec<u8>)>,
}

impl Workspace {
    pub fn scene_recipe(&self) -> SceneRecipe {
        let entries = self
            .entries
            .iter()
            .map(|(&id, e)| RecipeEntry {
                id,
                origin: e.origin.clone(),
                libraries: e.libraries,
                name: e.name.clone(),
                placement: e.placement,
                visible: e.visible,
                color: e.color,
                up: e.up,
                state: e.state,
            })
            .collect();
        SceneRecipe { next_id: self.next_id, libraries: self.library_names.clone(), entries }
    }

    /// Rebuilds `recipe` in this (empty) workspace: every entry under its id, with its
    /// attributes and state. An entry that cannot be rebuilt (its bytes missing, its source
    /// lost) is left out with everything made from it; the live and deleted ones among them are
    /// reported lost.
    pub fn replay(&mut self, recipe: &SceneRecipe, sources: &ReplaySources) -> Result<ReplayReport> {
        if !self.entries.is_empty() || !self.library_names.is_empty() {
            return Err(Error::InvalidArgument("a replay needs an empty workspace".into()));
        }
        let library = |k: usize| -> Result<&(String, Vec<u8>)> {
            match sources.libraries.get(k) {
                Some(l) if recipe.libraries.get(k) == Some(&l.0) => Ok(l),
                _ => Err(Error::InvalidArgument(format!("replay: material library {k} is missing or misnamed"))),
            }
        };
        let mut lost = Vec::new();
        for r in &recipe.entries {
            if let Origin::Loaded { .. } = r.origin {
                while self.library_names.len() < r.libraries {
                    let (name, bytes) = library(self.library_names.len())?;
                    self.add_material_library(name, bytes.clone());
                }
            }
            match self.remake(r, sources) {
                Ok((shared, level)) => {
                    let mut e = Entry::new(r.name.clone(), r.origin.clone(), shared, r.placement);
                    e.visible = r.visible;
                    e.color = r.color;
                    e.up = r.up;
                    e.state = r.state;
                    e.libraries = r.libraries;
                    e.level = level;
                    self.entries.insert(r.id, e);
                }
                Err(_) if r.state != EntryState::Retained => lost.push(r.id),
                Err(_) => {}
            }
        }
        while self.library_names.len() < recipe.libraries.len() {
            let (name, bytes) = library(self.library_names.len())?;
            self.add_material_library(name, bytes.clone());
        }
        self.next_id = recipe.next_id.max(self.entries.keys().next_back().map_or(1, |&id| id + 1));
        Ok(ReplayReport { lost })
    }

    /// The mesh of one recipe entry, from its bytes or its (already rebuilt) source.
    fn remake(&self, r: &RecipeEntry, sources: &ReplaySources) -> Result<(Rc<Shared>, Option<LevelStep>)> {
        let source = |id: MeshId| self.any(id);
        Ok(match &r.origin {
            Origin::Loaded { file } => {
                let bytes = sources.files.get(&r.id).ok_or(Error::UnknownMesh(r.id))?;
                (Rc::new(super::load_shared(file, bytes, &self.libraries, &mut Progress::none())?), None)
            }
            Origin::CopyOf { source: s } => (source(*s)?.shared.clone(), None),
            Origin::SimplifiedFrom { source: s, options } => {
                let (simplified, _, _) =
                    super::simplify::simplify_mesh(source(*s)?.mesh(), options, false, &mut Progress::none())?;
                let level = Some((simplified.method, simplified.stages.len() as u32));
                (Rc::new(Shared::new(simplified.mesh, Vec::new())), level)
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::simplify::{SimplifyMethod, SimplifyOptions, Target};
    use crate::workspace::{CopyOptions, LoadOptions, ScenePatch};

    const MTL: &[u8] = b"newmtl g\nKd 0 1 0\n";

    /// A scene with every kind of entry and state, and the bytes it was made from.
    fn scene() -> (Workspace, ReplaySources) {
        let mut ws = Workspace::new();
        let mut sources = ReplaySources::default();
        let ball = crate::testing::uv_sphere_obj(24, 12).replace("v 0 1 0\n", "mtllib m.mtl\nusemtl g\nv 0 1 0\n");
        ws.add_material_library("m.mtl", MTL.to_vec());
        sources.libraries.push(("m.mtl".into(), MTL.to_vec()));
        let arranged = LoadOptions { arrange: true, color: Some(0xabcdef), ..LoadOptions::default() };
        let a = ws.load("ball.obj", ball.as_bytes(), &arranged, &mut Progress::none()).unwrap();
        sources.files.insert(a, ball.clone().into_bytes());
        let b = ws.load("ball.obj", ball.as_bytes(), &arranged, &mut Progress::none()).unwrap();
        sources.files.insert(b, ball.into_bytes());
        let c = ws.copy(a, &CopyOptions::default()).unwrap();
        let classic =
            SimplifyOptions { method: SimplifyMethod::Classic, passes: Some(2), ..SimplifyOptions::default() };
        let (l1, _) = ws.simplify(c, &classic, &mut Progress::none()).unwrap();
        let qem = SimplifyOptions { target: Target::ratio(0.3), ..SimplifyOptions::default() };
        let (l2, _) = ws.simplify(l1, &qem, &mut Progress::none()).unwrap();
        let patch = ScenePatch { name: Some("renamed".into()), visible: Some(false), ..ScenePatch::default() };
        ws.update(l2, &patch).unwrap();
        ws.delete(b).unwrap();
        // c is purged but l1 and l2 descend from it: retained.
        ws.purge(c);
        let gone = ws.copy(a, &CopyOptions::default()).unwrap();
        ws.purge(gone);
        (ws, sources)
    }

    #[test]
    fn a_replay_rebuilds_every_entry_under_its_id() {
        let (ws, sources) = scene();
        let recipe = ws.scene_recipe();
        let mut fresh = Workspace::new();
        assert_eq!(fresh.replay(&recipe, &sources).unwrap().lost, Vec::<MeshId>::new());
        assert_eq!(fresh.scene_recipe(), recipe, "the same recipe again");
        assert_eq!(fresh.scene(), ws.scene(), "the same models, names, placements, levels, stats");
        for id in ws.entries.keys() {
            let (x, y) = (&ws.entries[id], &fresh.entries[id]);
            assert_eq!(x.mesh().positions(), y.mesh().positions(), "entry {id}: the same mesh");
            assert_eq!(x.mesh().triangles(), y.mesh().triangles(), "entry {id}: the same mesh");
            assert_eq!((x.state, x.level), (y.state, y.level));
        }
        // Deleted stays deleted and restorable; purged stays gone; ids go on from where they were.
        assert!(fresh.info(2).unwrap().deleted);
        assert!(fresh.info(3).is_err() && fresh.entries.contains_key(&3), "the purged copy is retained, not shown");
        let next = fresh.load_obj("x.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &mut Progress::none()).unwrap();
        assert_eq!(next, recipe.next_id);
        assert_eq!(fresh.get(1).unwrap().mesh().parts()[0].color, Some([0.0, 1.0, 0.0]), "its library came back");
    }

    #[test]
    fn what_cannot_be_rebuilt_is_lost_with_what_came_from_it() {
        let (ws, mut sources) = scene();
        sources.files.remove(&1);
        let mut fresh = Workspace::new();
        let lost = fresh.replay(&ws.scene_recipe(), &sources).unwrap().lost;
        // 1 (its bytes gone), the levels made from its retained copy (4, 5); 2 survives.
        assert_eq!(lost, [1, 4, 5]);
        assert_eq!(fresh.entries.keys().copied().collect::<Vec<_>>(), [2]);
        assert!(Workspace::new().replay(&ws.scene_recipe(), &ReplaySources::default()).is_err(), "no libraries");
        assert!(fresh.replay(&ws.scene_recipe(), &sources).is_err(), "only into an empty workspace");
    }
}
