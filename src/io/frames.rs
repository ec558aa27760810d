//! A dump file of many frames (`dump ID group style N file` without `*`), written so that its
//! final name never holds a half frame:
//!
//! - while the dump is open its frames go to `FILE.part`, each written whole in one write (a
//!   `.gz` dump writes each frame as its own gzip member: a multi-member gzip file, which gzip,
//!   zcat, Python's gzip module and LAMMPS's `read_dump` read as one stream; LAMMPS's own
//!   `dump_modify append yes` on a `.gz` file makes the same kind of file);
//! - at its close the file is cut back to its last whole frame, if a write failed half-way,
//!   synced to the disk and renamed to `FILE`;
//! - a file that the dump continues (see [`Continue`]) is renamed to `FILE.part` when the dump
//!   opens, not copied (no second copy on the disk, nothing for a full disk to cut), and found
//!   by [`scan`], which reads it as a stream (a dump of many GB in little memory);
//! - a run killed outright (SIGKILL, power loss) leaves its frames in `FILE.part`; the next run
//!   that continues the file (a resumed run, or one that appends) takes them back from there.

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

/// The longest line a dump frame may hold: a line longer than this (a file that is not a
/// dump, a tail of zeros left by a crash) ends the frames, and is never held whole in memory.
const MAX_LINE: usize = 1 << 20;

/// One line of a dump text, as [`Lines`] reads it.
enum Line<'a> {
    /// a whole line, without its newline
    Whole(&'a [u8]),
    /// the end of the text, right after a newline (or an empty text)
    End,
    /// the text ends inside a line, or a line is longer than [`MAX_LINE`]
    Cut,
}

/// The lines of a text read from a stream, one at a time, counting the bytes read.
struct Lines<R> {
    r: R,
    /// bytes of the text up to the end of the last line given
    pos: u64,
    line: Vec<u8>,
}

impl<R: BufRead> Lines<R> {
    fn new(r: R) -> Lines<R> {
        Lines {
            r,
            pos: 0,
            line: Vec::new(),
        }
    }

    fn next(&mut self) -> io::Result<Line<'_>> {
        self.line.clear();
        loop {
            let buf = self.r.fill_buf()?;
            if buf.is_empty() {
                return Ok(if self.line.is_empty() {
                    Line::End
                } else {
                    Line::Cut
                });
            }
            let (take, done) = match buf.iter().position(|&c| c == b'\n') {
                Some(k) => (k, true),
                None => (buf.len(), false),
            };
            if self.line.len() + take > MAX_LINE {
                return Ok(Line::Cut);
            }
            self.line.extend_from_slice(&buf[..take]);
            let used = take + done as usize;
            self.r.consume(used);
            self.pos += used as u64;
            if done {
                return Ok(Line::Whole(&self.line));
            }
        }
    }

    /// The next whole line, or None (the frame in hand is cut short).
    fn whole(&mut self) -> io::Result<Option<&[u8]>> {
        Ok(match self.next()? {
            Line::Whole(l) => Some(l),
            _ => None,
        })
    }
}

fn num(l: &[u8]) -> Option<i64> {
    std::str::from_utf8(l).ok()?.trim().parse().ok()
}

