//! Edge-collapse simplification (being written).
