//! Meshscope's geometry core. It knows nothing of JavaScript: `wasm` only converts types, and
//! everything else is plain Rust tested natively.

pub mod align;
pub mod bindings;
pub mod bounds;
pub mod bvh;
pub mod cache;
pub mod collide;
pub mod distance;
pub mod error;
pub mod export;
pub mod geom;
pub mod mesh;
pub mod obj;
pub mod progress;
pub mod simplify;
pub mod sphere;
pub mod stats;
pub mod testing;
pub mod topology;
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
