//! Bounding spheres (being written).