/// Read the frames of a dump text: `frame(step, end)` for each whole frame, in file order, with
/// the byte offset of its end. Frames are LAMMPS's: `xyz` (a count line, a comment line with
/// `Timestep: N`, N lines) or the `ITEM:` frames of custom, atom and local dumps. Reading
/// stops at the first line that does not continue a frame, or at a frame cut short. Returns
/// whether the text ends right after its last whole frame. The text is read line by line: a
/// dump of many GB is scanned in little memory.
fn read_frames<R: BufRead>(
    lines: &mut Lines<R>,
    mut frame: impl FnMut(i64, u64),
) -> io::Result<bool> {
    loop {
        let first = match lines.next()? {
            Line::Whole(l) => l,
            Line::End => return Ok(true),
            Line::Cut => return Ok(false),
        };
        if first.starts_with(b"ITEM: TIMESTEP") {
            let Some(step) = lines.whole()?.and_then(num) else {
                return Ok(false);
            };
            let mut n: Option<i64> = None;
            loop {
                let Some(item) = lines.whole()? else {
                    return Ok(false);
                };
                if item.starts_with(b"ITEM: NUMBER OF") {
                    n = lines.whole()?.and_then(num);
                    if n.is_none() {
                        return Ok(false);
                    }
                } else if item.starts_with(b"ITEM: BOX BOUNDS") {
                    for _ in 0..3 {
                        if lines.whole()?.is_none() {
                            return Ok(false);
                        }
                    }
                } else if item.starts_with(b"ITEM: ATOMS") || item.starts_with(b"ITEM: ENTRIES") {
                    let Some(n) = n else { return Ok(false) };
                    for _ in 0..n {
                        if lines.whole()?.is_none() {
                            return Ok(false);
                        }
                    }
                    frame(step, lines.pos);
                    break;
                } else if item.starts_with(b"ITEM:") {
                    // ITEM: UNITS, ITEM: TIME: one value line
                    if lines.whole()?.is_none() {
                        return Ok(false);
                    }
                } else {
                    return Ok(false);
                }
            }
        } else {
            // xyz
            let Some(n) = num(first) else {
                return Ok(false);
            };
            let Some(comment) = lines.whole()? else {
                return Ok(false);
            };
            let c = String::from_utf8_lossy(comment);
            let Some(step) = c
                .split("Timestep:")
                .nth(1)
                .and_then(|s| s.split_whitespace().next())
                .and_then(|s| s.parse().ok())
            else {
                return Ok(false);
            };
            for _ in 0..n {
                if lines.whole()?.is_none() {
                    return Ok(false);
                }
            }
            frame(step, lines.pos);
        }
    }
}

/// The frames of a dump text: (step, byte offset of the frame's end) for each whole frame, in
/// file order (see [`read_frames`]).
pub fn frames_of(text: &[u8]) -> Vec<(i64, usize)> {
    let mut out = Vec::new();
    let mut lines = Lines::new(text);
    // a slice gives no read error
    let _ = read_frames(&mut lines, |step, end| out.push((step, end as usize)));
    out
}

/// Does this read error say that a gzip member is cut or damaged (not that the file could not
/// be read)?
fn bad_gzip(e: &io::Error) -> bool {
    matches!(
        e.kind(),
        io::ErrorKind::InvalidData | io::ErrorKind::InvalidInput | io::ErrorKind::UnexpectedEof
    )
}

