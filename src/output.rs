//! Screen and log streams, as LAMMPS keeps them: most text goes to both; the echo of input
//! lines goes where `echo` says; `-screen none` / `-log none` switch a stream off.

use std::fs::File;
use std::io::{BufWriter, Write};

pub struct Output {
    pub screen: Option<Box<dyn Write>>,
    pub log: Option<BufWriter<File>>,
    /// Name of the current log file (for `log` and messages).
    pub log_name: Option<String>,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            screen: Some(Box::new(std::io::stdout())),
            log: None,
            log_name: None,
        }
    }
}

impl Output {
    /// No screen, no log (tests).
    pub fn silent() -> Self {
        Output {
            screen: None,
            log: None,
            log_name: None,
        }
    }
    /// Capture the screen into a shared buffer (tests compare it with `lmp`'s).
    pub fn capture(buf: SharedBuf) -> Self {
        Output {
            screen: Some(Box::new(buf)),
            log: None,
            log_name: None,
        }
    }
    /// Text to screen and log.
    pub fn both(&mut self, s: &str) {
        self.screen(s);
        self.log(s);
    }
    pub fn screen(&mut self, s: &str) {
        if let Some(w) = self.screen.as_mut() {
            let _ = w.write_all(s.as_bytes());
        }
    }
    pub fn log(&mut self, s: &str) {
        if let Some(w) = self.log.as_mut() {
            let _ = w.write_all(s.as_bytes());
        }
    }
    /// Open (or append to) a log file; `none` closes it.
    pub fn open_log(&mut self, name: &str, append: bool) -> std::io::Result<()> {
        self.flush();
        if name == "none" {
            self.log = None;
            self.log_name = None;
            return Ok(());
        }
        let f = if append {
            std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(name)?
        } else {
            File::create(name)?
        };
        self.log = Some(BufWriter::new(f));
        self.log_name = Some(name.to_string());
        Ok(())
    }
    pub fn flush(&mut self) {
        if let Some(w) = self.screen.as_mut() {
            let _ = w.flush();
        }
        if let Some(w) = self.log.as_mut() {
            let _ = w.flush();
        }
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        self.flush();
    }
}

/// A cloneable in-memory writer.
#[derive(Clone, Default)]
pub struct SharedBuf(pub std::rc::Rc<std::cell::RefCell<Vec<u8>>>);

impl SharedBuf {
    pub fn text(&self) -> String {
        String::from_utf8_lossy(&self.0.borrow()).into_owned()
    }
}

impl Write for SharedBuf {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.borrow_mut().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}
