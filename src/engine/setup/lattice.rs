//! `lattice style scale [origin x y z] [orient dim i j k] [spacing dx dy dz] [a1|a2|a3 x y z]
//! [basis x y z]`: the points `create_atoms` fills regions with, and the spacings that scale
//! every `units lattice` distance (LAMMPS `Lattice`).

#![allow(clippy::needless_range_loop)]

use crate::api::{CmdError, CmdResult};
use crate::engine::system::atoms::V3;
use crate::engine::system::vec3::{cross, dot};
use crate::engine::{illegal, parse_f64, CmdEntry, Sim};
use crate::format::fmt_g;
use crate::input::boundary::CommandCtx;

#[derive(Debug, Clone)]
pub struct Lattice {
    pub style: String,
    /// Lattice constant in distance units (after the lj reduced-density conversion).
    pub scale: f64,
    pub a1: V3,
    pub a2: V3,
    pub a3: V3,
    /// Basis atoms in fractional cell coordinates.
    pub basis: Vec<V3>,
    pub origin: V3,
    /// Rows of the rotation (normalised orient vectors).
    pub orient: [V3; 3],
    pub spacing: V3,
}

impl Lattice {
    /// Lattice coordinates (cell indices + fractional basis) → box coordinates.
    pub fn to_box(&self, p: V3) -> V3 {
        let mut x1 = [0.0; 3];
        for (d, x) in x1.iter_mut().enumerate() {
            *x = (self.a1[d] * p[0] + self.a2[d] * p[1] + self.a3[d] * p[2]) * self.scale;
        }
        let sp = self.spacing;
        [
            dot(self.orient[0], x1) + sp[0] * self.origin[0],
            dot(self.orient[1], x1) + sp[1] * self.origin[1],
            dot(self.orient[2], x1) + sp[2] * self.origin[2],
        ]
    }
    /// Box coordinates → lattice coordinates (inverse of `to_box`).
    pub fn to_lattice(&self, x: V3) -> V3 {
        // inverse rotation (orthonormal rows: transpose)
        let sp = self.spacing;
        let x = [
            x[0] - sp[0] * self.origin[0],
            x[1] - sp[1] * self.origin[1],
            x[2] - sp[2] * self.origin[2],
        ];
        let mut x1 = [0.0; 3];
        for (d, v) in x1.iter_mut().enumerate() {
            *v = (self.orient[0][d] * x[0] + self.orient[1][d] * x[1] + self.orient[2][d] * x[2])
                / self.scale;
        }
        // solve [a1 a2 a3] p = x1
        let m = [
            [self.a1[0], self.a2[0], self.a3[0]],
            [self.a1[1], self.a2[1], self.a3[1]],
            [self.a1[2], self.a2[2], self.a3[2]],
        ];
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        let mut p = [0.0; 3];
        for (c, pc) in p.iter_mut().enumerate() {
            let mut mc = m;
            for r in 0..3 {
                mc[r][c] = x1[r];
            }
            let d = mc[0][0] * (mc[1][1] * mc[2][2] - mc[1][2] * mc[2][1])
                - mc[0][1] * (mc[1][0] * mc[2][2] - mc[1][2] * mc[2][0])
                + mc[0][2] * (mc[1][0] * mc[2][1] - mc[1][1] * mc[2][0]);
            *pc = d / det;
        }
        p
    }
    /// Bounding box, in lattice coordinates, of the box-coordinate block [lo, hi].
    pub fn bbox_lattice(&self, lo: V3, hi: V3) -> (V3, V3) {
        let mut mn = [f64::INFINITY; 3];
        let mut mx = [f64::NEG_INFINITY; 3];
        for c in 0..8 {
            let x = [
                if c & 1 == 0 { lo[0] } else { hi[0] },
                if c & 2 == 0 { lo[1] } else { hi[1] },
                if c & 4 == 0 { lo[2] } else { hi[2] },
            ];
            let p = self.to_lattice(x);
            for d in 0..3 {
                mn[d] = mn[d].min(p[d]);
                mx[d] = mx[d].max(p[d]);
            }
        }
        (mn, mx)
    }
}

