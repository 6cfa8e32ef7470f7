//! The LAMMPS data-file format (spec §10.1) shared by `read_data` (read_data.rs) and
//! `write_data` (write_data.rs): the Atoms-section columns of each atom style and the number
//! forms LAMMPS 22 Jul 2025 writes, so each program reads the other's files.

use crate::engine::Sim;

/// One column of the Atoms section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Col {
    Id,
    Type,
    X,
    Y,
    Z,
    Rho,
    Esph,
    Cv,
    Mol,
}

/// Atoms-section columns of the current atom style (without image flags).
pub fn atom_columns(sim: &Sim) -> Vec<Col> {
    use Col::*;
    let st = &sim.atoms.style;
    let one = |s: &str| -> Vec<Col> {
        match s {
            "sph" => vec![Id, Type, Rho, Esph, Cv, X, Y, Z],
            "bond" | "molecular" | "angle" | "full" => vec![Id, Mol, Type, X, Y, Z],
            _ => vec![Id, Type, X, Y, Z],
        }
    };
    if st.name == "hybrid" {
        let mut c = vec![Id, Type, X, Y, Z];
        for s in &st.substyles {
            match s.as_str() {
                "sph" => c.extend([Rho, Esph, Cv]),
                "bond" | "molecular" | "angle" | "full" => c.push(Mol),
                _ => {}
            }
        }
        c
    } else {
        one(&st.name)
    }
}

/// The atom style as data files name it (`atomic` when none was set).
pub(super) fn style_name(sim: &Sim) -> &str {
    if sim.atoms.style.name.is_empty() {
        "atomic"
    } else {
        &sim.atoms.style.name
    }
}

/// Shortest round-trip form as `fmt`'s `{}` prints a double (exponent outside 1e-5..1e16).
pub fn fmt_shortest(v: f64) -> String {
    if v == 0.0 {
        return if v.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    if !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let e = format!("{v:e}");
    let (mant, exp) = e.split_once('e').unwrap_or((&e, "0"));
    let exp: i32 = exp.parse().unwrap_or(0);
    if (-4..16).contains(&exp) {
        format!("{v}")
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", exp.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_shortest;

    #[test]
    fn shortest_like_fmt() {
        assert_eq!(fmt_shortest(0.30000000000000004), "0.30000000000000004");
        assert_eq!(fmt_shortest(1.0), "1");
        assert_eq!(fmt_shortest(-0.05), "-0.05");
        assert_eq!(fmt_shortest(1e-5), "1e-05");
        assert_eq!(fmt_shortest(1e20), "1e+20");
        assert_eq!(fmt_shortest(0.0001), "0.0001");
    }
}
