//! Progress and cancellation for long calls. The core reports `(stage, fraction)`; the
//! caller's callback answers whether to go on. The worker answers from a shared cancel flag,
//! so a cancelled call stops at the next report and returns `Error::Cancelled` with the
//! workspace as it was (long operations build their result aside and commit it only at the end).
//!
//! A stage is a [`ProgressStage`]: its code is the label a progress bar shows ("box levels"),
//! so TypeScript switches on a typed union and shows the same string.

use crate::error::{Error, Result};
use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// One list, so each stage's code and label are written once.
macro_rules! stages {
    ($($(#[doc = $doc:literal])* $variant:ident = $label:tt,)*) => {
        /// What a long call is doing.
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Tsify)]
        #[tsify(missing_as_null)]
        pub enum ProgressStage {
            $($(#[doc = $doc])* #[serde(rename = $label)] $variant,)*
        }

        impl ProgressStage {
            /// The code, as a progress bar shows it.
            pub fn label(self) -> &'static str {
                match self {
                    $(ProgressStage::$variant => $label,)*
                }
            }
        }
    };
}

stages! {
    /// Reading a file's records (OBJ lines, STL facets, PLY elements, glTF accessors, 3MF XML).
    Parsing = "parsing",
    /// Decompressing a zipped file (3MF).
    Inflating = "inflating",
    /// Merging identical positions, building parts and materials.
    Indexing = "indexing",
    /// Topology and stats of a new mesh.
    Measuring = "measuring",
    Quadrics = "quadrics",
    EdgeHeap = "edge heap",
    Collapsing = "collapsing",
    Compacting = "compacting",
    ClassicPass = "classic pass",
    /// The distance of a level (and of each classic stage) to the original.
    MeasuringError = "measuring error",
    SampledVolume = "sampled volume",
    BoxLevels = "box levels",
    SphereLevels = "sphere levels",
    SphereCoverage = "sphere coverage",
    /// One SAH tree (BVH) being built.
    BuildingTree = "building tree",
    BuildingTrees = "building trees",
    Colliding = "colliding",
    CollidingModels = "colliding models",
    /// One model against itself (the check).
    SelfIntersections = "self-intersections",
    /// Boundary loops, non-manifold places, orientation and degenerate triangles.
    Defects = "defects",
    /// The 2012 experiments' simplified levels of detail.
    Simplifying = "simplifying",
    /// The 2012 experiments' timed queries.
    Timing = "timing",
    /// `debugBusy`, the tests' spin.
    Busy = "busy",
}

/// `(stage, fraction)` → go on?
pub type Callback<'a> = dyn FnMut(ProgressStage, f64) -> bool + 'a;

pub struct Progress<'a> {
    callback: Option<&'a mut Callback<'a>>,
}

impl<'a> Progress<'a> {
    /// `callback(stage, fraction)` returns `false` to cancel.
    pub fn new(callback: &'a mut Callback<'a>) -> Self {
        Progress { callback: Some(callback) }
    }

    /// Reports nowhere and never cancels.
    pub fn none() -> Progress<'static> {
        Progress { callback: None }
    }

    /// Call at stage boundaries and every few thousand items of a loop, not per item.
    pub fn report(&mut self, stage: ProgressStage, fraction: f64) -> Result<()> {
        let go_on = match &mut self.callback {
            Some(f) => f(stage, fraction.clamp(0.0, 1.0)),
            None => true,
        };
        if go_on {
            Ok(())
        } else {
            Err(Error::Cancelled)
        }
    }

    /// Reborrows for a sub-step (so a helper can take `&mut Progress` and the caller keep it).
    pub fn reborrow(&mut self) -> Progress<'_> {
        match &mut self.callback {
            Some(f) => Progress { callback: Some(&mut **f) },
            None => Progress { callback: None },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn false_cancels() {
        let mut calls = 0;
        let mut f = |_: ProgressStage, x: f64| {
            calls += 1;
            x < 0.5
        };
        {
            let mut p = Progress::new(&mut f);
            assert!(p.report(ProgressStage::Busy, 0.1).is_ok());
            assert_eq!(p.report(ProgressStage::Busy, 0.9), Err(Error::Cancelled));
        }
        assert_eq!(calls, 2);
        assert!(Progress::none().report(ProgressStage::Busy, 1.0).is_ok());
    }
}