fn basis_of(style: &str) -> Option<Vec<V3>> {
    Some(match style {
        "sc" | "sq" => vec![[0.0; 3]],
        "bcc" => vec![[0.0; 3], [0.5, 0.5, 0.5]],
        "fcc" => vec![[0.0; 3], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]],
        "hcp" => vec![
            [0.0; 3],
            [0.5, 0.5, 0.0],
            [0.5, 5.0 / 6.0, 0.5],
            [0.0, 1.0 / 3.0, 0.5],
        ],
        "sq2" | "hex" => vec![[0.0; 3], [0.5, 0.5, 0.0]],
        "diamond" => vec![
            [0.0; 3],
            [0.0, 0.5, 0.5],
            [0.5, 0.0, 0.5],
            [0.5, 0.5, 0.0],
            [0.25, 0.25, 0.25],
            [0.25, 0.75, 0.75],
            [0.75, 0.25, 0.75],
            [0.75, 0.75, 0.25],
        ],
        "custom" => vec![],
        _ => return None,
    })
}

pub const LATTICE_STYLES: &[&str] = &[
    "none", "sc", "bcc", "fcc", "hcp", "diamond", "sq", "sq2", "hex", "custom",
];

fn read3(args: &[String], i: usize, kw: &str) -> CmdResult<V3> {
    if i + 3 > args.len() {
        return Err(illegal("lattice", &format!("missing values after {kw}")));
    }
    Ok([
        parse_f64(&args[i])?,
        parse_f64(&args[i + 1])?,
        parse_f64(&args[i + 2])?,
    ])
}

