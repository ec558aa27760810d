//! A dump file of many frames (`dump ID group style N file` without `*`), written so that its
//! final name never holds a half frame:
//!
//! - while the dump is open its frames go to `FILE.part`, each written whole in one write (a
//!   `.gz` dump writes each frame as its own gzip member: a multi-member gzip file, which gzip,
//!   zcat, Python's gzip module and LAMMPS's `read_dump` read as one stream; LAMMPS's own
//!   `dump_modify append yes` on a `.gz` file makes the same kind of file);
//! - at its close the file is cut back to its last whole frame, if a write failed half-way,
//!   and renamed to `FILE`;
//! - a run killed outright (SIGKILL, power loss) leaves its frames in `FILE.part`; the next run
//!   that continues the file (a resumed run, see [`Continue`]) takes them back from there.

use flate2::write::GzEncoder;
use flate2::Compression;
use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, BufReader, Read, Write};

/// Where the frames of a dump's file come from when it opens.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Continue {
    /// a new file (LAMMPS's default: the file is replaced)
    No,
    /// `dump_modify append yes`: the frames of the file are kept and new ones follow (LAMMPS)
    Append,
    /// a run resumed from a restart file written while this dump wrote the file: its frames are
    /// kept and only frames after its last step are written, so none is written twice
    Resume,
}

/// What [`scan`] found in an existing dump file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Scan {
    pub frames: usize,
    pub first_step: Option<i64>,
    pub last_step: Option<i64>,
    /// bytes of the file up to the end of its last whole frame (gzip: of its last whole member)
    pub whole_len: u64,
    pub len: u64,
    /// gzip (by its first bytes)
    pub gz: bool,
}

/// Counts the bytes a reader gives.
struct Counting<R> {
    inner: R,
    n: u64,
}
impl<R: Read> Read for Counting<R> {
    fn read(&mut self, b: &mut [u8]) -> io::Result<usize> {
        let k = self.inner.read(b)?;
        self.n += k as u64;
        Ok(k)
    }
}
impl<R: BufRead> BufRead for Counting<R> {
    fn fill_buf(&mut self) -> io::Result<&[u8]> {
        self.inner.fill_buf()
    }
    fn consume(&mut self, k: usize) {
        self.n += k as u64;
        self.inner.consume(k)
    }
}

/// The frames of a dump text: (step, byte offset of the frame's end) for each whole frame, in
/// file order. Frames are LAMMPS's: `xyz` (a count line, a comment line with `Timestep: N`, N
/// lines) or the `ITEM:` frames of custom, atom and local dumps. Reading stops at the first line
/// that does not continue a frame, or at a frame cut short.
pub fn frames_of(text: &[u8]) -> Vec<(i64, usize)> {
    let mut out = Vec::new();
    let mut p = 0;
    // one line without its newline; None when no whole line is left
    let line = |p: &mut usize| -> Option<&[u8]> {
        let rest = &text[*p..];
        let k = rest.iter().position(|&c| c == b'\n')?;
        *p += k + 1;
        Some(&rest[..k])
    };
    let num = |l: &[u8]| -> Option<i64> { std::str::from_utf8(l).ok()?.trim().parse().ok() };
    'frames: while p < text.len() {
        let Some(first) = line(&mut p) else { break };
        if first.starts_with(b"ITEM: TIMESTEP") {
            let Some(step) = line(&mut p).and_then(num) else {
                break;
            };
            let mut n: Option<i64> = None;
            loop {
                let Some(item) = line(&mut p) else {
                    break 'frames;
                };
                if item.starts_with(b"ITEM: NUMBER OF") {
                    n = line(&mut p).and_then(num);
                    if n.is_none() {
                        break 'frames;
                    }
                } else if item.starts_with(b"ITEM: BOX BOUNDS") {
                    for _ in 0..3 {
                        if line(&mut p).is_none() {
                            break 'frames;
                        }
                    }
                } else if item.starts_with(b"ITEM: ATOMS") || item.starts_with(b"ITEM: ENTRIES") {
                    let Some(n) = n else { break 'frames };
                    for _ in 0..n {
                        if line(&mut p).is_none() {
                            break 'frames;
                        }
                    }
                    out.push((step, p));
                    continue 'frames;
                } else if item.starts_with(b"ITEM:") {
                    // ITEM: UNITS, ITEM: TIME: one value line
                    if line(&mut p).is_none() {
                        break 'frames;
                    }
                } else {
                    break 'frames;
                }
            }
        } else {
            // xyz
            let Some(n) = num(first) else { break };
            let Some(comment) = line(&mut p) else { break };
            let c = String::from_utf8_lossy(comment);
            let Some(step) = c
                .split("Timestep:")
                .nth(1)
                .and_then(|s| s.split_whitespace().next())
                .and_then(|s| s.parse().ok())
            else {
                break;
            };
            for _ in 0..n {
                if line(&mut p).is_none() {
                    break 'frames;
                }
            }
            out.push((step, p));
        }
    }
    out
}

