//! Sampled two-sided surface distance (being written).
