//! The 2012 implicit AABB level tree (being written).
