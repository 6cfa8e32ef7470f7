//! `dump ID group vtk N file attrs…`: LAMMPS's VTK-package syntax (the attribute list of
//! `dump custom`), written natively as VTK XML so ParaView opens a run directly.
//!
//! - `file.vtu` (UnstructuredGrid, one vertex cell per atom) or `file.vtp` (PolyData, one
//!   vertex per atom): one file per snapshot, `*` in the name replaced by the step, or
//!   `_STEP` put before the extension when there is no `*`;
//! - `file.pvd`: the snapshots are `file_STEP.vtu`, and `file.pvd` itself is the collection;
//! - beside every series a `.pvd` collection (`out_*.vtu` → `out.pvd`) lists each snapshot
//!   with its time (`timestep` = the simulation time, in the deck's units), rewritten after
//!   each snapshot so it is always complete.
//!
//! Points are the unwrapped-as-stored positions x y z; every other attribute is a point-data
//! array named by its keyword (`id`, `type` and other integer attributes as Int64, the rest
//! Float64), base64-encoded binary with a UInt64 header, little-endian. Each file also
//! carries its `TIME` and `CYCLE` (step) as field data. `dump_modify` thresholds, sort and
//! `colname` apply as in `dump custom`.

use super::snapshot::select;
use super::Dump;
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::atom_prop_is_int;
use crate::engine::Sim;
use std::fmt::Write as _;

/// The extensions a vtk dump takes.
pub(super) fn check_file(file: &str) -> CmdResult {
    let base = file.strip_suffix(".gz").unwrap_or(file);
    if base.len() != file.len() {
        return Err(CmdError::at("dump vtk files cannot be gzipped", file));
    }
    if [".vtu", ".vtp", ".pvd"].iter().any(|e| file.ends_with(e)) {
        Ok(())
    } else {
        Err(CmdError::at(
            format!("dump vtk file {file}: expected a .vtu, .vtp or .pvd file name"),
            file,
        ))
    }
}

/// (snapshot file at `step`, the collection file).
fn names(file: &str, step: u64) -> (String, String) {
    let (stem, ext) = match file.rsplit_once('.') {
        Some((s, "pvd")) => (s.to_string(), "vtu"),
        Some((s, e)) => (s.to_string(), if e == "vtp" { "vtp" } else { "vtu" }),
        None => (file.to_string(), "vtu"),
    };
    let snap = if stem.contains('*') {
        format!("{}.{ext}", stem.replacen('*', &step.to_string(), 1))
    } else {
        format!("{stem}_{step}.{ext}")
    };
    let pvd_stem = stem.replacen('*', "", 1);
    let pvd_stem = pvd_stem.trim_end_matches(['_', '.', '-']);
    let pvd_stem = if pvd_stem.is_empty() || pvd_stem.ends_with('/') {
        format!("{pvd_stem}dump")
    } else {
        pvd_stem.to_string()
    };
    (snap, format!("{pvd_stem}.pvd"))
}

