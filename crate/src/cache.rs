//! What is computed from an entry's immutable mesh: built on first use, never invalidated,
//! because the mesh never changes. Copies share it, so a copy placed elsewhere reuses its
//! source's trees: a transform goes into the query, never into a rebuild.
//!
//! Bounded in bytes: every BVH, level tree and sphere tree is entered in one ledger per thread
//! (the worker's one thread holds every mesh) with its heap bytes and when it was last used.
//! Past the budget (`LIMITS.max_cache_bytes`) the least recently used trees are dropped, of any
//! mesh; the next query rebuilds its tree, bit for bit the same (the builds are deterministic).
//! A tree still held by a running query lives until the query ends (it is an `Rc`), and the one
//! just built or used is never evicted, so one tree larger than the budget still works. A cache
//! dropped with its mesh (the last entry of it purged) leaves the ledger at once.

use crate::bvh::levels::{Fit, LevelTree, Split};
use crate::bvh::Bvh;
use crate::collide::self_intersect::SelfPrep;
use crate::mesh::Mesh;
use crate::progress::Progress;
use crate::schema::LIMITS;
use crate::sphere::{BoundingSpheres, SphereFit, SphereTree};
use crate::Result;
use serde::Serialize;
use std::cell::{Cell, OnceCell, RefCell};
use std::collections::HashMap;
use std::rc::{Rc, Weak};
use tsify_next::Tsify;

/// One cached tree of one mesh.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Bvh,
    Levels(Split, Fit),
    Sphere(SphereFit),
    /// The self-intersection walk's arrays (leaf order of the BVH, which rebuilds the same).
    SelfPrep,
}

#[derive(Debug)]
struct Item {
    bytes: usize,
    last_use: u64,
}

/// Every cached tree of this thread: its bytes and last use, and a way back to its cache.
#[derive(Debug)]
struct Ledger {
    budget: usize,
    clock: u64,
    next_uid: u64,
    items: HashMap<(u64, Key), Item>,
    caches: HashMap<u64, Weak<Trees>>,
    bytes: usize,
    evictions: u64,
}

thread_local! {
    static LEDGER: RefCell<Ledger> = RefCell::new(Ledger {
        budget: LIMITS.max_cache_bytes,
        clock: 0,
        next_uid: 0,
        items: HashMap::new(),
        caches: HashMap::new(),
        bytes: 0,
        evictions: 0,
    });
}

/// What the caches of this thread hold (the worker's "memory" line).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi)]
pub struct CacheUsage {
    /// Heap bytes of every cached tree.
    pub bytes: usize,
    /// How many trees are cached.
    pub trees: usize,
    pub budget: usize,
    /// Trees dropped for the budget since the start.
    pub evictions: u64,
}

pub fn usage() -> CacheUsage {
    LEDGER.with_borrow(|l| CacheUsage {
        bytes: l.bytes,
        trees: l.items.len(),
        budget: l.budget,
        evictions: l.evictions,
    })
}

/// Sets this thread's budget (tests; the worker keeps the limit) and evicts down to it.
pub fn set_budget(bytes: usize) {
    LEDGER.with_borrow_mut(|l| l.budget = bytes);
    evict_over_budget(None);
}

/// Records a use of `key` (with its size when it was just built), then evicts the least
/// recently used others until the ledger is within budget.
fn touch(uid: u64, key: Key, built: Option<usize>) {
    LEDGER.with_borrow_mut(|l| {
        l.clock += 1;
        let now = l.clock;
        if let Some(bytes) = built {
            if let Some(old) = l.items.insert((uid, key), Item { bytes, last_use: now }) {
                l.bytes -= old.bytes;
            }
            l.bytes += bytes;
        } else if let Some(item) = l.items.get_mut(&(uid, key)) {
            item.last_use = now;
        }
    });
    evict_over_budget(Some((uid, key)));
}

fn evict_over_budget(keep: Option<(u64, Key)>) {
    loop {
        // Chosen and taken out of the ledger first; the cache is emptied after the borrow ends.
        let victim = LEDGER.with_borrow_mut(|l| {
            if l.bytes <= l.budget {
                return None;
            }
            let (&k, _) = l.items.iter().filter(|(k, _)| Some(**k) != keep).min_by_key(|(_, i)| i.last_use)?;
            let item = l.items.remove(&k)?;
            l.bytes -= item.bytes;
            l.evictions += 1;
            Some((k, l.caches.get(&k.0).and_then(Weak::upgrade)))
        });
        match victim {
            Some(((_, key), Some(trees))) => trees.drop_tree(key),
            Some((_, None)) => {}
            None => return,
        }
    }
}

