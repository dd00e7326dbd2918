//! Collision detection (being written).
