//! Bounding volume hierarchies: `sah` (binned-SAH BVH for closest point, rays and pairs) and `levels` (the 2012 implicit AABB tree).

pub mod levels;
pub mod sah;
