//! The study's ParaView files: `ovito.dump` (every snapshot of the job, spliced after a
//! `--resume`) written again as a VTK XML time series, `paraview/ovito.pvd` with one
//! `paraview/ovito_STEP.vtu` per snapshot, in the format `dump vtk` writes
//! (engine/output/dump/vtk.rs): points x y z, the point arrays `id`, `type`, `velocity`
//! (3 components, m/s) and `concentration` (esph, the drug concentration), each snapshot's
//! time (step × dt of the tablet phase, s) in the collection and as `TIME` field data.

use crate::compare::dumpread::Snapshot;
use crate::engine::output::dump::vtk::{collection_xml, snapshot_xml, Field};
use std::path::Path;

/// The folder (in the job's) and the collection's name.
pub const DIR: &str = "paraview";
pub const PVD: &str = "ovito.pvd";

/// Write `out/paraview/ovito.pvd` and its snapshots from the dump snapshots; `dt`: the
/// tablet phase's timestep (s). Returns the number of snapshots written.
pub fn write_series(snaps: &[Snapshot], dt: f64, out: &Path) -> Result<usize, String> {
    let dir = out.join(DIR);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let mut series = Vec::new();
    for s in snaps {
        let col = |n: &str| {
            s.col(n)
                .ok_or_else(|| format!("{}: snapshot at step {} has no column {n}", s.file, s.step))
        };
        let (x, y, z) = (col("x")?, col("y")?, col("z")?);
        let (id, ty) = (col("id")?, col("type")?);
        let (vx, vy, vz) = (col("vx")?, col("vy")?, col("vz")?);
        let conc = col("c_pa")?;
        let points: Vec<[f64; 3]> = s.rows.iter().map(|r| [r[x], r[y], r[z]]).collect();
        let fields = [
            Field::Int("id", s.rows.iter().map(|r| r[id] as i64).collect()),
            Field::Int("type", s.rows.iter().map(|r| r[ty] as i64).collect()),
            Field::Vec3(
                "velocity",
                s.rows.iter().map(|r| [r[vx], r[vy], r[vz]]).collect(),
            ),
            Field::Float("concentration", s.rows.iter().map(|r| r[conc]).collect()),
        ];
        let step = u64::try_from(s.step).map_err(|_| format!("negative step {}", s.step))?;
        let time = s.time.unwrap_or(step as f64 * dt);
        let name = format!("ovito_{step}.vtu");
        let xml = snapshot_xml(false, time, step, &points, &fields);
        let path = dir.join(&name);
        std::fs::write(&path, xml).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
        series.push((time, name));
    }
    let pvd = dir.join(PVD);
    std::fs::write(&pvd, collection_xml(PVD, &series))
        .map_err(|e| format!("cannot write {}: {e}", pvd.display()))?;
    Ok(series.len())
}
