//! What the outside sees: every option, report, enum and error code that crosses to JavaScript
//! (re-exported here from its concept module, each deriving `Tsify` so its TypeScript type is
//! generated from the Rust one), and [`DEFAULTS`] / [`LIMITS`] — the one place a default or a
//! limit is written (glTF-Transform's Options + DEFAULTS pattern). `Default` impls of the option
//! types read this table, the binding exports it (`defaults()`), the worker answers `defaults`
//! with it, and the panels and the CLI read it from there.

pub use crate::bvh::levels::{Fit, Split};
pub use crate::check::{Defect, DefectCounts, DefectGroup, DefectKind, Defects, VolumeCheck};
pub use crate::collide::self_intersect::SelfStats;
pub use crate::collide::CollideStats;
pub use crate::distance::Distance;
pub use crate::error::ErrorCode;
pub use crate::measure::Clearance;
pub use crate::progress::ProgressStage;
pub use crate::section::{Plane, Polyline, Section};
pub use crate::simplify::CurvePoint;
pub use crate::simplify::{AttributeWeights, SimplifyMethod, SimplifyOptions, SimplifyQuality, StopReason, Target};
pub use crate::sphere::{BoundingSpheres, Sphere, SphereFit};
pub use crate::stats::{BoxStats, MaterialStats, MeshStats, PartStats};
pub use crate::volume::sampled::SampledVolume;
pub use crate::workspace::bounds::{
    BoundsOptions, BoundsReport, ConvergencePoint, ConvergenceReport, CoverageBasis, LevelBounds, VolumeReport,
};
pub use crate::workspace::check::{
    CheckReport, ClearanceReport, FlippedReport, SectionReport, SelfIntersectReport, VertexDistanceReport,
};
pub use crate::workspace::collide::{
    CollideMethod, CollideReport, ModelPair, ModelPairsReport, SceneCollision, SceneHit,
};
pub use crate::workspace::experiments::{
    CopiesCell, ExperimentsOptions, ExperimentsReport, LevelTiming, LevelsOptions, LevelsReport, LodRow,
};
pub use crate::workspace::export::{ExportFormat, ExportOptions};
pub use crate::workspace::proxies::{ColliderProxies, ProxyBox, ProxyLevel, ProxySphere};
pub use crate::workspace::recipe::{RecipeEntry, ReplayReport, SceneRecipe};
pub use crate::workspace::scene::{
    CopyOptions, EntryState, LevelInfo, LoadOptions, ModelInfo, Origin, Pick, Placement, SceneInfo, ScenePatch, Up,
};
pub use crate::workspace::simplify::{SimplifyReport, StageReport};

use serde::{Deserialize, Serialize};
use tsify_next::Tsify;

