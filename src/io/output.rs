//! Where text goes: the screen (standard output) and the log file (`log.lammps` by default),
//! as LAMMPS's `-screen`, `-log` and `-echo` options and the `log`/`echo` commands decide.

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
}

impl Default for Output {
    fn default() -> Self {
        Output {
            screen: None,
            log: None,
            log_path: None,
            echo: Echo::Log,
            capture: None,
        }
    }
}

impl Output {
    /// A sink that only captures (library use and tests).
    pub fn capturing() -> Output {
        Output {
            capture: Some(String::new()),
            ..Output::default()
        }
    }

    pub fn open_log(&mut self, path: &str, append: bool) -> std::io::Result<()> {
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
        self.write_both(s);
        self.write_both("\n");
    }

    pub fn write_both(&mut self, s: &str) {
        if let Some(w) = &mut self.screen {
            let _ = w.write_all(s.as_bytes());
        }
        if let Some(w) = &mut self.log {
            let _ = w.write_all(s.as_bytes());
        }
        if let Some(c) = &mut self.capture {
            c.push_str(s);
        }
    }

    /// A line to the screen only (warnings LAMMPS also puts in the log go through `line`).
    pub fn screen_line(&mut self, s: &str) {
        if let Some(w) = &mut self.screen {
            let _ = w.write_all(s.as_bytes());
            let _ = w.write_all(b"\n");
        }
    }

    /// Echo of an input command, as `-echo` / `echo` decide.
    pub fn echo_command(&mut self, s: &str) {
        let (scr, log) = match self.echo {
            Echo::None => (false, false),
            Echo::Screen => (true, false),
            Echo::Log => (false, true),
            Echo::Both => (true, true),
        };
        if scr {
            if let Some(w) = &mut self.screen {
                let _ = writeln!(w, "{s}");
            }
        }
        if log {
            if let Some(w) = &mut self.log {
                let _ = writeln!(w, "{s}");
            }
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
        if let Some(w) = &mut self.log {
            let _ = w.flush();
        }
    }
}
