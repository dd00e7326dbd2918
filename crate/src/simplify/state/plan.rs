//! Quadrics and costs: what a collapse of an edge would cost and where it would put the
//! vertex it keeps.

use super::super::attribute_cost::AttributeCost;
use super::super::collapse::cross;
use super::super::quadric::Quadric;
use super::super::AttributeWeights;
use super::{State, BORDER, FIXED, FREE};
use crate::mesh::Mesh;
use glam::{DVec3, Vec3};

/// What a collapse of an edge would do: `remove` goes into `keep`, which moves to `pos`
/// (normalised coordinates).
#[derive(Clone, Copy, Debug)]
pub(in crate::simplify) struct Plan {
    pub(in crate::simplify) keep: u32,
    pub(in crate::simplify) remove: u32,
    pub(in crate::simplify) pos: DVec3,
    pub(in crate::simplify) cost: f64,
    /// The merged quadric's total weight (area and border penalties).
    pub(in crate::simplify) weight: f64,
    /// The part of `cost` that is attribute error (`attribute_cost.rs`): it orders, it is
    /// no distance.
    pub(in crate::simplify) attr: f64,
}

impl Plan {
    /// QEM's error estimate in normalised units: sqrt(cost / weight), a weighted RMS distance
    /// to the merged planes. Computed on demand: far fewer plans are applied than made.
    pub(in crate::simplify) fn err(&self) -> f64 {
        // (A batched plan's cost is rounded to f32: never below its attribute part.)
        let geometric = self.cost - self.attr;
        if self.weight > 0.0 && geometric > 0.0 {
            (geometric / self.weight).sqrt()
        } else {
            0.0
        }
    }
}

impl State {
    /// The collapse of edge `a`–`b` the classes allow, with its placement and cost, and whether
    /// keep moves (is placed) in it; `None` if they allow none.
    #[inline]
    pub(in crate::simplify) fn plan(&self, a: u32, b: u32) -> Option<(Plan, bool)> {
        let (ca, cb) = (self.class[a as usize], self.class[b as usize]);
        if ca == FREE && cb == FREE {
            return Some((self.plan_as(a, b, true), true));
        }
        self.plan_constrained(a, b, ca, cb)
    }

    #[inline]
    pub(in crate::simplify) fn plan_as(&self, keep: u32, remove: u32, placed: bool) -> Plan {
        let q = self.quad[keep as usize].sum(&self.quad[remove as usize]);
        let pos = if placed {
            q.minimize(self.pos[keep as usize], self.pos[remove as usize])
        } else {
            self.pos[keep as usize]
        };
        let (mut cost, mut attr) = (q.eval(pos), 0.0);
        if let Some(a) = &self.attr {
            attr = a.merged_error(keep, remove, pos.to_array());
            cost += attr;
        }
        Plan { keep, remove, pos, cost, weight: q.area, attr }
    }

    /// Weighs `mesh`'s UVs and normals into every later plan's cost (before any collapse).
    pub(in crate::simplify) fn weigh_attributes(&mut self, mesh: &Mesh, weights: &AttributeWeights) {
        let pos = &self.pos;
        self.attr = AttributeCost::build(mesh, weights, pos.len(), &self.tris, &self.order.tri_orig, &self.part, |v| {
            pos[v as usize]
        });
    }

    /// [`State::plan`] when a border or fixed vertex is involved.
    #[inline(never)]
    fn plan_constrained(&self, a: u32, b: u32, ca: u8, cb: u8) -> Option<(Plan, bool)> {
        let (keep, remove, placed) = match (ca, cb) {
            (FREE, _) => (b, a, false),
            (_, FREE) => (a, b, false),
            (FIXED, FIXED) => return None,
            (BORDER, BORDER) | (BORDER, FIXED) | (FIXED, BORDER) => {
                if !self.is_border_edge(a, b) {
                    return None;
                }
                match (ca, cb) {
                    (BORDER, BORDER) => (a, b, true),
                    (FIXED, _) => (a, b, false),
                    _ => (b, a, false),
                }
            }
            _ => return None,
        };
        Some((self.plan_as(keep, remove, placed), placed))
    }

    /// The plan with its placement snapped to the output's f32 grid (model units), in the
    /// state's coordinates; an unmoved keep stays exactly where it is.
    pub(in crate::simplify) fn snapped(&self, plan: &Plan) -> (Plan, Vec3) {
        let k = plan.keep as usize;
        if plan.pos == self.pos[k] {
            return (*plan, self.out[k]);
        }
        let out = self.frame.outward(plan.pos);
        (Plan { pos: self.frame.inward(out), ..*plan }, out)
    }
}

/// Each vertex's quadric: the planes of its live triangles, weighted by their areas.
#[inline(never)]
pub(super) fn face_quadrics(pos: &[DVec3], tris: &[[u32; 3]], alive: &[bool]) -> Vec<Quadric> {
    let mut quad = vec![Quadric::default(); pos.len()];
    for (tri, _) in tris.iter().zip(alive).filter(|(_, &a)| a) {
        let [a, b, c] = tri.map(|v| pos[v as usize]);
        let n = cross(a, b, c);
        let len = n.length();
        if len > 0.0 {
            let u = n / len;
            let q = Quadric::plane(u, -u.dot(a), len * 0.5, len * 0.5);
            for &v in tri {
                quad[v as usize].add(&q);
            }
        }
    }
    quad
}
