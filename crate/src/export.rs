//! Mesh → OBJ text for "Download OBJ" and `meshscope simplify -o`. The writers of every format
//! live in [`crate::formats`] (OBJ + MTL in [`crate::formats::obj_out`]); this keeps the one-file
//! form the workspace and the CLI call until they switch to the formats entry points.

use crate::mesh::Mesh;
use glam::DMat4;

/// `transform`: written positions are `transform · p` (the model as placed in the scene), or
/// the file's own coordinates when `None`. With the mesh's `vt`/`vn` and `usemtl` runs, no
/// `mtllib` (there is no library beside it).
pub fn to_obj(mesh: &Mesh, name: &str, transform: Option<DMat4>) -> String {
    crate::formats::obj_out::write(mesh, name, transform, None).obj
}
