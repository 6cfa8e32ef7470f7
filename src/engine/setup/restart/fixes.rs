//! The fix sections of a restart file (LAMMPS Modify::write_restart / ReadRestart): each
//! fix's global state (id, style, byte count, bytes), then the fixes with per-atom state
//! (id, style, values per atom), in the fix list's order. The per-atom values themselves
//! follow each atom's own fields in its record (records.rs).

use crate::engine::styles::fix::api::Fix;
use crate::engine::system::restart_io::{RestartReader, RestartWriter};
use crate::engine::Sim;

/// Global fix state as read: (id, style, the doubles of its bytes).
pub type Global = Vec<(String, String, Vec<f64>)>;

/// Write both sections; returns the fixes whose per-atom values each record carries.
pub fn write<'a>(w: &mut RestartWriter, sim: &'a Sim) -> Vec<&'a dyn Fix> {
    let global: Vec<(&dyn Fix, Vec<f64>)> = sim
        .fixes
        .iter()
        .flatten()
        .filter_map(|f| Some((f.as_ref(), f.restart_global()?)))
        .collect();
    w.int(global.len() as i32);
    for (f, v) in &global {
        w.string(f.id());
        w.string(f.style());
        w.int(8 * v.len() as i32);
        w.doubles(v);
    }
    let peratom: Vec<&dyn Fix> = sim
        .fixes
        .iter()
        .flatten()
        .map(|f| f.as_ref())
        .filter(|f| f.restart_peratom_size() > 0)
        .collect();
    w.int(peratom.len() as i32);
    for f in &peratom {
        w.string(f.id());
        w.string(f.style());
        // LAMMPS maxsize_restart: the values and their leading count
        w.int(f.restart_peratom_size() as i32 + 1);
    }
    peratom
}

/// Read both sections: the global states and the (id, style) of the per-atom ones.
pub fn read(r: &mut RestartReader) -> Result<(Global, Vec<(String, String)>), String> {
    let mut global = Vec::new();
    let nglobal = r.count(8, "fix")?;
    for _ in 0..nglobal {
        let id = r.string()?;
        let style = r.string()?;
        let n = r.count(1, "fix data")?;
        let state = r
            .bytes(n)?
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
            .collect();
        global.push((id, style, state));
    }
    let mut peratom = Vec::new();
    let nperatom = r.count(8, "per-atom fix")?;
    for _ in 0..nperatom {
        let id = r.string()?;
        let style = r.string()?;
        r.int()?;
        peratom.push((id, style));
    }
    Ok((global, peratom))
}
