//! What `fix ave/chunk` writes: the per-epoch block of its file (LAMMPS's formats: fmt's `{}` for
//! the total count, `%g` for coordinates and counts, " %g" or the user's format for values).

use super::FixAveChunk;
use crate::api::{CmdError, CmdResult};
use crate::engine::styles::compute::with_chunk;
use crate::engine::Sim;
use std::io::{Seek, SeekFrom, Write};

/// The system's text for an I/O error, without Rust's " (os error N)" (LAMMPS getsyserror).
pub(super) fn sys_error(e: &std::io::Error) -> String {
    let t = e.to_string();
    match t.find(" (os error") {
        Some(k) => t[..k].to_string(),
        None => t,
    }
}

/// fmt's `{}` of a double (the shortest repr; exponent form below 1e-4 or from 1e16).
pub fn fmt_shortest(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_nan() {
            "nan".into()
        } else if v.is_infinite() {
            if v > 0.0 { "inf" } else { "-inf" }.into()
        } else if v.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    let e = format!("{v:e}"); // shortest digits, "d.ddde±x"
    let (mant, exp) = e.split_once('e').expect("exponent");
    let exp: i32 = exp.parse().expect("exponent digits");
    if (-4..16).contains(&exp) {
        format!("{v}")
    } else {
        let sign = if exp < 0 { '-' } else { '+' };
        format!("{mant}e{sign}{:02}", exp.abs())
    }
}

impl FixAveChunk {
    pub(super) fn write(&mut self, sim: &mut Sim, step: u64) -> CmdResult {
        let n = self.nchunk;
        let nc = self.samp.norm as f64;
        let (chunk_id, coord): (Vec<i64>, Vec<Vec<f64>>) =
            with_chunk(sim, &self.idchunk.clone(), |c, _| {
                let coords = (0..c.bins.coord.len())
                    .map(|m| (0..c.ncoord).map(|k| c.coord(m, k)).collect())
                    .collect();
                (c.chunk_id.clone(), coords)
            })
            .unwrap_or_default();
        let count: f64 = self.count_total[..n].iter().sum();
        let mut out = format!("{step} {n} {}\n", fmt_shortest(count));
        let g = |x: f64| crate::format::fmt_g(x, 6);
        for m in 0..n {
            out.push_str(&format!("  {}", m + 1));
            let row = if self.compress {
                let j = chunk_id.get(m).copied().unwrap_or(0);
                out.push_str(&format!(" {j}"));
                (j - 1).max(0) as usize
            } else {
                m
            };
            for k in 0..self.ncoord {
                let x = coord
                    .get(row)
                    .and_then(|c| c.get(k))
                    .copied()
                    .unwrap_or(0.0);
                out.push_str(&format!(" {}", g(x)));
            }
            out.push_str(&format!(" {}", g(self.count_total[m] / nc)));
            for j in 0..self.nvalues() {
                let x = self.values_total[m][j] / nc;
                match &self.format {
                    None => {
                        out.push(' ');
                        out.push_str(&g(x));
                    }
                    Some(s) => out.push_str(&crate::format::apply(s, x)),
                }
            }
            out.push('\n');
        }
        let (overwrite, pos) = (self.overwrite, self.filepos);
        let Some(fp) = self.file.as_mut() else {
            return Ok(());
        };
        let werr =
            |e: std::io::Error| CmdError::new(format!("Error writing averaged chunk data: {e}"));
        if overwrite {
            fp.seek(SeekFrom::Start(pos)).map_err(werr)?;
        }
        fp.write_all(out.as_bytes()).map_err(werr)?;
        fp.flush().map_err(werr)?;
        if overwrite {
            let end = fp.stream_position().map_err(werr)?;
            fp.set_len(end).map_err(werr)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::fmt_shortest;

    #[test]
    fn shortest_like_fmt() {
        assert_eq!(fmt_shortest(160.0), "160");
        assert_eq!(fmt_shortest(80.25), "80.25");
        assert_eq!(fmt_shortest(1.0 / 3.0), "0.3333333333333333");
        assert_eq!(fmt_shortest(1e16), "1e+16");
        assert_eq!(fmt_shortest(1e-5), "1e-05");
        assert_eq!(fmt_shortest(0.0), "0");
    }
}