/// Every default of the core, the worker, the panels and the CLI.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct Defaults {
    /// `{}` from JavaScript; the simplify panel starts from it.
    pub simplify: SimplifyOptions,
    /// `{}` from JavaScript; the bounds panel starts from it (levels: the panel's depth).
    pub bounds: BoundsOptions,
    pub collide: CollideDefaults,
    pub sampling: SamplingDefaults,
    pub experiments: ExperimentsDefaults,
    pub placement: PlacementDefaults,
    pub cli: CliDefaults,
    /// Silence (no progress, no reply) after which a worker call fails, ms.
    pub call_timeout_ms: f64,
    pub limits: Limits,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct CollideDefaults {
    pub method: CollideMethod,
    /// Depth of the classic level trees when the user picks classic (panel and CLI).
    pub classic_levels: u32,
    pub split: Split,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct SamplingDefaults {
    /// The sampled volume's step: the bbox's longest side / this.
    pub step_divisor: f64,
    /// Grid points along the longest side of a sphere union's box.
    pub sphere_grid: u32,
    /// The convergence chart's steps: the longest side / each of these.
    pub convergence_divisors: [f64; 5],
    /// Area samples per surface of a level's error: the larger triangle count, clamped to
    /// this range (every vertex is measured as well).
    pub distance_samples_min: usize,
    pub distance_samples_max: usize,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ExperimentsDefaults {
    /// The levels experiment's deepest level.
    pub max_levels: u32,
    /// A classic level whose exact-test estimate passes this is skipped (about 2 s of exact
    /// tests in WASM on this kind of machine).
    pub work_limit: f64,
    /// The LoD × N table: the pair simplified (qem) to these ratios…
    pub lod_ratios: [f64; 3],
    /// …and placed this many times side by side…
    pub copies: [u32; 3],
    /// …this many pair widths apart.
    pub spacing: f64,
    /// Best of up to this many runs of a timed query, while they stay under `repeat_budget_ms`.
    pub repeats: u32,
    pub repeat_budget_ms: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct PlacementDefaults {
    /// An arranged load is scaled so its longest side is this many scene units.
    pub model_size: f64,
    /// Gap between an arranged load and the models to its left, scene units.
    pub load_gap: f64,
    /// Gap between a copy and its source, scene units.
    pub copy_gap: f64,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct CliDefaults {
    /// `meshscope bounds`: every level by default.
    pub bounds_levels: u32,
}

/// What the core accepts at most; past a limit an operation fails with code `limit` (or
/// `invalid-argument` for a level), never with an exhausted memory.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct Limits {
    /// Deepest level of the 2012 box and sphere trees (4,096 leaves).
    pub max_levels: u32,
    /// Largest OBJ file (the bytes are copied into WASM memory, which ends at 4 GiB): about
    /// 14M triangles of text, parsed in about 1.6 GiB before the triangle limit refuses them.
    pub max_file_bytes: usize,
    /// Most triangles of one mesh. Measured on a generated 2M-triangle torus
    /// (tests/limits.spec.ts): 117 bytes of WASM memory per triangle after the load, 455 at
    /// the peak of load + simplify + collide with a copy; 4 GiB / 455 B ≈ 9.4M, so 8M.
    pub max_triangles: usize,
    /// Most area samples of one surface distance.
    pub max_samples: usize,
    /// Finest sphere-union grid (points along the longest side).
    pub max_sphere_grid: u32,
    /// Heap bytes of the cached trees (BVHs, level and sphere trees) of every mesh together:
    /// past it the least recently used are dropped and rebuilt when next asked (`cache.rs`).
    pub max_cache_bytes: usize,
}

pub const LIMITS: Limits = Limits {
    max_levels: 12,
    max_file_bytes: 512 << 20,
    max_triangles: 8_000_000,
    max_samples: 10_000_000,
    max_sphere_grid: 4096,
    max_cache_bytes: 512 << 20,
};

pub const DEFAULTS: Defaults = Defaults {
    simplify: SimplifyOptions {
        method: SimplifyMethod::Qem,
        quality: SimplifyQuality::Best,
        target: Target::ratio(0.1),
        lock_border: false,
        passes: None,
        max_normal_change_deg: 75.0,
        prune: true,
        permissive: false,
        attribute_weights: AttributeWeights { uv: 5.0, normal: 1.0 },
        locked_vertices: None,
    },
    bounds: BoundsOptions {
        levels: 3,
        split: Split::Varying,
        fit: crate::bvh::levels::Fit::Shrunk,
        sphere_fit: SphereFit::Exact,
        step: None,
        sphere_grid: None,
    },
    collide: CollideDefaults { method: CollideMethod::Bvtt, classic_levels: 8, split: Split::Varying },
    sampling: SamplingDefaults {
        step_divisor: 128.0,
        sphere_grid: 128,
        convergence_divisors: [16.0, 32.0, 64.0, 128.0, 256.0],
        distance_samples_min: 20_000,
        distance_samples_max: 100_000,
    },
    experiments: ExperimentsDefaults {
        max_levels: LIMITS.max_levels,
        work_limit: 1.5e8,
        lod_ratios: [1.0, 0.5, 0.1],
        copies: [1, 5, 10],
        spacing: 1.25,
        repeats: 5,
        repeat_budget_ms: 150.0,
    },
    placement: PlacementDefaults { model_size: 1.0, load_gap: 0.35, copy_gap: 0.25 },
    cli: CliDefaults { bounds_levels: LIMITS.max_levels },
    call_timeout_ms: 120_000.0,
    limits: LIMITS,
};
