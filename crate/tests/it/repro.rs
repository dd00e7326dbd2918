//! One file per fixed bug (issue 5), each through the whole path the CLI takes: OBJ bytes →
//! `Workspace::load_obj` → stats.

#[path = "repro/collapsed_triangles.rs"]
mod collapsed_triangles;
#[path = "repro/comment_backslash.rs"]
mod comment_backslash;
#[path = "repro/common.rs"]
mod common;
#[path = "repro/huge_coordinates.rs"]
mod huge_coordinates;
#[path = "repro/level_tree_far_triangle.rs"]
mod level_tree_far_triangle;
#[path = "repro/materials_per_run.rs"]
mod materials_per_run;
#[path = "repro/simplify_huge_coordinates.rs"]
mod simplify_huge_coordinates;
#[path = "repro/utf16.rs"]
mod utf16;
#[path = "repro/watertight_non_manifold.rs"]
mod watertight_non_manifold;
