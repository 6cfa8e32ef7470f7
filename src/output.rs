//! Screen and log streams, as LAMMPS keeps them: most text goes to both; the echo of input
//! lines goes where `echo` says; `-screen none` / `-log none` switch a stream off. A stream
//! that cannot be written (a full disk, `/dev/full`) is closed and its error kept for
//! `check`, so the deck stops with a message naming the file instead of running on silently.
//!
//! And the write sandbox: every file a deck writes (print/fix print files, logs, dumps,
//! write_data, write_restart, fix ave/time) is opened through `create_file` / `write_file`,
//! which refuse a path outside the working folder unless `--allow-write-anywhere` (or
//! DMP_ALLOW_WRITE_ANYWHERE=1) allows it. Reading is not restricted.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

pub struct Output {
    pub screen: Option<Box<dyn Write>>,
    pub log: Option<BufWriter<File>>,
    /// Name of the current log file (for `log` and messages).
    pub log_name: Option<String>,
    /// Name of the screen stream for messages ("standard output" or the -screen file).
    pub screen_name: String,
    /// The first write error not yet reported (`check`).
    pub write_error: Option<String>,
    /// Whether the screen failed (the final message then goes to stderr).
    pub screen_failed: bool,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            screen: Some(Box::new(std::io::stdout())),
            log: None,
            log_name: None,
            screen_name: "standard output".into(),
            write_error: None,
            screen_failed: false,
        }
    }
}

impl Output {
    /// No screen, no log (tests).
    pub fn silent() -> Self {
        let mut o = Output::default();
        o.screen = None;
        o
    }
    /// Capture the screen into a shared buffer (tests compare it with `lmp`'s).
    pub fn capture(buf: SharedBuf) -> Self {
        let mut o = Output::default();
        o.screen = Some(Box::new(buf));
        o
    }
    /// Text to screen and log.
    pub fn both(&mut self, s: &str) {
        self.screen(s);
        self.log(s);
    }
    /// The line `s` with its newline to the screen when `screen`, to the log when `log` (what
    /// the input echo settings ask of a substitution step).
    pub fn echo_line(&mut self, s: &str, screen: bool, log: bool) {
        if screen {
            self.screen(&format!("{s}\n"));
        }
        if log {
            self.log(&format!("{s}\n"));
        }
    }
    pub fn screen(&mut self, s: &str) {
        if let Some(w) = self.screen.as_mut() {
            if let Err(e) = w.write_all(s.as_bytes()) {
                self.screen_error(e);
            }
        }
    }
    pub fn log(&mut self, s: &str) {
        if let Some(w) = self.log.as_mut() {
            if let Err(e) = w.write_all(s.as_bytes()) {
                self.log_error(e);
            }
        }
    }
    fn screen_error(&mut self, e: std::io::Error) {
        self.screen = None;
        self.screen_failed = true;
        let m = format!("Cannot write to screen ({}): {e}", self.screen_name);
        self.write_error.get_or_insert(m);
    }
    fn log_error(&mut self, e: std::io::Error) {
        // the buffered text is lost with the stream: drop it without a second attempt
        if let Some(w) = self.log.take() {
            let _ = w.into_parts();
        }
        let name = self.log_name.clone().unwrap_or_default();
        self.write_error
            .get_or_insert(format!("Cannot write to log file {name}: {e}"));
    }
    /// The first write error since the last check (then cleared).
    pub fn check(&mut self) -> Result<(), String> {
        match self.write_error.take() {
            Some(m) => Err(m),
            None => Ok(()),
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
        let f = create_file(name, append).map_err(std::io::Error::other)?;
        self.log = Some(BufWriter::new(f));
        self.log_name = Some(name.to_string());
        Ok(())
    }
    pub fn flush(&mut self) {
        if let Some(w) = self.screen.as_mut() {
            if let Err(e) = w.flush() {
                self.screen_error(e);
            }
        }
        if let Some(w) = self.log.as_mut() {
            if let Err(e) = w.flush() {
                self.log_error(e);
            }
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

static ALLOW_ANYWHERE: AtomicBool = AtomicBool::new(false);

/// `--allow-write-anywhere`: lift the write sandbox for this process.
pub fn set_allow_write_anywhere(on: bool) {
    ALLOW_ANYWHERE.store(on, Ordering::Relaxed);
}

fn allow_anywhere() -> bool {
    ALLOW_ANYWHERE.load(Ordering::Relaxed)
        || std::env::var("DMP_ALLOW_WRITE_ANYWHERE").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Where `path` leads once symbolic links and `..` are resolved (the file itself need not
/// exist; its folder is resolved then).
fn resolve(path: &Path) -> Option<PathBuf> {
    let cwd = std::env::current_dir().ok()?;
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        cwd.join(path)
    };
    if let Ok(p) = abs.canonicalize() {
        return Some(p);
    }
    let (parent, name) = (abs.parent()?, abs.file_name()?);
    parent.canonicalize().ok().map(|p| p.join(name))
}

/// Ok when the deck may write `path`: inside the working folder (or a subfolder of it), the
/// system's temporary folder, `/dev/null`, or anywhere with `--allow-write-anywhere`. The error names the path and the flag.
pub fn write_allowed(path: &str) -> Result<(), String> {
    if allow_anywhere() || path == "/dev/null" {
        return Ok(());
    }
    let cwd = std::env::current_dir()
        .and_then(|c| c.canonicalize())
        .map_err(|e| format!("Cannot write {path}: the working folder is unreadable: {e}"))?;
    // the system's temporary folder is everyone's scratch space: writing there reaches
    // nothing a deck could not reach anyway (tests and `dmp study` work there too)
    let tmp = std::env::temp_dir().canonicalize().ok();
    match resolve(Path::new(path)) {
        Some(p) if p.starts_with(&cwd) => Ok(()),
        Some(p) if tmp.as_ref().is_some_and(|t| p.starts_with(t)) => Ok(()),
        // a path whose folder does not exist: the open fails and says so
        None if !Path::new(path).is_absolute() && !path.split('/').any(|c| c == "..") => Ok(()),
        other => Err(format!(
            "Refusing to write {path}{}: it is outside the working folder {}; run dmp with --allow-write-anywhere (or DMP_ALLOW_WRITE_ANYWHERE=1) to allow writes anywhere",
            other
                .filter(|p| p.as_path() != Path::new(path))
                .map(|p| format!(" ({})", p.display()))
                .unwrap_or_default(),
            cwd.display()
        )),
    }
}

/// Open `path` for writing (truncate, or append), inside the sandbox. The error is the
/// sandbox's message or the operating system's.
pub fn create_file(path: &str, append: bool) -> Result<File, String> {
    write_allowed(path)?;
    let r = if append {
        std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
    } else {
        File::create(path)
    };
    r.map_err(|e| e.to_string())
}

/// `std::fs::write` inside the sandbox.
pub fn write_file(path: &str, bytes: &[u8]) -> Result<(), String> {
    write_allowed(path)?;
    std::fs::write(path, bytes).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sandbox_keeps_writes_in_the_working_folder() {
        if allow_anywhere() {
            return;
        }
        assert!(write_allowed("x.txt").is_ok());
        assert!(write_allowed("sub/dir/x.txt").is_ok());
        assert!(write_allowed("/dev/null").is_ok());
        let e = write_allowed("../x").unwrap_err();
        assert!(
            e.contains("../x") && e.contains("--allow-write-anywhere"),
            "{e}"
        );
        assert!(write_allowed("/etc/x").is_err());
        assert!(write_allowed("sub/../../x").is_err());
    }
}
