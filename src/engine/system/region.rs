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
    /// Bounding box when the region is finite, `side in` and static (LAMMPS bboxflag/extent).
    pub extent: Option<(V3, V3)>,
    /// `open f` given: LAMMPS's `Region::match` then matches every point.
    pub open: bool,
    /// `move` / `rotate` with equal-style variables (LAMMPS dynamic regions).
    pub motion: Option<Box<Motion>>,
}

/// A moving or rotating region: the variables and the displacement and angle that the last
/// `prematch` evaluated (LAMMPS `Region::pretransform`; dx, dy, dz start at 0).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Motion {
    /// `move v_x v_y v_z` (None = NULL or no move)
    pub mvar: [Option<String>; 3],
    pub moveflag: bool,
    /// `rotate v_theta Px Py Pz Rx Ry Rz`: the variable, the point (scaled) and the unit axis
    pub rot: Option<(String, V3, V3)>,
    pub d: V3,
    pub theta: f64,
}

impl Motion {
    /// LAMMPS `Region::inverse_transform`: undisplace, then unrotate about the point.
    pub fn inverse_point(&self, x: V3) -> V3 {
        self.inverse(x)
    }
    /// x turned by sign × theta about the rotation axis (unchanged without `rotate`).
    pub fn rotate_point(&self, x: V3, sign: f64) -> V3 {
        match &self.rot {
            Some((_, p, r)) => rotate(x, *p, *r, sign * self.theta),
            None => x,
        }
    }
    fn inverse(&self, mut x: V3) -> V3 {
        if self.moveflag {
            for k in 0..3 {
                x[k] -= self.d[k];
            }
        }
        if let Some((_, p, r)) = &self.rot {
            x = rotate(x, *p, *r, -self.theta);
        }
        x
    }
}

/// LAMMPS `Region::rotate`: x turned by `angle` about the line through p along unit r.
fn rotate(x: V3, p: V3, r: V3, angle: f64) -> V3 {
    let sine = angle.sin();
    let cosine = angle.cos();
    let d = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
    let x0dotr = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
    let c = [x0dotr * r[0], x0dotr * r[1], x0dotr * r[2]];
    let a = [d[0] - c[0], d[1] - c[1], d[2] - c[2]];
    let b = [
        r[1] * a[2] - r[2] * a[1],
        r[2] * a[0] - r[0] * a[2],
        r[0] * a[1] - r[1] * a[0],
    ];
    let disp = [0, 1, 2].map(|k| a[k] * cosine + b[k] * sine);
    [0, 1, 2].map(|k| p[k] + c[k] + disp[k])
}

/// The equal-style variables `prematch` evaluates for region `k`, in LAMMPS's order (x, y, z
/// displacement, then the angle), with the sub-regions of a union or intersect (their
/// `pretransform`): (region index, slot 0..2 displacement or 3 angle, variable name).
pub fn dynamic_vars(all: &[Region], k: usize) -> Vec<(usize, usize, String)> {
    let mut out = Vec::new();
    collect_vars(all, k, &mut out, 0);
    out
}

fn collect_vars(all: &[Region], k: usize, out: &mut Vec<(usize, usize, String)>, depth: usize) {
    let r = &all[k];
    match &r.shape {
        Shape::Union(ids) | Shape::Intersect(ids) if depth < 64 => {
            for id in ids {
                if let Some(j) = all.iter().position(|s| &s.id == id) {
                    collect_vars(all, j, out, depth + 1);
                }
            }
        }
        _ => {}
    }
    if let Some(m) = &r.motion {
        if m.moveflag {
            for (d, v) in m.mvar.iter().enumerate() {
                if let Some(v) = v {
                    out.push((k, d, v.clone()));
                }
            }
        }
        if let Some((v, _, _)) = &m.rot {
            out.push((k, 3, v.clone()));
        }
    }
}

/// Stores a value `prematch` evaluated (slot as in `dynamic_vars`).
pub fn set_motion(r: &mut Region, slot: usize, v: f64) {
    if let Some(m) = r.motion.as_mut() {
        if slot < 3 {
            m.d[slot] = v;
        } else {
            m.theta = v;
        }
    }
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
/// A dynamic region transforms x back by its motion at the last prematch first; a region with
/// open faces matches every point (LAMMPS `Region::match`).
pub fn inside(all: &[Region], r: &Region, x: V3) -> bool {
    let x = match &r.motion {
        Some(m) => m.inverse(x),
        None => x,
    };
    if r.open {
        return true;
    }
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
            open: false,
            motion: None,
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

    #[test]
    fn moved_and_rotated_block() {
        let mut r = reg(
            Shape::Block {
                lo: [0.0; 3],
                hi: [1.0; 3],
            },
            true,
        );
        r.motion = Some(Box::new(Motion {
            moveflag: true,
            d: [2.0, 0.0, 0.0],
            ..Default::default()
        }));
        assert!(inside(&[], &r, [2.5, 0.5, 0.5]));
        assert!(!inside(&[], &r, [0.5, 0.5, 0.5]));
        r.motion = Some(Box::new(Motion {
            rot: Some(("t".into(), [0.0; 3], [0.0, 0.0, 1.0])),
            theta: std::f64::consts::FRAC_PI_2,
            ..Default::default()
        }));
        assert!(inside(&[], &r, [-0.5, 0.5, 0.5]));
        assert!(!inside(&[], &r, [0.5, 0.5, 0.5]));
    }
}
