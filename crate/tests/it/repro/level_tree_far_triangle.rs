//! Found by `cargo fuzz` (bounds_levels): three lattice triangles in a level tree (varying
//! split, shrunk boxes, 5 levels) leave node 21 listing triangle 0, whose plane passes 0.4
//! units from every point of the node's box. Triangle 0 touches its parent's box (node 10) in
//! one point, (1.5, 2, 2), which lies in the right half; the clip against that half loses the
//! point, so the triangle "clips into neither half" and the fallback keeps it in the half
//! holding its centroid (x = 1.0, the left one) with its whole bbox. From then on it is
//! dragged into boxes it does not meet. Collision stays right (the lists are only
//! conservative), but "every node's box holds its triangles" does not. The rewritten build
//! (each entry carries its part's box, clipped again only where it meets the cut) no longer
//! reaches the fallback on this input: the test passed un-ignored before the fallback changed.
//! The fallback itself now keeps a lost triangle on the side of its part in the node, with
//! that part's box, never its centroid's side with its whole bbox.
use glam::{DVec3, Vec3};
use meshscope::bvh::levels::{level_range, Fit, LevelTree, Split};
use meshscope::testing::single_part;

#[test]
fn every_node_box_meets_its_triangles() {
    let tris = [
        [[0.0, 2.0, 0.0], [3.0, 1.0, 4.0], [0.0, 3.0, 0.0]],
        [[0.0, 3.0, 4.0], [4.0, 4.0, 0.0], [3.0, 4.0, 1.0]],
        [[0.0, 0.0, 4.0], [0.0, 0.0, 4.0], [2.0, 4.0, 4.0]],
    ];
    let positions = tris.iter().flatten().map(|&p| Vec3::from(p)).collect();
    let m = single_part(positions, vec![[0, 1, 2], [3, 4, 5], [6, 7, 8]]);
    let tree = LevelTree::build(&m, 5, Split::Varying, Fit::Shrunk).unwrap();
    for level in 0..=5 {
        for i in level_range(level) {
            let b = tree.node_box(i);
            for &t in tree.node_triangles(i) {
                // The box lies wholly on one side of the triangle's plane, by more than 1e-3 (the
                // degenerate triangle 2 has no plane: skipped).
                let [p, q, r] = m.corners(t as usize).map(|v| v.as_dvec3());
                let n = (q - p).cross(r - p).normalize_or_zero();
                if n == DVec3::ZERO {
                    continue;
                }
                let d: Vec<f64> = (0..8)
                    .map(|k| {
                        let c = DVec3::new(
                            if k & 1 == 0 { b.min.x } else { b.max.x } as f64,
                            if k & 2 == 0 { b.min.y } else { b.max.y } as f64,
                            if k & 4 == 0 { b.min.z } else { b.max.z } as f64,
                        );
                        (c - p).dot(n)
                    })
                    .collect();
                let apart = d.iter().all(|&x| x > 1e-3) || d.iter().all(|&x| x < -1e-3);
                assert!(
                    !apart,
                    "level {level} node {i} box {b:?} lists triangle {t}, {:.3} from its plane",
                    d.iter().map(|x| x.abs()).fold(f64::INFINITY, f64::min)
                );
            }
        }
    }
}
