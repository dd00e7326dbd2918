//! Geometric kernels shared by the trees, collision and the volume sampler:
//!
//! - [`predicates`]: exact signs — the one filtered `orient3d` (Shewchuk's static bound, then
//!   `robust`'s adaptive evaluation), `orient2d` on coordinate projections, and the symbolically
//!   perturbed line–edge sign the line queries use.
//! - [`closest`]: closest point on a triangle or segment (f64), point–box distance.
//! - [`ray`]: ray–triangle (Möller–Trumbore, f32), ray–box and padded line–box slab tests.

pub mod closest;
pub mod predicates;
pub mod ray;

pub use closest::{box_dist2, closest_feature_on_triangle, closest_on_segment, closest_on_triangle, Feature};
pub use predicates::{edge_sign, orient2d_drop, orient2d_sign, orient3d_sign};
pub use ray::{line_meets_box, ray_box, ray_triangle};
