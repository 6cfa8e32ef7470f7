//! Byte-level reading and writing of LAMMPS binary restart files (little-endian, as every
//! LAMMPS build on x86/ARM writes them): a growing buffer for writers and a bounds-checked
//! cursor for readers. Styles use these for their force-field sections; the restart commands
//! use them for the header, groups and per-atom records. Every length read from a file is
//! checked against the bytes left before anything is allocated, so a corrupt file gives an
//! error, never a panic or a huge allocation.

/// A restart file being written, in memory (written to disk in one go).
#[derive(Default)]
pub struct RestartWriter {
    pub buf: Vec<u8>,
}

impl RestartWriter {
    pub fn int(&mut self, v: i32) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn bigint(&mut self, v: i64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn double(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn doubles(&mut self, v: &[f64]) {
        for &x in v {
            self.double(x);
        }
    }
    /// A C string with its terminating NUL, preceded by its length (NUL included).
    pub fn string(&mut self, s: &str) {
        self.int(s.len() as i32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }
}

/// A cursor over a restart file's bytes. Errors are plain text; the caller adds the file name.
pub struct RestartReader<'a> {
    data: &'a [u8],
    pub pos: usize,
}

impl<'a> RestartReader<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        RestartReader { data, pos: 0 }
    }
    pub fn remaining(&self) -> usize {
        self.data.len() - self.pos
    }
    pub fn bytes(&mut self, n: usize) -> Result<&'a [u8], String> {
        if n > self.remaining() {
            return Err(format!(
                "file is truncated: needed {n} more bytes at offset {}, {} left",
                self.pos,
                self.remaining()
            ));
        }
        let s = &self.data[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn arr<const N: usize>(&mut self) -> Result<[u8; N], String> {
        let b = self.bytes(N)?;
        let mut a = [0u8; N];
        a.copy_from_slice(b);
        Ok(a)
    }
    pub fn int(&mut self) -> Result<i32, String> {
        Ok(i32::from_le_bytes(self.arr()?))
    }
    pub fn bigint(&mut self) -> Result<i64, String> {
        Ok(i64::from_le_bytes(self.arr()?))
    }
    pub fn double(&mut self) -> Result<f64, String> {
        Ok(f64::from_le_bytes(self.arr()?))
    }
    /// A count that must be >= 0 and fit in what is left of the file at `unit` bytes each.
    pub fn count(&mut self, unit: usize, what: &str) -> Result<usize, String> {
        let at = self.pos;
        let n = self.int()?;
        if n < 0 {
            return Err(format!("negative {what} count {n} at offset {at}"));
        }
        let n = n as usize;
        if n.saturating_mul(unit.max(1)) > self.remaining() {
            return Err(format!(
                "{what} count {n} at offset {at} is larger than the rest of the file (truncated or corrupt)"
            ));
        }
        Ok(n)
    }
    pub fn doubles(&mut self, n: usize) -> Result<Vec<f64>, String> {
        if n.saturating_mul(8) > self.remaining() {
            return Err(format!(
                "file is truncated: {n} values expected at offset {}",
                self.pos
            ));
        }
        (0..n).map(|_| self.double()).collect()
    }
    /// A length-prefixed C string (LAMMPS write_string).
    pub fn string(&mut self) -> Result<String, String> {
        let at = self.pos;
        let n = self.count(1, "string length")?;
        let b = self.bytes(n)?;
        let b = b.strip_suffix(&[0]).unwrap_or(b);
        String::from_utf8(b.to_vec()).map_err(|_| format!("string at offset {at} is not text"))
    }
}