/// The whole frames of an existing dump file (gzip recognised by its first bytes), read as a
/// stream. A gzip file is read member by member: a member that does not decode, or whose text
/// does not end on a frame's end, ends the whole part.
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
    let gz = r.fill_buf()?.starts_with(&[0x1f, 0x8b]);
    s.gz = gz;
    if !gz {
        read_frames(&mut Lines::new(&mut r), |step, end| {
            s.frames += 1;
            s.first_step.get_or_insert(step);
            s.last_step = Some(step);
            s.whole_len = end;
        })?;
        return Ok(s);
    }
    loop {
        if r.fill_buf()?.is_empty() {
            break;
        }
        // the frames of this member, kept if it decodes whole and ends on a frame's end
        let (mut n, mut first, mut last) = (0usize, None, None);
        let mut lines = Lines::new(BufReader::with_capacity(
            1 << 16,
            flate2::bufread::GzDecoder::new(&mut r),
        ));
        let whole = match read_frames(&mut lines, |step, _| {
            n += 1;
            first.get_or_insert(step);
            last = Some(step);
        }) {
            Ok(clean) => clean && n > 0,
            Err(e) if bad_gzip(&e) => false,
            Err(e) => return Err(e),
        };
        drop(lines);
        if !whole {
            break;
        }
        s.frames += n;
        if s.first_step.is_none() {
            s.first_step = first;
        }
        s.last_step = last;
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
        let part = crate::files::part_name(path);
        if crate::files::is_special(path) {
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
        let exists = std::path::Path::new(path).exists();
        let mut opened = String::new();
        // the file whose frames are kept: a .part left by a killed run holds the frames the
        // file had plus the ones written until the kill (a file continued is moved to its
        // .part name for as long as the dump is open: after a kill its frames are there only)
        let keep = match how {
            Continue::No => None,
            Continue::Resume if left => Some(part.clone()),
            Continue::Append if left && !exists => Some(part.clone()),
            _ if exists => Some(path.to_string()),
            _ => None,
        };
        let mut sc = Scan::default();
        let file = if let Some(src) = &keep {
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
            // the file itself becomes the .part (a rename: no copy, which would take twice the
            // disk and could be cut by a full disk); it gets its name back at the close, or
            // at once if it cannot be opened here
            let moved = src != &part;
            if moved {
                std::fs::rename(path, &part)?;
            }
            let f = OpenOptions::new()
                .append(true)
                .open(&part)
                .and_then(|f| f.set_len(sc.whole_len).map(|()| f));
            let f = match f {
                Ok(f) => f,
                Err(e) => {
                    if moved {
                        let _ = std::fs::rename(&part, path);
                    }
                    return Err(e);
                }
            };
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
            if moved && left {
                opened.push_str(&format!(
                    "; it replaces {part}, left by a run that was killed"
                ));
            }
            f
        } else {
            if left {
                opened = format!("replaces {part}, left by a run that was killed");
            }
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
    pub(crate) fn write_frame(&mut self, step: i64, text: &[u8]) -> io::Result<()> {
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

    /// Cut back to the last whole frame, sync to the disk and rename to the final name. On an
    /// error the frames stay in the `.part` file, and the error says so.
    pub fn close(&mut self) -> io::Result<()> {
        let Some(f) = self.file.take() else {
            return Ok(());
        };
        if self.part == self.path {
            return Ok(());
        }
        let (part, path, whole) = (&self.part, &self.path, self.whole);
        let r = (move || {
            if f.metadata().is_ok_and(|m| m.len() > whole) {
                f.set_len(whole)?;
            }
            // on the disk before it gets its name: after a power loss a file renamed first
            // could be empty under its final name
            f.sync_all()?;
            drop(f);
            std::fs::rename(part, path)
        })();
        r.map_err(|e| io::Error::new(e.kind(), format!("{e}; its frames are kept in {part}")))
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
        assert!(!std::path::Path::new(&crate::files::part_name(&p)).exists());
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
        let part = crate::files::part_name(&p);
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

    fn tmp(name: &str) -> std::path::PathBuf {
        let d = std::env::temp_dir().join(format!("sable-frames-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn xyz(s: i64) -> String {
        format!("1\n Atoms. Timestep: {s}\n1 {s} 0 0\n")
    }

    /// Continuing a file moves it to its `.part` name (the same file: no copy, which would
    /// need twice the disk and leave a cut `.part` on a full disk); a run killed while it
    /// appends leaves its frames in the `.part` only, and the next run that appends takes them
    /// from there.
    #[test]
    fn continuing_a_file_moves_it_instead_of_copying_it() {
        use std::os::unix::fs::MetadataExt;
        let d = tmp("move");
        let p = d.join("x.xyz").to_string_lossy().to_string();
        let part = crate::files::part_name(&p);
        std::fs::write(&p, format!("{}{}", xyz(0), xyz(10))).unwrap();
        let ino = std::fs::metadata(&p).unwrap().ino();
        for how in [Continue::Append, Continue::Resume] {
            let mut f = FrameFile::open(&p, false, how).unwrap();
            assert_eq!(std::fs::metadata(&part).unwrap().ino(), ino, "{how:?}");
            assert!(!std::path::Path::new(&p).exists(), "{how:?}");
            f.close().unwrap();
            assert_eq!(std::fs::metadata(&p).unwrap().ino(), ino, "{how:?}");
        }
        // killed while appending
        let mut f = FrameFile::open(&p, false, Continue::Append).unwrap();
        f.write_frame(20, xyz(20).as_bytes()).unwrap();
        std::mem::forget(f);
        assert!(!std::path::Path::new(&p).exists());
        let mut g = FrameFile::open(&p, false, Continue::Append).unwrap();
        assert_eq!((g.frames, g.last_step), (3, Some(20)), "{}", g.opened);
        g.write_frame(30, xyz(30).as_bytes()).unwrap();
        g.close().unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        assert_eq!(text, [0, 10, 20, 30].map(xyz).concat());
        assert!(!std::path::Path::new(&part).exists());
    }

    /// The peak resident memory of this process, in kB (Linux).
    fn peak_kb() -> u64 {
        std::fs::read_to_string("/proc/self/status")
            .unwrap_or_default()
            .lines()
            .find_map(|l| l.strip_prefix("VmHWM:"))
            .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
            .unwrap_or(0)
    }

    /// Scanning a dump to continue it reads it as a stream, whatever its size: a text dump
    /// with 512 MB of zeros after its frame (a sparse file: what a crash can leave), and a
    /// gzip dump of one 256 MB member (as gzip makes of a whole dump file), each scanned in a
    /// process of its own ([`scan_in_a_child`]) whose peak memory stays under 64 MB.
    #[test]
    fn a_large_dump_is_scanned_in_bounded_memory() {
        let d = tmp("big");
        let text = d.join("zeros.xyz");
        std::fs::write(&text, xyz(0)).unwrap();
        let f = OpenOptions::new().write(true).open(&text).unwrap();
        f.set_len(xyz(0).len() as u64 + (512 << 20)).unwrap();
        drop(f);
        let gz = d.join("one.xyz.gz");
        let mut e = GzEncoder::new(File::create(&gz).unwrap(), Compression::fast());
        let frame = format!(
            "1000\n Atoms. Timestep: 0\n{}",
            "1 0.5 0.5 0.5\n".repeat(1000)
        );
        let n = (256 << 20) / frame.len();
        for _ in 0..n {
            e.write_all(frame.as_bytes()).unwrap();
        }
        e.finish().unwrap();
        for (p, frames) in [(&text, 1), (&gz, n)] {
            let o = std::process::Command::new(std::env::current_exe().unwrap())
                .args([
                    "--exact",
                    "io::frames::tests::scan_in_a_child",
                    "--ignored",
                    "--nocapture",
                    "--test-threads",
                    "1",
                ])
                .env("SABLE_SCAN", p)
                .output()
                .unwrap();
            let out = String::from_utf8_lossy(&o.stdout);
            assert!(
                o.status.success(),
                "{out}{}",
                String::from_utf8_lossy(&o.stderr)
            );
            let line = out
                .lines()
                .find_map(|l| l.split("scan: ").nth(1))
                .unwrap_or_else(|| panic!("{out}"));
            let w: Vec<u64> = line.split(' ').map(|v| v.parse().unwrap()).collect();
            assert_eq!(w[0], frames as u64, "{}", p.display());
            assert!(
                w[1] < 64 << 10,
                "{}: a peak of {} MB to scan it",
                p.display(),
                w[1] >> 10
            );
        }
        let _ = std::fs::remove_dir_all(&d);
    }

    /// Run by [`a_large_dump_is_scanned_in_bounded_memory`] in a process of its own: scans
    /// the file `SABLE_SCAN` and prints its frames and the peak memory.
    #[test]
    #[ignore = "run in a child process by a_large_dump_is_scanned_in_bounded_memory"]
    fn scan_in_a_child() {
        let p = std::env::var("SABLE_SCAN").unwrap();
        let s = scan(&p).unwrap();
        println!("scan: {} {}", s.frames, peak_kb());
    }
}
