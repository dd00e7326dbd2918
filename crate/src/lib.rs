//! Meshscope's geometry core. It knows nothing of JavaScript: `bindings` only converts types,
//! and everything else is plain Rust tested natively. `schema` is the index of what the outside
//! sees, with the one table of defaults and limits.

pub mod align;
#[cfg(all(feature = "alloc-trace", target_arch = "wasm32"))]
mod alloc_trace;
pub mod bindings;
pub mod bounds;
pub mod bvh;
pub mod cache;
pub mod check;
pub mod clock;
pub mod collide;
pub mod distance;
pub mod error;
pub mod export;
pub mod formats;
pub mod geom;
pub mod limits;
pub mod measure;
pub mod mesh;
pub mod obj;
pub mod par;
pub mod prefault;
pub mod progress;
pub mod schema;
pub mod section;
pub mod simplify;
pub mod sphere;
pub mod stats;
#[cfg(any(test, feature = "testing"))]
pub mod testing;
pub mod topology;
pub mod union_find;
pub mod volume;
pub mod weld;
pub mod workspace;

pub use bounds::Aabb;
pub use error::{Error, Result};
pub use mesh::{Mesh, Part};
pub use obj::{LoadedObj, MaterialLibraries};
pub use progress::Progress;
pub use stats::MeshStats;
pub use workspace::Workspace;