fn b64(bytes: &[u8]) -> String {
    const T: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut s = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for c in bytes.chunks(3) {
        let n = (u32::from(c[0]) << 16)
            | (u32::from(*c.get(1).unwrap_or(&0)) << 8)
            | u32::from(*c.get(2).unwrap_or(&0));
        for k in 0..4 {
            if k <= c.len() {
                s.push(T[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                s.push('=');
            }
        }
    }
    s
}

/// A `binary` DataArray body: base64 of (UInt64 byte count, data).
fn binary(data: &[u8]) -> String {
    let mut b = (data.len() as u64).to_le_bytes().to_vec();
    b.extend_from_slice(data);
    b64(&b)
}

fn f64s(v: impl Iterator<Item = f64>) -> Vec<u8> {
    v.flat_map(f64::to_le_bytes).collect()
}
fn i64s(v: impl Iterator<Item = i64>) -> Vec<u8> {
    v.flat_map(i64::to_le_bytes).collect()
}

fn array(xml: &mut String, ty: &str, name: &str, ncomp: usize, data: &[u8]) {
    let _ = writeln!(
        xml,
        "        <DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{ncomp}\" format=\"binary\">\n          {}\n        </DataArray>",
        binary(data)
    );
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// One point-data array of a snapshot.
pub enum Field<'a> {
    Int(&'a str, Vec<i64>),
    Float(&'a str, Vec<f64>),
    /// A 3-component vector per point (ParaView colours by its magnitude, draws glyphs).
    Vec3(&'a str, Vec<[f64; 3]>),
}

/// The VTK XML of one snapshot: `poly` PolyData (.vtp), else UnstructuredGrid (.vtu); one
/// vertex per point, `TIME` and `CYCLE` as field data.
pub fn snapshot_xml(
    poly: bool,
    time: f64,
    step: u64,
    points: &[[f64; 3]],
    fields: &[Field],
) -> String {
    let n = points.len();
    let mut xml = String::with_capacity(64 * n + 1024);
    let (kind, cells) = if poly {
        ("PolyData", format!("NumberOfVerts=\"{n}\""))
    } else {
        ("UnstructuredGrid", format!("NumberOfCells=\"{n}\""))
    };
    let _ = writeln!(
        xml,
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"{kind}\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n  <{kind}>\n    <FieldData>\n      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" format=\"ascii\">{time:e}</DataArray>\n      <DataArray type=\"Int64\" Name=\"CYCLE\" NumberOfTuples=\"1\" format=\"ascii\">{step}</DataArray>\n    </FieldData>\n    <Piece NumberOfPoints=\"{n}\" {cells}>\n      <PointData>",
    );
    for f in fields {
        match f {
            Field::Int(name, v) => array(
                &mut xml,
                "Int64",
                &xml_escape(name),
                1,
                &i64s(v.iter().copied()),
            ),
            Field::Float(name, v) => array(
                &mut xml,
                "Float64",
                &xml_escape(name),
                1,
                &f64s(v.iter().copied()),
            ),
            Field::Vec3(name, v) => array(
                &mut xml,
                "Float64",
                &xml_escape(name),
                3,
                &f64s(v.iter().flatten().copied()),
            ),
        }
    }
    xml.push_str("      </PointData>\n      <Points>\n");
    let pts = f64s(points.iter().flatten().copied());
    array(&mut xml, "Float64", "Points", 3, &pts);
    xml.push_str(if poly {
        "      </Points>\n      <Verts>\n"
    } else {
        "      </Points>\n      <Cells>\n"
    });
    array(&mut xml, "Int64", "connectivity", 1, &i64s(0..n as i64));
    array(&mut xml, "Int64", "offsets", 1, &i64s(1..=n as i64));
    if poly {
        xml.push_str("      </Verts>\n");
    } else {
        // VTK_VERTEX = 1
        array(&mut xml, "UInt8", "types", 1, &vec![1u8; n]);
        xml.push_str("      </Cells>\n");
    }
    let _ = writeln!(xml, "    </Piece>\n  </{kind}>\n</VTKFile>");
    xml
}

/// The `.pvd` collection at `pvd` of the snapshots (time, file), each file named relative to
/// the collection's folder.
pub fn collection_xml(pvd: &str, series: &[(f64, String)]) -> String {
    let rel = |f: &str| -> String {
        let dir = std::path::Path::new(pvd).parent();
        match dir.filter(|p| !p.as_os_str().is_empty()) {
            Some(p) => std::path::Path::new(f)
                .strip_prefix(p)
                .map(|r| r.display().to_string())
                .unwrap_or_else(|_| f.to_string()),
            None => f.to_string(),
        }
    };
    let mut c = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
    );
    for (t, f) in series {
        let _ = writeln!(
            c,
            "    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{}\"/>",
            xml_escape(&rel(f))
        );
    }
    c.push_str("  </Collection>\n</VTKFile>\n");
    c
}

/// Write the snapshot of the current step and rewrite the collection.
pub(super) fn write(sim: &mut Sim, d: &mut Dump) -> CmdResult {
    let (cols, vals, sel) = select(sim, d)?;
    let (snap, pvd) = names(&d.file, sim.ntimestep);
    let time = sim.time();
    let mut fields = Vec::new();
    for (k, kw) in cols.iter().enumerate() {
        if matches!(kw.as_str(), "x" | "y" | "z") || cols[..k].contains(kw) {
            continue;
        }
        let name = d.colname.get(k).and_then(|c| c.as_deref()).unwrap_or(kw);
        if atom_prop_is_int(kw) || kw == "element" {
            fields.push(Field::Int(
                name,
                sel.iter().map(|&i| vals[k][i] as i64).collect(),
            ));
        } else {
            fields.push(Field::Float(
                name,
                sel.iter().map(|&i| vals[k][i]).collect(),
            ));
        }
    }
    let points: Vec<[f64; 3]> = sel.iter().map(|&i| sim.atoms.x[i]).collect();
    let xml = snapshot_xml(
        snap.ends_with(".vtp"),
        time,
        sim.ntimestep,
        &points,
        &fields,
    );
    let io = |f: &str, e: std::io::Error| CmdError::new(format!("Cannot write dump file {f}: {e}"));
    std::fs::write(&snap, &xml).map_err(|e| io(&snap, e))?;
    // the collection: every snapshot so far
    if d.vtk_series.last().map(|s| &s.1) != Some(&snap) {
        d.vtk_series.push((time, snap.clone()));
    }
    std::fs::write(&pvd, collection_xml(&pvd, &d.vtk_series)).map_err(|e| io(&pvd, e))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn file_names() {
        assert_eq!(
            names("out.pvd", 20),
            ("out_20.vtu".into(), "out.pvd".into())
        );
        assert_eq!(
            names("a/d_*.vtp", 5),
            ("a/d_5.vtp".into(), "a/d.pvd".into())
        );
        assert_eq!(
            names("flow.vtu", 0),
            ("flow_0.vtu".into(), "flow.pvd".into())
        );
        assert_eq!(names("*.vtu", 3), ("3.vtu".into(), "dump.pvd".into()));
        assert!(check_file("x.dump").is_err());
        assert!(check_file("x.vtu").is_ok());
    }
    #[test]
    fn base64() {
        assert_eq!(b64(b""), "");
        assert_eq!(b64(b"f"), "Zg==");
        assert_eq!(b64(b"fo"), "Zm8=");
        assert_eq!(b64(b"foo"), "Zm9v");
        assert_eq!(b64(b"foobar"), "Zm9vYmFy");
    }
}
