//! Collider proxies: every level's boxes and spheres of an entry as one JSON object, in the
//! model's own coordinates with the placement that puts them in the scene. The one format of
//! the bounds panel's download and of `meshscope bounds --proxies`.

use super::bounds::BoundsOptions;
use super::{MeshId, Workspace};
use crate::bvh::levels::{Fit, Split};
use crate::error::Result;
use crate::progress::Progress;
use crate::sphere::SphereFit;
use crate::stats::short_f64;
use serde::Serialize;
use tsify_next::Tsify;

/// What a collider-proxy file says its numbers are.
pub const PROXY_COORDINATES: &str =
    "model (file) coordinates; transform (column-major 4x4, three.js Matrix4.elements) places them in the scene";

#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(into_wasm_abi, missing_as_null)]
pub struct ColliderProxies {
    pub model: String,
    pub coordinates: String,
    /// The entry's placement as a matrix: 16 numbers, column-major.
    pub transform: Vec<f64>,
    pub split: Split,
    pub fit: Fit,
    pub sphere_fit: SphereFit,
    /// Levels 0…`options.levels`.
    pub levels: Vec<ProxyLevel>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ProxyLevel {
    pub level: u32,
    pub boxes: Vec<ProxyBox>,
    pub spheres: Vec<ProxySphere>,
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ProxyBox {
    pub min: [f64; 3],
    pub max: [f64; 3],
}

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Tsify)]
#[serde(rename_all = "camelCase")]
#[tsify(missing_as_null)]
pub struct ProxySphere {
    pub center: [f64; 3],
    pub radius: f64,
}

impl Workspace {
    /// Every level's non-empty boxes and spheres (the trees of `options`, built or read from
    /// the cache), numbers as the shortest decimals that read back to the stored f32.
    pub fn collider_proxies(
        &self,
        id: MeshId,
        options: &BoundsOptions,
        progress: &mut Progress,
    ) -> Result<ColliderProxies> {
        let (boxes, box_counts) = self.bounds_all_boxes(id, options, progress)?;
        let (spheres, sphere_counts) = self.bounds_all_spheres(id, options, progress)?;
        let e = self.get(id)?;
        let short = |v: &[f32]| -> Vec<f64> { v.iter().map(|&x| short_f64(x)).collect() };
        let (mut b, mut s) = (boxes.chunks(6), spheres.chunks(4));
        let levels = (0..=options.levels)
            .zip(box_counts.iter().zip(&sphere_counts))
            .map(|(level, (&nb, &ns))| ProxyLevel {
                level,
                boxes: b
                    .by_ref()
                    .take(nb as usize)
                    .map(short)
                    .map(|v| ProxyBox { min: [v[0], v[1], v[2]], max: [v[3], v[4], v[5]] })
                    .collect(),
                spheres: s
                    .by_ref()
                    .take(ns as usize)
                    .map(short)
                    .map(|v| ProxySphere { center: [v[0], v[1], v[2]], radius: v[3] })
                    .collect(),
            })
            .collect();
        Ok(ColliderProxies {
            model: e.name.clone(),
            coordinates: PROXY_COORDINATES.to_string(),
            transform: e.transform().to_cols_array().to_vec(),
            split: options.split,
            fit: options.fit,
            sphere_fit: options.sphere_fit,
            levels,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::workspace::Placement;

    #[test]
    fn proxies_hold_every_level_of_the_report_as_placed() {
        let mut ws = Workspace::new();
        let id =
            ws.load_obj("ball.obj", crate::testing::uv_sphere_obj(12, 6).as_bytes(), &mut Progress::none()).unwrap();
        let p = Placement { position: [1.0, 2.0, 3.0], ..Placement::IDENTITY };
        ws.place(id, p).unwrap();
        let o = BoundsOptions { levels: 3, ..BoundsOptions::default() };
        let x = ws.collider_proxies(id, &o, &mut Progress::none()).unwrap();
        let r = ws.bounds_report(id, &o, &mut Progress::none()).unwrap();
        assert_eq!(x.levels.len(), 4);
        for (l, lb) in x.levels.iter().zip(&r.levels) {
            assert_eq!((l.level, l.boxes.len(), l.spheres.len()), (lb.level, lb.boxes, lb.spheres));
        }
        let bbox = ws.info(id).unwrap().stats.bbox;
        assert_eq!(x.levels[0].boxes[0], ProxyBox { min: bbox.min, max: bbox.max }, "level 0 is the model's box");
        assert_eq!(x.transform, p.matrix().to_cols_array().to_vec());
        assert_eq!((x.model.as_str(), x.split, x.fit), ("ball.obj", Split::Varying, Fit::Shrunk));
        let json = serde_json::to_value(&x).unwrap();
        assert_eq!(
            json["levels"][0]["spheres"][0].as_object().unwrap().keys().collect::<Vec<_>>(),
            ["center", "radius"]
        );
    }
}
