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
    /// axis 0/1/2; c1,c2 the centre in the other two dims (in order); lo/hi along the axis
    Cylinder {
        axis: usize,
        c1: f64,
        c2: f64,
        r: f64,
        lo: f64,
        hi: f64,
    },
    Cone {
        axis: usize,
        c1: f64,
        c2: f64,
        rlo: f64,
        rhi: f64,
        lo: f64,
        hi: f64,
    },
    Plane {
        p: V3,
        n: V3,
    },
    Union(Vec<String>),
    Intersect(Vec<String>),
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
        Shape::Cylinder {
            axis,
            c1,
            c2,
            r,
            lo,
            hi,
        } => {
            let (a, b) = other_dims(*axis);
            let d2 = (x[a] - c1).powi(2) + (x[b] - c2).powi(2);
            d2.sqrt() <= *r && x[*axis] >= *lo && x[*axis] <= *hi
        }
        Shape::Cone {
            axis,
            c1,
            c2,
            rlo,
            rhi,
            lo,
            hi,
        } => {
            let (a, b) = other_dims(*axis);
            let t = x[*axis];
            if t < *lo || t > *hi {
                return false;
            }
            let rc = rlo + (t - lo) * (rhi - rlo) / (hi - lo);
            ((x[a] - c1).powi(2) + (x[b] - c2).powi(2)).sqrt() <= rc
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
        Shape::Cylinder {
            axis,
            c1,
            c2,
            r,
            lo,
            hi,
        } => {
            let (a, b) = other_dims(*axis);
            let mut l = [0.0; 3];
            let mut h = [0.0; 3];
            l[a] = c1 - r;
            h[a] = c1 + r;
            l[b] = c2 - r;
            h[b] = c2 + r;
            l[*axis] = *lo;
            h[*axis] = *hi;
            Some((l, h))
        }
        Shape::Cone {
            axis,
            c1,
            c2,
            rlo,
            rhi,
            lo,
            hi,
        } => {
            let r = rlo.max(*rhi);
            extent_of(
                all,
                &Shape::Cylinder {
                    axis: *axis,
                    c1: *c1,
                    c2: *c2,
                    r,
                    lo: *lo,
                    hi: *hi,
                },
            )
        }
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
                axis: 2,
                c1: 0.0,
                c2: 0.0,
                r: 1.0,
                lo: 0.0,
                hi: 2.0,
            },
            true,
        );
        assert!(inside(&[], &r, [1.0, 0.0, 2.0]));
        assert!(!inside(&[], &r, [0.8, 0.8, 1.0]));
    }
}