/// The whole frames of an existing dump file (gzip recognised by its first bytes). A gzip file
/// is read member by member: a member that does not decode, or whose text does not end on a
/// frame's end, ends the whole part.
pub fn scan(path: &str) -> io::Result<Scan> {
    let f = File::open(path)?;
    let len = f.metadata()?.len();
    let mut r = Counting {
        inner: BufReader::with_capacity(1 << 16, f),
        n: 0,
    };
    let mut s = Scan {
        len,
        ..Scan::default()
    };
    let add = |s: &mut Scan, frames: &[(i64, usize)]| {
        for &(step, _) in frames {
            s.frames += 1;
            s.first_step.get_or_insert(step);
            s.last_step = Some(step);
        }
    };
    let gz = r.fill_buf()?.starts_with(&[0x1f, 0x8b]);
    s.gz = gz;
    if !gz {
        let mut text = Vec::new();
        r.read_to_end(&mut text)?;
        let fr = frames_of(&text);
        add(&mut s, &fr);
        s.whole_len = fr.last().map_or(0, |&(_, e)| e as u64);
        return Ok(s);
    }
    loop {
        if r.fill_buf()?.is_empty() {
            break;
        }
        let mut text = Vec::new();
        let ok = flate2::bufread::GzDecoder::new(&mut r)
            .read_to_end(&mut text)
            .is_ok();
        let fr = frames_of(&text);
        if !ok || fr.last().map_or(0, |&(_, e)| e) != text.len() || fr.is_empty() {
            break;
        }
        add(&mut s, &fr);
        s.whole_len = r.n;
    }
    Ok(s)
}

/// The open file of a dump of many frames.
pub struct FrameFile {
    /// the final name
    pub path: String,
    /// the name written while open (`path` itself for a device or pipe)
    part: String,
    file: Option<File>,
    gz: bool,
    /// bytes up to the end of the last whole frame
    whole: u64,
    pub frames: usize,
    pub last_step: Option<i64>,
    /// what opening it did, for a note
    pub opened: String,
}

impl FrameFile {
    /// Open `path` for frames, keeping the frames of the file (or of a `.part` left by a killed
    /// run) when `how` says so.
    pub fn open(path: &str, gz: bool, how: Continue) -> io::Result<FrameFile> {
        let part = crate::io::files::part_name(path);
        if crate::io::files::is_special(path) {
            let file = OpenOptions::new().write(true).open(path)?;
            return Ok(FrameFile {
                path: path.to_string(),
                part: path.to_string(),
                file: Some(file),
                gz,
                whole: 0,
                frames: 0,
                last_step: None,
                opened: String::new(),
            });
        }
        let left = std::path::Path::new(&part).exists();
        let mut opened = String::new();
        // the file whose frames are kept: a .part left by a killed run holds the frames the
        // file had plus the ones written until the kill
        let keep = match how {
            Continue::No => None,
            Continue::Resume if left => Some(part.clone()),
            _ if std::path::Path::new(path).exists() => Some(path.to_string()),
            _ => None,
        };
        let mut sc = Scan::default();
        if let Some(src) = &keep {
            sc = scan(src)?;
            // what cannot be continued is left alone, not cut to nothing
            if sc.len > 0 && sc.frames == 0 {
                return Err(io::Error::other(format!(
                    "{src} holds no whole dump frame, so it cannot be continued: move it away or give the dump another file name"
                )));
            }
            if sc.len > 0 && sc.gz != gz {
                return Err(io::Error::other(format!(
                    "{src} is {}, the dump writes {}: move it away or give the dump another file name",
                    if sc.gz { "gzip" } else { "text" },
                    if gz { "gzip (.gz)" } else { "text" }
                )));
            }
            if src != &part {
                std::fs::copy(path, &part)?;
            }
            let f = OpenOptions::new().write(true).open(&part)?;
            f.set_len(sc.whole_len)?;
            opened = match (sc.first_step, sc.last_step) {
                (Some(a), Some(b)) => {
                    format!("keeps the {} frames of {src} (steps {a} to {b})", sc.frames)
                }
                _ => format!("keeps nothing of {src}: it holds no whole frame"),
            };
            if sc.whole_len < sc.len {
                opened.push_str(&format!(
                    " and drops its last {} bytes (a frame cut short)",
                    sc.len - sc.whole_len
                ));
            }
        } else if left {
            opened = format!("replaces {part}, left by a run that was killed");
        }
        let file = if keep.is_some() {
            OpenOptions::new().append(true).open(&part)?
        } else {
            File::create(&part)?
        };
        Ok(FrameFile {
            path: path.to_string(),
            part,
            file: Some(file),
            gz,
            whole: sc.whole_len,
            frames: sc.frames,
            last_step: sc.last_step,
            opened,
        })
    }

