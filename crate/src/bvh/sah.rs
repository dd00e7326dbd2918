//! Binned-SAH BVH (being written).
