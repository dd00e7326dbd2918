//! Meshscope's geometry core. It knows nothing of JavaScript: `wasm` only converts types, and
//! everything else is plain Rust tested natively.

pub mod error;
pub mod mesh;
pub mod obj;
pub mod stats;
pub mod topology;
pub mod wasm;
pub mod workspace;

pub use error::{Error, Result};
pub use mesh::{Aabb, Mesh, Part};
pub use obj::{LoadedObj, MaterialLibraries};
pub use stats::MeshStats;
pub use workspace::Workspace;
