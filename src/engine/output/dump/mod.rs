//! Dumps: `dump ID group atom|custom N file kw...`, `dump_modify`, `undump`, `write_dump`.
//! This file owns the dump state (`Dump`, its file handling) and the run hooks (`setup`,
//! `step`); the commands live in `create.rs` (dump, undump, write_dump) and `modify.rs`
//! (dump_modify), the snapshot text in `snapshot.rs`.
//!
//! Text snapshots in LAMMPS's layout (ITEM: TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS),
//! `*` in the file name → one file per snapshot (`dump_modify pad`), `.gz` → gzip. Every
//! snapshot is written completely and flushed, so files stay valid if a run stops later.

mod create;
mod modify;
mod snapshot;
pub mod vtk;

use crate::api::{CmdError, CmdResult};
use crate::engine::{CmdEntry, Sim};
use crate::input::expr::Cmp;
use snapshot::snapshot;
use std::io::{BufWriter, Write};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DumpStyle {
    Atom,
    Custom,
    /// VTK XML files (vtk.rs), with the custom attribute list.
    Vtk,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sort {
    Off,
    Id,
    /// Column index (0-based), descending if true.
    Col(usize, bool),
}

#[derive(Debug, Clone)]
struct Thresh {
    key: String,
    op: Cmp,
    value: f64,
}

pub struct Dump {
    pub id: String,
    pub group: String,
    pub groupbit: u32,
    pub style: DumpStyle,
    pub every: u64,
    pub file: String,
    pub multifile: bool,
    pub gz: bool,
    /// Custom keywords (for atom style: derived from scale/image at write time).
    pub keywords: Vec<String>,
    pub sort: Sort,
    pub first: bool,
    pub append: bool,
    pub pad: usize,
    thresh: Vec<Thresh>,
    pub colname: Vec<Option<String>>,
    pub element: Vec<String>,
    pub scale: bool,
    pub image: bool,
    pub units: bool,
    pub time: bool,
    pub format_line: Option<String>,
    pub format_int: Option<String>,
    pub format_float: Option<String>,
    pub format_col: Vec<Option<String>>,
    writer: Option<Box<dyn Write + Send>>,
    pub last_written: Option<u64>,
    units_written: bool,
    pub snapshots: u64,
    /// vtk: (time, file) of every snapshot written, for the `.pvd` collection.
    pub vtk_series: Vec<(f64, String)>,
}

impl Dump {
    pub fn flush(&mut self) {
        if let Some(w) = self.writer.as_mut() {
            let _ = w.flush();
        }
    }
    /// `reset_timestep`: the next-write step must be recomputed.
    pub fn reset_timestep(&mut self) {
        self.last_written = None;
    }

    /// Column keywords as written (atom style derives them from scale/image).
    fn columns(&self) -> Vec<String> {
        match self.style {
            DumpStyle::Custom | DumpStyle::Vtk => self.keywords.clone(),
            DumpStyle::Atom => {
                let mut v: Vec<String> = if self.scale {
                    ["id", "type", "xs", "ys", "zs"]
                } else {
                    ["id", "type", "x", "y", "z"]
                }
                .iter()
                .map(|s| s.to_string())
                .collect();
                if self.image {
                    v.extend(["ix", "iy", "iz"].iter().map(|s| s.to_string()));
                }
                v
            }
        }
    }

    fn file_name(&self, step: u64) -> String {
        if !self.multifile {
            return self.file.clone();
        }
        let s = if self.pad > 0 {
            format!("{:0width$}", step, width = self.pad)
        } else {
            step.to_string()
        };
        self.file.replacen('*', &s, 1)
    }

    fn open(&mut self, step: u64) -> CmdResult {
        let name = self.file_name(step);
        // gzip: each snapshot is its own complete gzip member appended to the file
        let append = (self.append || (self.gz && self.snapshots > 0)) && !self.multifile;
        let f = crate::output::create_file(&name, append)
            .map_err(|e| CmdError::new(format!("Cannot open dump file {name}: {e}")))?;
        self.writer = Some(if self.gz {
            Box::new(flate2::write::GzEncoder::new(
                BufWriter::new(f),
                flate2::Compression::default(),
            ))
        } else {
            Box::new(BufWriter::new(f))
        });
        if self.multifile {
            self.units_written = false;
        }
        Ok(())
    }

    /// Close the current file (multifile snapshots; gzip trailer).
    fn close(&mut self) {
        if let Some(mut w) = self.writer.take() {
            let _ = w.flush();
        }
    }
}

impl Drop for Dump {
    fn drop(&mut self) {
        self.close();
    }
}

/// Write one snapshot of dump k now.
fn write_one(sim: &mut Sim, k: usize) -> CmdResult {
    let mut d = sim.dumps.remove(k);
    let r = (|| -> CmdResult {
        if d.style == DumpStyle::Vtk {
            return vtk::write(sim, &mut d);
        }
        let text = snapshot(sim, &mut d)?;
        if d.multifile || d.gz || d.writer.is_none() {
            d.close();
            d.open(sim.ntimestep)?;
            if d.multifile {
                d.units_written = false;
            }
        }
        let w = d.writer.as_mut().expect("dump writer");
        let io =
            |e: std::io::Error| CmdError::new(format!("Error writing dump file {}: {e}", d.file));
        w.write_all(text.as_bytes()).map_err(io)?;
        w.flush().map_err(io)?;
        Ok(())
    })();
    if r.is_ok() {
        if d.multifile || d.gz {
            d.close();
        }
        d.last_written = Some(sim.ntimestep);
        d.snapshots += 1;
    }
    sim.dumps.insert(k, d);
    r
}

/// Run setup: write dumps due at the current step.
pub fn setup(sim: &mut Sim) -> CmdResult {
    for k in 0..sim.dumps.len() {
        let d = &sim.dumps[k];
        let s = sim.ntimestep;
        let due =
            (d.every > 0 && s.is_multiple_of(d.every)) || (d.first && d.last_written.is_none());
        if due && d.last_written != Some(s) {
            write_one(sim, k)?;
        }
    }
    Ok(())
}

/// After a step: write dumps due at this step.
pub fn step(sim: &mut Sim) -> CmdResult {
    let s = sim.ntimestep;
    for k in 0..sim.dumps.len() {
        let d = &sim.dumps[k];
        if d.every > 0 && s.is_multiple_of(d.every) && d.last_written != Some(s) {
            write_one(sim, k)?;
        }
    }
    Ok(())
}

pub static STYLES: &[(&str, &str)] = &[
    (
        "atom",
        "id type xs ys zs (scaled; dump_modify scale no / image yes)",
    ),
    (
        "custom",
        "any per-atom keywords, c_ID, c_ID[i], f_ID, f_ID[i], v_name",
    ),
    (
        "vtk",
        "VTK XML for ParaView: file.vtu|.vtp|.pvd + custom attributes; one file a snapshot and a .pvd time series",
    ),
];

pub static COMMANDS: &[CmdEntry] = &[
    CmdEntry { name: "dump", run: create::cmd_dump, doc: "dump ID group atom|custom|vtk N file [keywords]" },
    CmdEntry { name: "undump", run: create::cmd_undump, doc: "undump ID" },
    CmdEntry {
        name: "dump_modify",
        run: modify::cmd_dump_modify,
        doc: "dump_modify ID sort|first|every|format|append|pad|thresh|colname|element|scale|image|units|time",
    },
    CmdEntry { name: "write_dump", run: create::cmd_write_dump, doc: "write_dump group atom|custom file [keywords] [modify ...]" },
];