pub fn cmd_lattice(sim: &mut Sim, args: &[String], _ctx: &mut CommandCtx) -> CmdResult {
    if args.len() < 2 {
        return Err(illegal("lattice", "expected style and scale"));
    }
    let style = args[0].as_str();
    if !LATTICE_STYLES.contains(&style) {
        let e = CmdError::at(format!("Unknown lattice keyword: {style}"), style);
        return Err(
            match crate::api::suggest(style, LATTICE_STYLES.iter().copied()) {
                Some(s) => e.hint(format!("did you mean '{s}'?")),
                None => e,
            },
        );
    }
    let scale_in = parse_f64(&args[1])?;
    if scale_in <= 0.0 {
        return Err(CmdError::at(
            "Illegal lattice command: scale must be > 0",
            &args[1],
        ));
    }
    if style == "none" {
        if args.len() > 2 {
            return Err(illegal("lattice", "none takes no keywords"));
        }
        sim.lattice = None;
        sim.domain.xlattice = scale_in;
        sim.domain.ylattice = scale_in;
        sim.domain.zlattice = scale_in;
        sim.domain.lattice_defined = true;
        return Ok(());
    }
    let dim = sim.domain.dimension;
    if matches!(style, "sq" | "sq2" | "hex") && dim != 2 {
        return Err(CmdError::new(
            "Lattice style incompatible with simulation dimension",
        ));
    }
    if matches!(style, "sc" | "bcc" | "fcc" | "hcp" | "diamond") && dim != 3 {
        return Err(CmdError::new(
            "Lattice style incompatible with simulation dimension",
        ));
    }
    let mut lat = Lattice {
        style: style.to_string(),
        scale: scale_in,
        a1: [1.0, 0.0, 0.0],
        a2: [0.0, 1.0, 0.0],
        a3: [0.0, 0.0, 1.0],
        basis: basis_of(style).unwrap_or_default(),
        origin: [0.0; 3],
        orient: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        spacing: [0.0; 3],
    };
    match style {
        "hex" => lat.a2[1] = 3f64.sqrt(),
        "hcp" => {
            lat.a2[1] = 3f64.sqrt();
            lat.a3[2] = (8.0f64 / 3.0).sqrt();
        }
        _ => {}
    }
    let mut orient_int = [[1i64, 0, 0], [0, 1, 0], [0, 0, 1]];
    let mut spacing_user: Option<V3> = None;
    let mut i = 2;
    while i < args.len() {
        let kw = args[i].as_str();
        match kw {
            "origin" => {
                let o = read3(args, i + 1, kw)?;
                if o.iter().any(|v| !(0.0..1.0).contains(v)) {
                    return Err(illegal("lattice", "origin values must be >= 0.0 and < 1.0"));
                }
                lat.origin = o;
                i += 4;
            }
            "orient" => {
                if i + 5 > args.len() {
                    return Err(illegal("lattice", "missing orient values"));
                }
                let d = match args[i + 1].as_str() {
                    "x" => 0,
                    "y" => 1,
                    "z" => 2,
                    w => return Err(CmdError::at(format!("Illegal lattice orient dim {w}"), w)),
                };
                for k in 0..3 {
                    orient_int[d][k] = crate::engine::parse_i64(&args[i + 2 + k])?;
                }
                i += 5;
            }
            "spacing" => {
                spacing_user = Some(read3(args, i + 1, kw)?);
                i += 4;
            }
            "a1" | "a2" | "a3" => {
                if style != "custom" {
                    return Err(CmdError::at(
                        "Invalid option in lattice command for non-custom style",
                        kw,
                    ));
                }
                let v = read3(args, i + 1, kw)?;
                match kw {
                    "a1" => lat.a1 = v,
                    "a2" => lat.a2 = v,
                    _ => lat.a3 = v,
                }
                i += 4;
            }
            "basis" => {
                if style != "custom" {
                    return Err(CmdError::at(
                        "Invalid option in lattice command for non-custom style",
                        kw,
                    ));
                }
                let v = read3(args, i + 1, kw)?;
                if v.iter().any(|x| !(0.0..1.0).contains(x)) {
                    return Err(illegal("lattice", "basis values must be >= 0.0 and < 1.0"));
                }
                lat.basis.push(v);
                i += 4;
            }
            "triclinic/general" => {
                return Err(CmdError::at(
                    "lattice triclinic/general is not supported by dmp",
                    kw,
                ));
            }
            _ => return Err(CmdError::at(format!("Unknown lattice keyword: {kw}"), kw)),
        }
    }
    if lat.basis.is_empty() {
        return Err(CmdError::new("No basis atoms in lattice"));
    }
    // orient: orthogonal, right-handed
    let o: Vec<V3> = orient_int
        .iter()
        .map(|r| [r[0] as f64, r[1] as f64, r[2] as f64])
        .collect();
    if dot(o[0], o[1]).abs() > 0.0 || dot(o[1], o[2]).abs() > 0.0 || dot(o[0], o[2]).abs() > 0.0 {
        return Err(CmdError::new("Lattice orient vectors are not orthogonal"));
    }
    if dot(cross(o[0], o[1]), o[2]) <= 0.0 {
        return Err(CmdError::new("Lattice orient vectors are not right-handed"));
    }
    for (d, r) in o.iter().enumerate() {
        let n = dot(*r, *r).sqrt();
        lat.orient[d] = [r[0] / n, r[1] / n, r[2] / n];
    }
    if dim == 2 && (lat.a1[2] != 0.0 || lat.a2[2] != 0.0 || lat.a3[0] != 0.0 || lat.a3[1] != 0.0) {
        return Err(CmdError::new(
            "Lattice settings are not compatible with 2d simulation",
        ));
    }
    if sim.units.name == "lj" {
        let vol = if dim == 2 {
            (lat.a1[0] * lat.a2[1] - lat.a1[1] * lat.a2[0]).abs()
        } else {
            dot(lat.a1, cross(lat.a2, lat.a3)).abs()
        };
        lat.scale = (lat.basis.len() as f64 / vol / scale_in).powf(1.0 / dim as f64);
    }
    lat.spacing = match spacing_user {
        Some(s) => [s[0] * lat.scale, s[1] * lat.scale, s[2] * lat.scale],
        None => {
            let keep = lat.origin;
            lat.origin = [0.0; 3];
            let mut mn = [f64::INFINITY; 3];
            let mut mx = [f64::NEG_INFINITY; 3];
            for c in 0..8 {
                let p = [(c & 1) as f64, ((c >> 1) & 1) as f64, ((c >> 2) & 1) as f64];
                let x = lat.to_box(p);
                for d in 0..3 {
                    mn[d] = mn[d].min(x[d]);
                    mx[d] = mx[d].max(x[d]);
                }
            }
            lat.origin = keep;
            [mx[0] - mn[0], mx[1] - mn[1], mx[2] - mn[2]]
        }
    };
    sim.domain.xlattice = lat.spacing[0];
    sim.domain.ylattice = lat.spacing[1];
    sim.domain.zlattice = lat.spacing[2];
    sim.domain.lattice_defined = true;
    sim.print(&format!(
        "Lattice spacing in x,y,z = {} {} {}\n",
        fmt_g(lat.spacing[0], 8),
        fmt_g(lat.spacing[1], 8),
        fmt_g(lat.spacing[2], 8)
    ));
    sim.lattice = Some(lat);
    Ok(())
}

pub static COMMANDS: &[CmdEntry] = &[CmdEntry {
    name: "lattice",
    run: cmd_lattice,
    doc:
        "none/sc/bcc/fcc/hcp/diamond/sq/sq2/hex/custom scale [origin|orient|spacing|a1 a2 a3|basis]",
}];