    /// Append one whole frame. On an error the file is cut back to its last whole frame.
    pub fn write_frame(&mut self, step: i64, text: &[u8]) -> io::Result<()> {
        let bytes;
        let data: &[u8] = if self.gz {
            let mut e = GzEncoder::new(Vec::with_capacity(text.len() / 3), Compression::fast());
            e.write_all(text)?;
            bytes = e.finish()?;
            &bytes
        } else {
            text
        };
        let Some(f) = self.file.as_mut() else {
            return Err(io::Error::other("the dump file is closed"));
        };
        match f.write_all(data).and_then(|_| f.flush()) {
            Ok(()) => {
                self.whole += data.len() as u64;
                self.frames += 1;
                self.last_step = Some(step);
                Ok(())
            }
            Err(e) => {
                if self.part != self.path {
                    let _ = f.set_len(self.whole);
                }
                Err(e)
            }
        }
    }

    /// Cut back to the last whole frame and rename to the final name.
    pub fn close(&mut self) -> io::Result<()> {
        let Some(f) = self.file.take() else {
            return Ok(());
        };
        if self.part == self.path {
            return Ok(());
        }
        if f.metadata().is_ok_and(|m| m.len() > self.whole) {
            f.set_len(self.whole)?;
        }
        drop(f);
        std::fs::rename(&self.part, &self.path)
    }
}

impl Drop for FrameFile {
    fn drop(&mut self) {
        let _ = self.close();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const XYZ: &str =
        "2\n Atoms. Timestep: 0\n1 0 0 0\n1 1 1 1\n2\n Atoms. Timestep: 100\n1 0 0 0\n1 1 1 1\n";

    #[test]
    fn frames_are_found_and_a_cut_frame_is_not_one() {
        let f = frames_of(XYZ.as_bytes());
        assert_eq!(f, vec![(0, 38), (100, XYZ.len())]);
        assert_eq!(frames_of(&XYZ.as_bytes()[..XYZ.len() - 3]), vec![(0, 38)]);
        let custom = "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp fm\n0 1\n0 1\n0 1\nITEM: ATOMS id x\n1 0.5\n";
        assert_eq!(frames_of(custom.as_bytes()), vec![(5, custom.len())]);
        assert_eq!(frames_of(&custom.as_bytes()[..custom.len() - 1]), vec![]);
    }

    /// A file that holds no frame is not cut to nothing when a dump would continue it: the
    /// dump refuses, and the file stays as it was.
    #[test]
    fn a_file_without_frames_is_not_continued() {
        let d = std::env::temp_dir().join(format!("sable-frames-junk-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("notes.txt").to_string_lossy().to_string();
        std::fs::write(&p, "my notes, not a dump\n").unwrap();
        let e = FrameFile::open(&p, false, Continue::Append).err().unwrap();
        assert!(e.to_string().contains("holds no whole dump frame"), "{e}");
        assert_eq!(
            std::fs::read_to_string(&p).unwrap(),
            "my notes, not a dump\n"
        );
        assert!(!std::path::Path::new(&crate::io::files::part_name(&p)).exists());
    }

    /// A gzip file of one member per frame, its last member cut: the scan keeps the whole
    /// members, a resumed file keeps those frames and continues after them.
    #[test]
    fn a_cut_gzip_member_is_dropped_and_the_file_continues() {
        let d = std::env::temp_dir().join(format!("sable-frames-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("x.gz").to_string_lossy().to_string();
        let frame = |s: i64| format!("1\n Atoms. Timestep: {s}\n1 {s} 0 0\n");
        let mut f = FrameFile::open(&p, true, Continue::No).unwrap();
        for s in [0, 10, 20] {
            f.write_frame(s, frame(s).as_bytes()).unwrap();
        }
        // a killed run: the .part is left with a half member
        let part = crate::io::files::part_name(&p);
        f.file
            .take()
            .unwrap()
            .write_all(&[0x1f, 0x8b, 8, 0, 0])
            .unwrap();
        std::mem::forget(f);
        let sc = scan(&part).unwrap();
        assert_eq!((sc.frames, sc.last_step), (3, Some(20)));
        assert_eq!(sc.len - sc.whole_len, 5);
        let mut g = FrameFile::open(&p, true, Continue::Resume).unwrap();
        assert_eq!(g.last_step, Some(20));
        g.write_frame(30, frame(30).as_bytes()).unwrap();
        g.close().unwrap();
        assert!(!std::path::Path::new(&part).exists());
        let mut text = String::new();
        flate2::read::MultiGzDecoder::new(File::open(&p).unwrap())
            .read_to_string(&mut text)
            .unwrap();
        let expect: String = [0, 10, 20, 30].iter().map(|&s| frame(s)).collect();
        assert_eq!(text, expect);
    }
}
