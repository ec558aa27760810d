//! The reading side of sable's restart format (docs/restart-format.md) that needs no
//! simulation: the file checked whole (magic, format version, length, CRC-32), the little-endian
//! reader of its body, and the header (body items 1-4: versions, units, atom style, dimension,
//! boundary, box, step), which `sable analyze` reads for the box of a `dump xyz`. The rest of
//! the format, writing and `read_restart`, is src/io/restart.rs in the root crate.

use crate::domain::Bound;
use crate::error::{Diag, Result};

/// The first bytes of every sable restart file.
pub const MAGIC: &[u8; 14] = b"SABLE-RESTART\n";
/// The format version written.
pub const FORMAT_VERSION: u32 = 6;
/// The oldest format still read (4 has no list of dump files).
const OLDEST_READ: u32 = 4;

/// The little-endian reader of a restart file's body (the layout of docs/restart-format.md).
pub struct Reader<'a> {
    b: &'a [u8],
    p: usize,
}
impl<'a> Reader<'a> {
    /// A reader at the start of `b` (a body as [`checked_body`] returns it).
    pub fn new(b: &'a [u8]) -> Reader<'a> {
        Reader { b, p: 0 }
    }
    /// Has everything been read?
    pub fn at_end(&self) -> bool {
        self.p == self.b.len()
    }
    fn take(&mut self, n: usize) -> Result<&[u8]> {
        if self.p + n > self.b.len() {
            return Err(Diag::new("the restart file ends too early (truncated?)"));
        }
        let s = &self.b[self.p..self.p + n];
        self.p += n;
        Ok(s)
    }
    /// The next `u8`.
    pub fn u8(&mut self) -> Result<u8> {
        Ok(self.take(1)?[0])
    }
    /// The next `u32`.
    pub fn u32(&mut self) -> Result<u32> {
        Ok(u32::from_le_bytes(self.take(4)?.try_into().unwrap()))
    }
    /// The next `u64`.
    pub fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    /// The next `i64`.
    pub fn i64(&mut self) -> Result<i64> {
        Ok(i64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    /// The next `f64`.
    pub fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().unwrap()))
    }
    /// The next `u64` as a count or length; over `max` the file is damaged.
    pub fn len(&mut self, max: usize) -> Result<usize> {
        let n = self.u64()? as usize;
        if n > max {
            return Err(Diag::new("the restart file is damaged (impossible length)"));
        }
        Ok(n)
    }
    /// The next `str`: a `u64` byte length (at most 1 MiB), then that many bytes of UTF-8.
    pub fn str(&mut self) -> Result<String> {
        let n = self.len(1 << 20)?;
        String::from_utf8(self.take(n)?.to_vec())
            .map_err(|_| Diag::new("the restart file is damaged (bad text)"))
    }
}

/// The header of a restart file (docs/restart-format.md, body items 1-4), read without a
/// simulation: for `sable analyze` (the box of a `dump xyz` written by the run).
#[derive(Clone, Debug, PartialEq)]
pub struct Header {
    /// the format version of the file (4 to [`FORMAT_VERSION`])
    pub version: u32,
    /// the sable version that wrote it
    pub written_by: String,
    /// the `units` style (`lj`, `si`)
    pub units: String,
    /// the `atom_style` (`sphere` if the deck gave none)
    pub atom_style: String,
    /// the `dimension`, 2 or 3
    pub dimension: u64,
    /// per dimension, the letters of its lower and upper side (`p`, `f`, `s`, `m`)
    pub boundary: [[char; 2]; 3],
    /// the lower corner of the box
    pub boxlo: [f64; 3],
    /// the upper corner of the box
    pub boxhi: [f64; 3],
    /// the timestep the file was written at
    pub step: i64,
}

/// The checked body of a restart file: its magic, format version, length and CRC-32 as
/// `read_restart` checks them (a truncated or damaged file is refused, never read as whole).
pub fn checked_body(bytes: &[u8]) -> Result<(u32, &[u8])> {
    if bytes.len() < MAGIC.len() + 12 || &bytes[..MAGIC.len()] != MAGIC {
        return Err(Diag::new(
            "not a sable restart file (LAMMPS binary restart files cannot be read: convert with 'lmp -restart2data' and use read_data)",
        ));
    }
    let mut r = Reader {
        b: bytes,
        p: MAGIC.len(),
    };
    let version = r.u32()?;
    if !(OLDEST_READ..=FORMAT_VERSION).contains(&version) {
        return Err(Diag::new(format!(
            "restart format version {version}; this sable reads versions {OLDEST_READ} to {FORMAT_VERSION}"
        )));
    }
    let n = r.u64()? as usize;
    let start = r.p;
    if start.checked_add(n).and_then(|e| e.checked_add(4)) != Some(bytes.len()) {
        return Err(Diag::new(
            "the restart file is damaged or truncated (its length does not match its header)",
        ));
    }
    let b = &bytes[start..start + n];
    let crc = u32::from_le_bytes(bytes[start + n..].try_into().unwrap());
    if crc32fast::hash(b) != crc {
        return Err(Diag::new("the restart file is damaged (checksum mismatch)"));
    }
    Ok((version, b))
}

/// The header of a restart file's bytes, the whole file checked first as `read_restart` does.
pub fn read_header(bytes: &[u8]) -> Result<Header> {
    let (version, b) = checked_body(bytes)?;
    let mut r = Reader::new(b);
    let written_by = r.str()?;
    let units = r.str()?;
    let atom_style = r.str()?;
    let dimension = r.u64()?;
    let mut boundary = [['p'; 2]; 3];
    for d in boundary.iter_mut() {
        for s in d.iter_mut() {
            let c = r.u8()? as char;
            if Bound::from_letter(c).is_none() {
                return Err(Diag::new("bad boundary in restart file"));
            }
            *s = c;
        }
    }
    let mut boxlo = [0.0; 3];
    let mut boxhi = [0.0; 3];
    for v in boxlo.iter_mut().chain(boxhi.iter_mut()) {
        *v = r.f64()?;
    }
    // minlo, minhi, small (item 3), the number of types (item 4), then the step
    for _ in 0..9 {
        r.f64()?;
    }
    r.u64()?;
    let step = r.i64()?;
    Ok(Header {
        version,
        written_by,
        units,
        atom_style,
        dimension,
        boundary,
        boxlo,
        boxhi,
        step,
    })
}
