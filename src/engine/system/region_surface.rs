//! Contact points of a particle with a region's surface (LAMMPS `Region::surface`, the
//! shapes' `surface_interior` / `surface_exterior`): what fix wall/region pushes with. A
//! contact is the distance r to the surface and the vector from the surface point to the
//! particle. Blocks, spheres, cylinders and planes, moving and rotating as the region does.

#![allow(clippy::needless_range_loop)]

use crate::engine::system::atoms::V3;
use crate::engine::system::region::{other_dims, Axial, Motion, Region, Shape};

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    pub r: f64,
    pub del: V3,
}

/// Whether `surface` knows the region's shape.
pub fn has_surface(r: &Region) -> bool {
    matches!(
        r.shape,
        Shape::Block { .. } | Shape::Sphere { .. } | Shape::Cylinder { .. } | Shape::Plane { .. }
    )
}

/// LAMMPS `add_contact`: from surface point p to x.
fn contact_to(x: V3, p: V3) -> Contact {
    let del = [x[0] - p[0], x[1] - p[1], x[2] - p[2]];
    Contact {
        r: (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt(),
        del,
    }
}

fn axis_contact(d: usize, delta: f64) -> Contact {
    let mut del = [0.0; 3];
    del[d] = delta;
    Contact {
        r: delta.abs(),
        del,
    }
}

/// A sphere's offset from its centre c to x, and its length.
fn sphere_offset(x: V3, c: &V3) -> (V3, f64) {
    let del = [x[0] - c[0], x[1] - c[1], x[2] - c[2]];
    (
        del,
        (del[0] * del[0] + del[1] * del[1] + del[2] * del[2]).sqrt(),
    )
}

/// A sphere's contact `delta` from its surface (inside or out), x at offset `del` (length
/// r) from the centre: the vector from the surface point, if within the cutoff.
fn sphere_contact(del: V3, r: f64, radius: f64, delta: f64, cutoff: f64, out: &mut Vec<Contact>) {
    if delta < cutoff {
        let f = 1.0 - radius / r;
        out.push(Contact {
            r: delta,
            del: [del[0] * f, del[1] * f, del[2] * f],
        });
    }
}

/// A cylinder's radial frame at x: the two dimensions across the axis, x's offsets from the
/// axis in them and its distance from the axis.
fn radial(ax: &Axial, x: V3) -> (usize, usize, f64, f64, f64) {
    let (a, b) = other_dims(ax.axis);
    let (del1, del2) = (x[a] - ax.c1, x[b] - ax.c2);
    (a, b, del1, del2, (del1 * del1 + del2 * del2).sqrt())
}

fn interior(s: &Shape, x: V3, cutoff: f64, out: &mut Vec<Contact>) {
    match s {
        Shape::Block { lo, hi } => {
            if (0..3).any(|d| x[d] < lo[d] || x[d] > hi[d]) {
                return;
            }
            for d in 0..3 {
                let delta = x[d] - lo[d];
                if delta < cutoff {
                    out.push(Contact {
                        r: delta,
                        ..axis_contact(d, delta)
                    });
                }
                let delta = hi[d] - x[d];
                if delta < cutoff {
                    out.push(Contact {
                        r: delta,
                        ..axis_contact(d, -delta)
                    });
                }
            }
        }
        Shape::Sphere { c, r: radius } => {
            let (del, r) = sphere_offset(x, c);
            if r > *radius || r == 0.0 {
                return;
            }
            sphere_contact(del, r, *radius, radius - r, cutoff, out);
        }
        Shape::Cylinder { ax, r: radius } => {
            let (axis, lo, hi) = (&ax.axis, &ax.lo, &ax.hi);
            let (a, b, del1, del2, r) = radial(ax, x);
            if r > *radius || x[*axis] < *lo || x[*axis] > *hi {
                return;
            }
            let delta = radius - r;
            if delta < cutoff && r > 0.0 {
                let f = 1.0 - radius / r;
                let mut del = [0.0; 3];
                del[a] = del1 * f;
                del[b] = del2 * f;
                out.push(Contact { r: delta, del });
            }
            let delta = x[*axis] - lo;
            if delta < cutoff {
                out.push(Contact {
                    r: delta,
                    ..axis_contact(*axis, delta)
                });
            }
            let delta = hi - x[*axis];
            if delta < cutoff {
                out.push(Contact {
                    r: delta,
                    ..axis_contact(*axis, -delta)
                });
            }
        }
        Shape::Plane { p, n } => {
            let dot = (x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2];
            if dot < cutoff && dot >= 0.0 {
                out.push(Contact {
                    r: dot,
                    del: [dot * n[0], dot * n[1], dot * n[2]],
                });
            }
        }
        _ => {}
    }
}

fn exterior(s: &Shape, x: V3, cutoff: f64, out: &mut Vec<Contact>) {
    match s {
        Shape::Block { lo, hi } => {
            if (0..3).any(|d| x[d] <= lo[d] - cutoff || x[d] >= hi[d] + cutoff) {
                return;
            }
            if (0..3).all(|d| x[d] > lo[d] && x[d] < hi[d]) {
                return;
            }
            let p = [0, 1, 2].map(|d| {
                if x[d] < lo[d] {
                    lo[d]
                } else if x[d] > hi[d] {
                    hi[d]
                } else {
                    x[d]
                }
            });
            let c = contact_to(x, p);
            if c.r < cutoff {
                out.push(c);
            }
        }
        Shape::Sphere { c, r: radius } => {
            let (del, r) = sphere_offset(x, c);
            if r < *radius {
                return;
            }
            sphere_contact(del, r, *radius, r - radius, cutoff, out);
        }
        Shape::Cylinder {
            ax: axial,
            r: radius,
        } => {
            let (c1, c2, lo, hi) = (&axial.c1, &axial.c2, &axial.lo, &axial.hi);
            let ax = axial.axis;
            let (a, b, del1, del2, r) = radial(axial, x);
            if r >= radius + cutoff || x[ax] <= lo - cutoff || x[ax] >= hi + cutoff {
                return;
            }
            if r < *radius && x[ax] > *lo && x[ax] < *hi {
                return;
            }
            let mut p = [0.0; 3];
            if r > *radius {
                p[a] = c1 + del1 * radius / r;
                p[b] = c2 + del2 * radius / r;
            } else {
                p[a] = x[a];
                p[b] = x[b];
            }
            p[ax] = if x[ax] < *lo {
                *lo
            } else if x[ax] > *hi {
                *hi
            } else {
                x[ax]
            };
            let c = contact_to(x, p);
            if c.r < cutoff {
                out.push(c);
            }
        }
        Shape::Plane { p, n } => {
            let dot = -((x[0] - p[0]) * n[0] + (x[1] - p[1]) * n[1] + (x[2] - p[2]) * n[2]);
            if dot < cutoff && dot >= 0.0 {
                out.push(Contact {
                    r: dot,
                    del: [-dot * n[0], -dot * n[1], -dot * n[2]],
                });
            }
        }
        _ => {}
    }
}

/// LAMMPS `Region::surface(x, cutoff)` for a region without open faces: the contacts within
/// `cutoff` of the inner (side in) or outer (side out) surface, a dynamic region's motion at
/// its last prematch undone first and the contact points rotated back after.
pub fn surface(r: &Region, x: V3, cutoff: f64, out: &mut Vec<Contact>) {
    out.clear();
    let xnear = match &r.motion {
        Some(m) => m.inverse_point(x),
        None => x,
    };
    if r.inside {
        interior(&r.shape, xnear, cutoff, out);
    } else {
        exterior(&r.shape, xnear, cutoff, out);
    }
    if let Some(m) = r.motion.as_deref().filter(|m| m.rot.is_some()) {
        for c in out.iter_mut() {
            let xs = [0, 1, 2].map(|d| xnear[d] - c.del[d]);
            let xs = forward(m, xs);
            c.del = [0, 1, 2].map(|d| x[d] - xs[d]);
        }
    }
}

/// LAMMPS `Region::forward_transform`: rotate, then displace.
fn forward(m: &Motion, x: V3) -> V3 {
    let mut x = m.rotate_point(x, 1.0);
    if m.moveflag {
        for d in 0..3 {
            x[d] += m.d[d];
        }
    }
    x
}
