//! Where text goes: the screen (standard output) and the log file (`log.lammps` by default),
//! as LAMMPS's `-screen`, `-log` and `-echo` options and the `log`/`echo` commands decide.
//!
//! The log is written in place (so that `tail -f log.lammps` follows a run), locked against a
//! second run in the same folder (crates/sable-core/src/files.rs), and flushed at every thermo line
//! and on every way out; a failed write to it (a full disk) is remembered and said at the end on
//! standard error. Screen lines clear the progress line first, when one is shown.

use std::fs::File;
use std::io::{BufWriter, Write};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Echo {
    None,
    Screen,
    Log,
    Both,
}

pub struct Output {
    pub screen: Option<Box<dyn Write + Send>>,
    pub log: Option<BufWriter<File>>,
    pub log_path: Option<String>,
    pub echo: Echo,
    /// Captured text, for tests driving the library.
    pub capture: Option<String>,
    /// the progress line of the current run on a terminal: cleared before each screen line and
    /// drawn again after it
    pub progress: Option<indicatif::ProgressBar>,
    /// the first failed write to the log (said on standard error at the end)
    pub log_error: Option<String>,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            screen: None,
            log: None,
            log_path: None,
            echo: Echo::Log,
            capture: None,
            progress: None,
            log_error: None,
        }
    }
}

impl Output {
    /// A sink that only captures (library use and tests).
    pub(crate) fn capturing() -> Output {
        Output {
            capture: Some(String::new()),
            ..Output::default()
        }
    }

    /// Open (truncate, or append to) the log file, after locking it: a log another live run
    /// writes is refused, naming that run.
    pub fn open_log(&mut self, path: &str, append: bool) -> std::io::Result<()> {
        crate::files::lock_output(path).map_err(std::io::Error::other)?;
        let f = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .append(append)
            .truncate(!append)
            .open(path)?;
        self.log = Some(BufWriter::new(f));
        self.log_path = Some(path.to_string());
        Ok(())
    }

    /// A line to screen and log.
    pub fn line(&mut self, s: &str) {
        // one write of text and newline: a progress line is drawn again below it, not on it
        self.put_screen(&[s.as_bytes(), b"\n"]);
        self.put_log(&[s.as_bytes(), b"\n"]);
        if let Some(c) = &mut self.capture {
            c.push_str(s);
            c.push('\n');
        }
    }

    /// Text to the screen, with the progress line cleared first and drawn again after.
    fn put_screen(&mut self, parts: &[&[u8]]) {
        let Some(w) = &mut self.screen else { return };
        let put = |w: &mut Box<dyn Write + Send>| {
            for p in parts {
                let _ = w.write_all(p);
            }
        };
        match &self.progress {
            Some(bar) if !bar.is_hidden() => bar.suspend(|| {
                put(w);
                let _ = w.flush();
            }),
            _ => put(w),
        }
    }

    fn put_log(&mut self, parts: &[&[u8]]) {
        if let Some(w) = &mut self.log {
            for p in parts {
                if let Err(e) = w.write_all(p) {
                    self.log_error.get_or_insert_with(|| {
                        format!(
                            "cannot write the log file {}: {e}",
                            self.log_path.as_deref().unwrap_or("")
                        )
                    });
                }
            }
        }
    }

    /// A line to the screen only (warnings LAMMPS also puts in the log go through `line`).
    pub(crate) fn screen_line(&mut self, s: &str) {
        self.put_screen(&[s.as_bytes(), b"\n"]);
    }

    /// Echo of an input command, as `-echo` / `echo` decide.
    pub(crate) fn echo_command(&mut self, s: &str) {
        let (scr, log) = match self.echo {
            Echo::None => (false, false),
            Echo::Screen => (true, false),
            Echo::Log => (false, true),
            Echo::Both => (true, true),
        };
        if scr {
            self.put_screen(&[s.as_bytes(), b"\n"]);
        }
        if log {
            self.put_log(&[s.as_bytes(), b"\n"]);
        }
        if let Some(c) = &mut self.capture {
            if scr || log {
                c.push_str(s);
                c.push('\n');
            }
        }
    }

    pub fn warning(&mut self, s: &str) {
        self.line(&format!("WARNING: {s}"));
    }

    pub fn flush(&mut self) {
        if let Some(w) = &mut self.screen {
            let _ = w.flush();
        }
        self.flush_log();
    }

    /// Flush the log (at each thermo line and on every way out).
    pub(crate) fn flush_log(&mut self) {
        if let Some(w) = &mut self.log {
            if let Err(e) = w.flush() {
                self.log_error.get_or_insert_with(|| {
                    format!(
                        "cannot write the log file {}: {e}",
                        self.log_path.as_deref().unwrap_or("")
                    )
                });
            }
        }
    }
}