/// The trees of one mesh.
#[derive(Debug, Default)]
struct Trees {
    bvh: RefCell<Option<Rc<Bvh>>>,
    /// Per (split, fit): the deepest level tree built so far. A tree is built level by level
    /// and its first levels do not depend on how deep it goes (level 3 of a 12-level tree is
    /// the 3-level tree's leaf level), so one tree serves every depth up to its own; a deeper
    /// request replaces it. The levels experiment (levels 0…12, two split rules) thus keeps two
    /// trees, not 26.
    levels: RefCell<HashMap<(Split, Fit), Rc<LevelTree>>>,
    /// The 2012 sphere hierarchies, the deepest per node fit.
    sphere_trees: RefCell<HashMap<SphereFit, Rc<SphereTree>>>,
    self_prep: RefCell<Option<Rc<SelfPrep>>>,
}

impl Trees {
    fn drop_tree(&self, key: Key) {
        match key {
            Key::Bvh => drop(self.bvh.borrow_mut().take()),
            Key::Levels(s, f) => drop(self.levels.borrow_mut().remove(&(s, f))),
            Key::Sphere(f) => drop(self.sphere_trees.borrow_mut().remove(&f)),
            Key::SelfPrep => drop(self.self_prep.borrow_mut().take()),
        }
    }
}

#[derive(Debug)]
pub struct Cache {
    uid: u64,
    trees: Rc<Trees>,
    builds: Cell<usize>,
    sphere_builds: Cell<usize>,
    /// Ritter's and the exact sphere: a few numbers, outside the budget.
    bounding_spheres: OnceCell<Option<BoundingSpheres>>,
}

impl Default for Cache {
    fn default() -> Cache {
        let trees = Rc::new(Trees::default());
        let uid = LEDGER.with_borrow_mut(|l| {
            l.next_uid += 1;
            l.caches.insert(l.next_uid, Rc::downgrade(&trees));
            l.next_uid
        });
        Cache { uid, trees, builds: Cell::new(0), sphere_builds: Cell::new(0), bounding_spheres: OnceCell::new() }
    }
}

impl Drop for Cache {
    fn drop(&mut self) {
        // During thread teardown the ledger may already be gone: nothing left to account.
        let _ = LEDGER.try_with(|l| {
            let mut l = l.borrow_mut();
            l.caches.remove(&self.uid);
            let mine: Vec<_> = l.items.keys().filter(|k| k.0 == self.uid).copied().collect();
            for k in mine {
                if let Some(item) = l.items.remove(&k) {
                    l.bytes -= item.bytes;
                }
            }
        });
    }
}

impl Cache {
    /// The SAH BVH (closest point, rays, collision), built on first use (and again after an
    /// eviction).
    pub fn bvh(&self, mesh: &Mesh) -> Rc<Bvh> {
        self.bvh_with_progress(mesh, &mut Progress::none())
            .expect("a build without a progress callback cannot be cancelled")
    }

    /// [`Cache::bvh`], reporting progress and honouring cancellation (a cancelled build
    /// caches nothing).
    pub fn bvh_with_progress(&self, mesh: &Mesh, progress: &mut Progress) -> Result<Rc<Bvh>> {
        let cached = self.trees.bvh.borrow().clone();
        if let Some(b) = cached {
            touch(self.uid, Key::Bvh, None);
            return Ok(b);
        }
        Ok(self.put_bvh(Bvh::build_with_progress(mesh, progress)?))
    }

    /// Caches a tree of this cache's mesh built elsewhere (both trees of a pair built at once,
    /// `workspace::collide`), counted as a build.
    pub fn put_bvh(&self, bvh: Bvh) -> Rc<Bvh> {
        let b = Rc::new(bvh);
        self.builds.set(self.builds.get() + 1);
        *self.trees.bvh.borrow_mut() = Some(b.clone());
        touch(self.uid, Key::Bvh, Some(b.heap_bytes()));
        b
    }

    pub fn has_bvh(&self) -> bool {
        self.trees.bvh.borrow().is_some()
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
        let key = Key::Levels(split, fit);
        let cached = self.trees.levels.borrow().get(&(split, fit)).filter(|t| t.levels() >= levels).cloned();
        if let Some(t) = cached {
            touch(self.uid, key, None);
            return Ok(t);
        }
        let tree = Rc::new(LevelTree::build_with_progress(mesh, levels, split, fit, progress)?);
        self.builds.set(self.builds.get() + 1);
        self.trees.levels.borrow_mut().insert((split, fit), tree.clone());
        touch(self.uid, key, Some(tree.heap_bytes()));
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
        let key = Key::Sphere(fit);
        let cached = self.trees.sphere_trees.borrow().get(&fit).filter(|t| t.levels() >= levels).cloned();
        if let Some(t) = cached {
            touch(self.uid, key, None);
            return Ok(t);
        }
        let tree = Rc::new(SphereTree::build_with_progress(mesh, levels, fit, progress)?);
        self.sphere_builds.set(self.sphere_builds.get() + 1);
        self.trees.sphere_trees.borrow_mut().insert(fit, tree.clone());
        touch(self.uid, key, Some(tree.heap_bytes()));
        Ok(tree)
    }

