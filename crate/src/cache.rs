//! What is computed from an entry's immutable mesh and kept until the entry (and every copy of
//! it) is gone: built on first use, never invalidated, because the mesh never changes. Copies
//! share it, so a copy placed elsewhere reuses its source's trees: a transform goes into the
//! query, never into a rebuild.

use crate::bvh::levels::{Fit, LevelTree, Split};
use crate::bvh::Bvh;
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::sphere::{BoundingSpheres, SphereFit, SphereTree};
use crate::Result;
use std::cell::{Cell, OnceCell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

/// Per (split, fit): the deepest level tree built so far. A tree is built level by level and its
/// first levels do not depend on how deep it goes (level 3 of a 12-level tree is the 3-level
/// tree's leaf level), so one tree serves every depth up to its own; a deeper request replaces
/// it. The levels experiment (levels 0…12, two split rules) thus keeps two trees, not 26.
#[derive(Debug, Default)]
pub struct Cache {
    bvh: OnceCell<Rc<Bvh>>,
    levels: RefCell<HashMap<(Split, Fit), Rc<LevelTree>>>,
    builds: Cell<usize>,
    /// The 2012 sphere hierarchies, the deepest per node fit, and Ritter's and the exact sphere.
    sphere_trees: RefCell<HashMap<SphereFit, Rc<SphereTree>>>,
    sphere_builds: Cell<usize>,
    bounding_spheres: OnceCell<Option<BoundingSpheres>>,
}

impl Cache {
    /// The SAH BVH (closest point, rays, collision), built once.
    pub fn bvh(&self, mesh: &Mesh) -> Rc<Bvh> {
        self.bvh
            .get_or_init(|| {
                self.builds.set(self.builds.get() + 1);
                Rc::new(Bvh::build(mesh))
            })
            .clone()
    }

    /// [`Cache::bvh`], reporting progress and honouring cancellation (a cancelled build
    /// caches nothing).
    pub fn bvh_with_progress(&self, mesh: &Mesh, progress: &mut Progress) -> Result<Rc<Bvh>> {
        if let Some(b) = self.bvh.get() {
            return Ok(b.clone());
        }
        let b = Rc::new(Bvh::build_with_progress(mesh, progress)?);
        self.builds.set(self.builds.get() + 1);
        Ok(self.bvh.get_or_init(|| b).clone())
    }

    pub fn has_bvh(&self) -> bool {
        self.bvh.get().is_some()
    }

    /// A level tree for these settings with **at least** `levels` levels: the cached one when it
    /// is deep enough, else one built with exactly `levels` levels, which replaces it. A
    /// cancelled build caches nothing.
    pub fn levels_at_least(
        &self,
        mesh: &Mesh,
        levels: u32,
        split: Split,
        fit: Fit,
        progress: &mut Progress,
    ) -> Result<Rc<LevelTree>> {
        if let Some(t) = self.levels.borrow().get(&(split, fit)).filter(|t| t.levels() >= levels) {
            return Ok(t.clone());
        }
        let tree = Rc::new(LevelTree::build_with_progress(mesh, levels, split, fit, progress)?);
        self.builds.set(self.builds.get() + 1);
        self.levels.borrow_mut().insert((split, fit), tree.clone());
        Ok(tree)
    }

    /// The 2012 sphere hierarchy with at least `levels` levels (as for
    /// [`Cache::levels_at_least`]: one per node fit, the deepest); a cancelled build caches
    /// nothing.
    pub fn sphere_tree(
        &self,
        mesh: &Mesh,
        levels: u32,
        fit: SphereFit,
        progress: &mut Progress,
    ) -> Result<Rc<SphereTree>> {
        if let Some(t) = self.sphere_trees.borrow().get(&fit).filter(|t| t.levels() >= levels) {
            return Ok(t.clone());
        }
        let tree = Rc::new(SphereTree::build_with_progress(mesh, levels, fit, progress)?);
        self.sphere_builds.set(self.sphere_builds.get() + 1);
        self.sphere_trees.borrow_mut().insert(fit, tree.clone());
        Ok(tree)
    }

    /// How many sphere trees were built for this mesh.
    pub fn sphere_builds(&self) -> usize {
        self.sphere_builds.get()
    }

    /// Ritter's and the exact minimal sphere of the mesh's vertices, computed once (`None`
    /// without points).
    pub fn bounding_spheres(&self, mesh: &Mesh) -> Option<BoundingSpheres> {
        *self.bounding_spheres.get_or_init(|| crate::sphere::bounding_spheres(mesh))
    }

    /// How many trees were built for this mesh (tests: "built once, reused").
    pub fn builds(&self) -> usize {
        self.builds.get()
    }

    /// How many level and sphere trees are kept (tests: "one per setting, not one per depth").
    pub fn kept_trees(&self) -> usize {
        self.levels.borrow().len() + self.sphere_trees.borrow().len()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn a_cancelled_tree_build_caches_nothing() {
        let mesh = crate::testing::cube(1.0, glam::Vec3::ZERO);
        let cache = Cache::default();
        let mut stop = |_: crate::progress::ProgressStage, x: f64| x < 0.5;
        let r = cache.bvh_with_progress(&mesh, &mut Progress::new(&mut stop));
        assert_eq!(r.unwrap_err(), Error::Cancelled);
        assert!(!cache.has_bvh() && cache.builds() == 0);
        let t = cache.bvh_with_progress(&mesh, &mut Progress::none()).unwrap();
        assert!(Rc::ptr_eq(&t, &cache.bvh(&mesh)));
        assert_eq!(cache.builds(), 1);
    }
}
