//! Region geometry: the shapes a `region` command defines, the point-inside test (inclusive of
//! the surface, as LAMMPS's `Region::match`) and the bounding extent. This is what fixes,
//! computes, groups and create_atoms ask at run time; parsing the `region` command itself lives
//! in `setup/region.rs`.

#![allow(clippy::needless_range_loop)]

use crate::engine::system::atoms::V3;

#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    Block {
        lo: V3,
        hi: V3,
    },
    Sphere {
        c: V3,
        r: f64,
    },
    Cylinder {
        ax: Axial,
        r: f64,
    },
    /// radius rlo at `ax.lo`, rhi at `ax.hi`
    Cone {
        ax: Axial,
        rlo: f64,
        rhi: f64,
    },
    Plane {
        p: V3,
        n: V3,
    },
    Union(Vec<String>),
    Intersect(Vec<String>),
}

/// What a cylinder and a cone share: the axis (0/1/2), the centre (c1, c2) in the other two
/// dimensions (in order), and the bounds lo..hi along the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Axial {
    pub axis: usize,
    pub c1: f64,
    pub c2: f64,
    pub lo: f64,
    pub hi: f64,
}

impl Axial {
    /// The distance of x from the axis.
    fn radius_of(&self, x: V3) -> f64 {
        let (a, b) = other_dims(self.axis);
        ((x[a] - self.c1).powi(2) + (x[b] - self.c2).powi(2)).sqrt()
    }
    /// Whether x lies within lo..hi along the axis (inclusive).
    fn spans(&self, x: V3) -> bool {
        x[self.axis] >= self.lo && x[self.axis] <= self.hi
    }
    /// The bounding box of radius r about the axis.
    fn extent(&self, r: f64) -> (V3, V3) {
        let (a, b) = other_dims(self.axis);
        let mut l = [0.0; 3];
        let mut h = [0.0; 3];
        l[a] = self.c1 - r;
        h[a] = self.c1 + r;
        l[b] = self.c2 - r;
        h[b] = self.c2 + r;
        l[self.axis] = self.lo;
        h[self.axis] = self.hi;
        (l, h)
    }
}

#[derive(Debug, Clone)]
pub struct Region {
    pub id: String,
    pub style: String,
    pub shape: Shape,
    /// `side in` (default) or `out`.
    pub inside: bool,
    /// Bounding box when the region is finite and `side in` (LAMMPS bboxflag/extent).
    pub extent: Option<(V3, V3)>,
}

pub fn other_dims(axis: usize) -> (usize, usize) {
    match axis {
        0 => (1, 2),
        1 => (0, 2),
        _ => (0, 1),
    }
}

/// A union/intersect member by ID (the region command checked it existed).
fn find<'a>(all: &'a [Region], id: &str) -> Option<&'a Region> {
    all.iter().find(|r| r.id == id)
}

fn shape_inside(all: &[Region], s: &Shape, x: V3) -> bool {
    match s {
        Shape::Block { lo, hi } => (0..3).all(|d| x[d] >= lo[d] && x[d] <= hi[d]),
        Shape::Sphere { c, r } => {
            let d2 = (x[0] - c[0]).powi(2) + (x[1] - c[1]).powi(2) + (x[2] - c[2]).powi(2);
            d2 <= r * r
        }
        Shape::Cylinder { ax, r } => ax.radius_of(x) <= *r && ax.spans(x),
        Shape::Cone { ax, rlo, rhi } => {
            if !ax.spans(x) {
                return false;
            }
            let t = x[ax.axis];
            let rc = rlo + (t - ax.lo) * (rhi - rlo) / (ax.hi - ax.lo);
            ax.radius_of(x) <= rc
        }
        Shape::Plane { p, n } => {
            (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2] >= 0.0
        }
        Shape::Union(ids) => ids
            .iter()
            .any(|id| find(all, id).is_some_and(|r| inside(all, r, x))),
        Shape::Intersect(ids) => ids
            .iter()
            .all(|id| find(all, id).is_some_and(|r| inside(all, r, x))),
    }
}

/// Whether point x is inside region `r` (sub-regions of union/intersect looked up in `all`).
pub fn inside(all: &[Region], r: &Region, x: V3) -> bool {
    shape_inside(all, &r.shape, x) == r.inside
}

/// Bounding box of a shape (None when unbounded; union/intersect from their parts' extents).
pub fn extent_of(all: &[Region], s: &Shape) -> Option<(V3, V3)> {
    match s {
        Shape::Block { lo, hi } => Some((*lo, *hi)),
        Shape::Sphere { c, r } => Some((
            [c[0] - r, c[1] - r, c[2] - r],
            [c[0] + r, c[1] + r, c[2] + r],
        )),
        Shape::Cylinder { ax, r } => Some(ax.extent(*r)),
        Shape::Cone { ax, rlo, rhi } => Some(ax.extent(rlo.max(*rhi))),
        Shape::Plane { .. } => None,
        Shape::Union(ids) => {
            let mut l = [f64::INFINITY; 3];
            let mut h = [f64::NEG_INFINITY; 3];
            for id in ids {
                let (sl, sh) = find(all, id)?.extent?;
                for d in 0..3 {
                    l[d] = l[d].min(sl[d]);
                    h[d] = h[d].max(sh[d]);
                }
            }
            Some((l, h))
        }
        Shape::Intersect(ids) => {
            let mut l = [f64::NEG_INFINITY; 3];
            let mut h = [f64::INFINITY; 3];
            let mut any = false;
            for id in ids {
                if let Some((sl, sh)) = find(all, id).and_then(|r| r.extent) {
                    any = true;
                    for d in 0..3 {
                        l[d] = l[d].max(sl[d]);
                        h[d] = h[d].min(sh[d]);
                    }
                }
            }
            any.then_some((l, h))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reg(shape: Shape, inside: bool) -> Region {
        Region {
            id: "r".into(),
            style: "x".into(),
            shape,
            inside,
            extent: None,
        }
    }

    #[test]
    fn inclusive_block_and_side_out() {
        let r = reg(
            Shape::Block {
                lo: [0.0; 3],
                hi: [1.0; 3],
            },
            true,
        );
        assert!(inside(&[], &r, [1.0, 1.0, 0.0]));
        assert!(!inside(&[], &r, [1.0 + 1e-12, 0.5, 0.5]));
        let o = reg(
            Shape::Block {
                lo: [0.0; 3],
                hi: [1.0; 3],
            },
            false,
        );
        assert!(!inside(&[], &o, [1.0, 1.0, 0.0]));
    }

    #[test]
    fn cylinder_axis() {
        let r = reg(
            Shape::Cylinder {
                ax: Axial {
                    axis: 2,
                    c1: 0.0,
                    c2: 0.0,
                    lo: 0.0,
                    hi: 2.0,
                },
                r: 1.0,
            },
            true,
        );
        assert!(inside(&[], &r, [1.0, 0.0, 2.0]));
        assert!(!inside(&[], &r, [0.8, 0.8, 1.0]));
    }
}
