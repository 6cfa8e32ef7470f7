//! The one message for a style dmp does not have, shared by `dmp run` (the style registries:
//! fix, compute, pair, bond, dump, region, atom) and `dmp check`, so both say the same: a
//! LAMMPS style dmp lacks is said to be one, with the way to run the deck on LAMMPS and no
//! misleading "did you mean" (`fix nvt` is no typo of `nve`); any other word gets LAMMPS's
//! `Unrecognized … style` and the nearest supported name, or where to find the list.

use crate::api::CmdError;

/// LAMMPS styles dmp does not implement, per kind (the word of the command that names them).
/// A style that dmp has is never reported from here (the registries are asked first).
pub const LAMMPS_ONLY: &[(&str, &[&str])] = &[
    (
        "fix",
        &[
            "nvt",
            "npt",
            "nph",
            "langevin",
            "temp/berendsen",
            "temp/rescale",
            "temp/csvr",
            "rigid",
            "rigid/small",
            "rigid/nve",
            "rigid/nvt",
            "shake",
            "rattle",
            "deform",
            "wall/lj93",
            "wall/reflect",
            "wall/region",
            "ave/chunk",
            "ave/histo",
            "ave/correlate",
            "efield",
            "heat",
            "nve/limit",
            "nve/sphere",
            "recenter",
            "smd",
            "sph/sdpd",
            "press/berendsen",
            "bond/create",
            "bond/swap",
            "dt/reset",
        ],
    ),
    (
        "compute",
        &[
            "msd",
            "rdf",
            "chunk/atom",
            "stress/atom",
            "cluster/atom",
            "coord/atom",
            "centro/atom",
            "displace/atom",
            "vacf",
            "erotate/sphere",
            "temp/partial",
        ],
    ),
    (
        "pair_style",
        &[
            "lj/cut",
            "lj/cut/coul/long",
            "lj/cut/coul/cut",
            "eam",
            "eam/alloy",
            "tersoff",
            "sw",
            "dpd",
            "dpd/tstat",
            "morse",
            "buck",
            "born",
            "gauss",
            "table",
            "granular",
            "gran/hooke",
            "sdpd/taitwater/isothermal",
            "yukawa",
            "coul/cut",
            "lj/smooth/linear",
            "lj96/cut",
            "mie/cut",
            "lj/cut/soft",
        ],
    ),
    (
        "bond_style",
        &[
            "fene",
            "fene/expand",
            "morse",
            "class2",
            "quartic",
            "table",
            "harmonic/shift",
            "harmonic/shift/cut",
            "gromos",
            "nonlinear",
            "bpm/spring",
            "bpm/rotational",
            "mm3",
            "oxdna/fene",
            "special",
            "gaussian",
        ],
    ),
    (
        "dump",
        &[
            "xyz",
            "image",
            "movie",
            "local",
            "cfg",
            "netcdf",
            "h5md",
            "yaml",
            "atom/adios",
        ],
    ),
    (
        "atom_style",
        &["charge", "sphere", "ellipsoid", "body", "dpd"],
    ),
    ("region", &["prism", "ellipsoid"]),
];

/// Whether `name` is a LAMMPS style of `kind` (`fix`, `compute`, `pair_style`, `bond_style`,
/// `dump`, `atom_style`, `region`) that dmp does not implement.
pub fn is_lammps_only(kind: &str, name: &str) -> bool {
    LAMMPS_ONLY
        .iter()
        .any(|(k, names)| *k == kind && names.contains(&name))
}

/// LAMMPS's word for the kind in its messages (`Unrecognized pair style …`).
fn noun(kind: &str) -> &str {
    kind.strip_suffix("_style").unwrap_or(kind)
}

/// The error for `style`, which is not among `supported` (the styles of `kind` dmp has).
pub fn unsupported_style<'a>(
    kind: &str,
    style: &str,
    supported: impl IntoIterator<Item = &'a str>,
) -> CmdError {
    let n = noun(kind);
    if kind == "region" && style == "prism" {
        // a tilted region is a triclinic box's shape: say why, not only that it is missing
        return CmdError::at(
            "region prism: triclinic (tilted) boxes and regions are not supported by dmp; it runs orthogonal boxes only",
            style,
        )
        .hint(
            "`dmp run --engine lammps` runs the deck on LAMMPS (scripts/install-lammps installs it)",
        );
    }
    if is_lammps_only(kind, style) {
        return CmdError::at(
            format!("{n} style '{style}' exists in LAMMPS but is not supported by dmp"),
            style,
        )
        .hint(
            "`dmp run --engine lammps` runs the deck on LAMMPS (scripts/install-lammps installs it)",
        );
    }
    let e = CmdError::at(format!("Unrecognized {n} style '{style}'"), style);
    match crate::api::suggest(style, supported) {
        Some(s) => e.hint(format!("did you mean '{s}'?")),
        None => e.hint(format!("`dmp styles` lists the {n} styles dmp supports")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn lammps_styles_and_typos() {
        let e = unsupported_style("fix", "nvt", ["nve", "sph"]).to_string();
        assert!(e.contains("fix style 'nvt' exists in LAMMPS"), "{e}");
        assert!(!e.contains("nve"), "{e}");
        let e = unsupported_style("pair_style", "sph/taitwatr", ["sph/taitwater"]).to_string();
        assert!(
            e.contains("Unrecognized pair style 'sph/taitwatr'")
                && e.contains("did you mean 'sph/taitwater'?"),
            "{e}"
        );
        let e = unsupported_style("compute", "zzz", ["ke/atom"]).to_string();
        assert!(e.contains("`dmp styles` lists the compute styles"), "{e}");
    }
}
