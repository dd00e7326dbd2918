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
use std::cell::{OnceCell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

#[derive(Debug, Default)]
pub struct Cache {
    bvh: OnceCell<Rc<Bvh>>,
    levels: RefCell<HashMap<(u32, Split, Fit), Rc<LevelTree>>>,
    builds: std::cell::Cell<usize>,
    /// The 2012 sphere hierarchies by (levels, node fit), and Ritter's and the exact sphere.
    sphere_trees: RefCell<HashMap<(u32, SphereFit), Rc<SphereTree>>>,
    sphere_builds: std::cell::Cell<usize>,
    bounding_spheres: OnceCell<BoundingSpheres>,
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

    /// The 2012 level tree for these settings, built once (cancellable: a cancelled build
    /// caches nothing).
    pub fn levels(
        &self,
        mesh: &Mesh,
        levels: u32,
        split: Split,
        fit: Fit,
        progress: &mut Progress,
    ) -> Result<Rc<LevelTree>> {
        if let Some(t) = self.levels.borrow().get(&(levels, split, fit)) {
            return Ok(t.clone());
        }
        let tree = Rc::new(LevelTree::build_with_progress(mesh, levels, split, fit, progress)?);
        self.builds.set(self.builds.get() + 1);
        self.levels.borrow_mut().insert((levels, split, fit), tree.clone());
        Ok(tree)
    }

    /// A level tree for these settings with **at least** `levels` levels: a cached deeper one is
    /// as good, because a tree is built level by level and its first levels do not depend on
    /// how deep it goes (level 3 of a 12-level tree is the 3-level tree's leaf level). Builds
    /// (and caches) exactly `levels` levels when none is cached.
    pub fn levels_at_least(
        &self,
        mesh: &Mesh,
        levels: u32,
        split: Split,
        fit: Fit,
        progress: &mut Progress,
    ) -> Result<Rc<LevelTree>> {
        let deeper =
            shallowest_at_least(&self.levels.borrow(), levels, |&(l, s, f)| (s == split && f == fit).then_some(l));
        match deeper {
            Some(t) => Ok(t),
            None => self.levels(mesh, levels, split, fit, progress),
        }
    }

    /// The 2012 sphere hierarchy with at least `levels` levels (a deeper cached one is reused,
    /// as for [`Cache::levels_at_least`]); a cancelled build caches nothing.
    pub fn sphere_tree(
        &self,
        mesh: &Mesh,
        levels: u32,
        fit: SphereFit,
        progress: &mut Progress,
    ) -> Result<Rc<SphereTree>> {
        let deeper = shallowest_at_least(&self.sphere_trees.borrow(), levels, |&(l, f)| (f == fit).then_some(l));
        if let Some(t) = deeper {
            return Ok(t);
        }
        let tree = Rc::new(SphereTree::build_with_progress(mesh, levels, fit, progress)?);
        self.sphere_builds.set(self.sphere_builds.get() + 1);
        self.sphere_trees.borrow_mut().insert((levels, fit), tree.clone());
        Ok(tree)
    }

    /// How many sphere trees were built for this mesh.
    pub fn sphere_builds(&self) -> usize {
        self.sphere_builds.get()
    }

    /// Ritter's and the exact minimal sphere of the mesh's vertices, computed once.
    pub fn bounding_spheres(&self, mesh: &Mesh) -> BoundingSpheres {
        *self.bounding_spheres.get_or_init(|| crate::sphere::bounding_spheres(mesh))
    }

    /// How many trees were built for this mesh (tests: "built once, reused").
    pub fn builds(&self) -> usize {
        self.builds.get()
    }
}

/// The cached tree with the fewest levels that still has at least `levels`, among the keys for
/// which `depth` gives a depth (the ones with matching settings).
fn shallowest_at_least<K, T>(
    trees: &HashMap<K, Rc<T>>,
    levels: u32,
    depth: impl Fn(&K) -> Option<u32>,
) -> Option<Rc<T>> {
    trees
        .iter()
        .filter_map(|(k, t)| depth(k).filter(|&l| l >= levels).map(|l| (l, t)))
        .min_by_key(|&(l, _)| l)
        .map(|(_, t)| t.clone())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::Error;

    #[test]
    fn a_cancelled_tree_build_caches_nothing() {
        let mesh = crate::testing::cube(1.0, glam::Vec3::ZERO);
        let cache = Cache::default();
        let mut stop = |_: &str, x: f64| x < 0.5;
        let r = cache.bvh_with_progress(&mesh, &mut Progress::new(&mut stop));
        assert_eq!(r.unwrap_err(), Error::Cancelled);
        assert!(!cache.has_bvh() && cache.builds() == 0);
        let t = cache.bvh_with_progress(&mesh, &mut Progress::none()).unwrap();
        assert!(Rc::ptr_eq(&t, &cache.bvh(&mesh)));
        assert_eq!(cache.builds(), 1);
    }
}
