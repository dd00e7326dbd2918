//! What is computed from an entry's immutable mesh and kept until the entry (and every copy of
//! it) is gone: built on first use, never invalidated, because the mesh never changes. Copies
//! share it, so a copy placed elsewhere reuses its source's trees: a transform goes into the
//! query, never into a rebuild.

use crate::bvh::levels::{Fit, LevelTree, Split};
use crate::bvh::sah::Bvh;
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::Result;
use std::cell::{OnceCell, RefCell};
use std::collections::HashMap;
use std::rc::Rc;

#[derive(Debug, Default)]
pub struct Cache {
    bvh: OnceCell<Rc<Bvh>>,
    levels: RefCell<HashMap<(u32, Split, Fit), Rc<LevelTree>>>,
    builds: std::cell::Cell<usize>,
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

    pub fn has_bvh(&self) -> bool {
        self.bvh.get().is_some()
    }

    /// The 2012 level tree for these settings, built once (cancellable: a cancelled build
    /// caches nothing).
    pub fn levels(&self, mesh: &Mesh, levels: u32, split: Split, fit: Fit, progress: &mut Progress) -> Result<Rc<LevelTree>> {
        if let Some(t) = self.levels.borrow().get(&(levels, split, fit)) {
            return Ok(t.clone());
        }
        let tree = Rc::new(LevelTree::build_with_progress(mesh, levels, split, fit, progress)?);
        self.builds.set(self.builds.get() + 1);
        self.levels.borrow_mut().insert((levels, split, fit), tree.clone());
        Ok(tree)
    }

    /// How many trees were built for this mesh (tests: "built once, reused").
    pub fn builds(&self) -> usize {
        self.builds.get()
    }
}
