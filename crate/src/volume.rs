//! Volume: exact and sampled (being written).
