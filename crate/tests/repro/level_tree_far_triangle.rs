//! Found by `cargo fuzz` (bounds_levels): four lattice triangles (two of them one f32 step
//! apart) put into a level tree (fixed split, shrunk boxes, 8 levels) leave a node listing a
//! triangle whose plane passes 0.26 units from every point of the node's box. A triangle that
//! clips into neither half (rounding) is kept "by its centroid" with its whole bbox, so from
//! then on it is dragged into boxes it does not meet. Collision stays right (the lists are only
//! conservative), but "every node's box holds its triangles" does not.
use glam::{DVec3, Vec3};
use meshscope::bvh::levels::{level_range, Fit, LevelTree, Split};
use meshscope::testing::single_part;

#[test]
#[ignore = "bvh/ is being rewritten: the centroid fallback in LevelTree::build keeps triangles in boxes they miss"]
fn every_node_box_meets_its_triangles() {
    let tris = [
        [[0.0, 2.0, 0.0], [3.0, 4.0, 4.0], [4.0, 2.0, 1.0]],
        [[1.0, 1.0, 2.0], [4.0, 3.0, 1.0], [0.0, 1.0, 0.0]],
        [[0.9999995, 1.0, 2.000001], [3.999999, 3.000001, 1.000001], [-9.536743e-7, 0.9999995, -4.7683716e-7]],
        [[3.0, 0.0, 0.0], [0.0, 3.0, 0.0], [1.0, 0.0, 4.0]],
    ];
    let positions = tris.iter().flatten().map(|&p| Vec3::from(p)).collect();
    let m = single_part(positions, vec![[0, 1, 2], [3, 4, 5], [6, 7, 8], [9, 10, 11]]);
    let tree = LevelTree::build(&m, 8, Split::Fixed, Fit::Shrunk);
    for level in 0..=8 {
        for i in level_range(level) {
            let b = tree.node_box(i);
            for &t in tree.node_triangles(i) {
                // The box lies wholly on one side of the triangle's plane, by more than 1e-3.
                let [p, q, r] = m.corners(t as usize).map(|v| v.as_dvec3());
                let n = (q - p).cross(r - p).normalize();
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