    /// What the self-intersection walk reads besides `bvh` (this mesh's tree), made on first use.
    pub fn self_prep(&self, mesh: &Mesh, bvh: &Bvh) -> Rc<SelfPrep> {
        let cached = self.trees.self_prep.borrow().clone();
        if let Some(p) = cached {
            touch(self.uid, Key::SelfPrep, None);
            return p;
        }
        let p = Rc::new(SelfPrep::new(mesh, bvh));
        *self.trees.self_prep.borrow_mut() = Some(p.clone());
        touch(self.uid, Key::SelfPrep, Some(p.heap_bytes()));
        p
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
        self.trees.levels.borrow().len() + self.trees.sphere_trees.borrow().len()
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

    fn ball(nu: usize, nv: usize) -> Mesh {
        let obj = crate::testing::uv_sphere_obj(nu, nv);
        crate::obj::load(obj.as_bytes(), &crate::MaterialLibraries::default(), &mut Progress::none()).unwrap().mesh
    }

    /// Restores the default budget when a test ends, even a failing one.
    struct Budget;
    impl Drop for Budget {
        fn drop(&mut self) {
            set_budget(LIMITS.max_cache_bytes);
        }
    }

    #[test]
    fn past_the_budget_the_least_recently_used_tree_goes_and_comes_back_the_same() {
        let _reset = Budget;
        let (a, b) = (ball(48, 24), ball(40, 20));
        let (ca, cb) = (Cache::default(), Cache::default());
        let base = usage().bytes;
        let first = ca.bvh(&a);
        let bytes_a = usage().bytes - base;
        assert_eq!(bytes_a, first.heap_bytes());
        let tree_a = ca.levels_at_least(&a, 6, Split::Varying, Fit::Shrunk, &mut Progress::none()).unwrap();
        let both_a = usage().bytes - base;
        // Room for a's two trees, not for b's too: building b's BVH evicts a's oldest (its BVH).
        set_budget(base + both_a + 1);
        let _ = cb.bvh(&b);
        assert!(!ca.has_bvh(), "a's BVH, the least recently used, was evicted");
        assert_eq!(ca.kept_trees(), 1, "a's level tree, used later, stayed");
        assert!(usage().bytes <= base + both_a + 1, "within the budget: {} > {}", usage().bytes, base + both_a + 1);
        assert!(usage().evictions >= 1);
        // Asked again, a's BVH is rebuilt, the same tree: same nodes, same answers.
        let again = ca.bvh(&a);
        assert_eq!(ca.builds(), 3, "bvh, level tree, bvh again");
        assert!(!Rc::ptr_eq(&first, &again));
        assert_eq!(first.heap_bytes(), again.heap_bytes());
        let p = glam::Vec3::new(0.3, 1.7, -0.2);
        assert_eq!(first.closest_point(&a, p), again.closest_point(&a, p));
        // The tree in use is never the victim, even past the budget on its own.
        set_budget(1);
        let t = ca.levels_at_least(&a, 6, Split::Varying, Fit::Shrunk, &mut Progress::none()).unwrap();
        assert_eq!(ca.kept_trees(), 1);
        assert_eq!(t.heap_bytes(), tree_a.heap_bytes());
        assert_eq!(usage().trees, 1);
    }

    #[test]
    fn purging_a_model_frees_its_trees_once_no_copy_holds_them() {
        let before = usage();
        let mut ws = crate::Workspace::new();
        let obj = crate::testing::uv_sphere_obj(32, 16);
        let id = ws.load_obj("ball.obj", obj.as_bytes(), &mut Progress::none()).unwrap();
        let copy = ws.copy(id, &crate::workspace::CopyOptions::default()).unwrap();
        let _ = ws.get(id).unwrap().cache().bvh(ws.get(id).unwrap().mesh());
        assert_eq!(usage().trees, before.trees + 1);
        ws.purge(id);
        assert_eq!(usage().trees, before.trees + 1, "the copy shares the mesh and its BVH");
        ws.purge(copy);
        assert_eq!((usage().trees, usage().bytes), (before.trees, before.bytes));
    }

    #[test]
    fn a_dropped_cache_leaves_the_ledger() {
        let before = usage();
        let mesh = ball(24, 12);
        let cache = Cache::default();
        let _ = cache.bvh(&mesh);
        let _ = cache.sphere_tree(&mesh, 4, SphereFit::Ritter, &mut Progress::none()).unwrap();
        assert_eq!(usage().trees, before.trees + 2);
        assert!(usage().bytes > before.bytes);
        drop(cache);
        assert_eq!((usage().trees, usage().bytes), (before.trees, before.bytes));
    }
}
