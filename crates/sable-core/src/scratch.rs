//! The files of `sable check`. A check writes nothing, but a deck may read back what it wrote
//! (a `print ... file` read by a file or atomfile variable or by `include`, a `write_restart`
//! read by `read_restart`, a `write_data` read by `read_data`): to see what the run would see,
//! what the check would have written is kept here, in memory, by absolute path, and the readers
//! look here first ([`read`]). Outside a check nothing is kept and every call is a no-op.

use std::collections::HashMap;
use std::path::PathBuf;
use std::sync::Mutex;

static FILES: Mutex<Option<HashMap<PathBuf, Vec<u8>>>> = Mutex::new(None);

/// From now on (for the whole process: `sable check`), writes are kept here instead of on disk.
pub fn enable() {
    let mut f = FILES.lock().unwrap_or_else(|e| e.into_inner());
    f.get_or_insert_with(HashMap::new);
}

/// Are writes kept here (a check)?
pub fn on() -> bool {
    FILES.lock().unwrap_or_else(|e| e.into_inner()).is_some()
}

/// A path as a key: absolute from the current folder (which `shell cd` may change).
fn key(path: &str) -> PathBuf {
    let p = PathBuf::from(path);
    if p.is_absolute() {
        p
    } else {
        std::env::current_dir().unwrap_or_default().join(p)
    }
}

/// Keep `data` as the content of `path` (appended to what it holds: what was kept, else what is
/// on disk). Returns false, keeping nothing, outside a check.
pub fn write(path: &str, data: &[u8], append: bool) -> bool {
    let mut f = FILES.lock().unwrap_or_else(|e| e.into_inner());
    let Some(files) = f.as_mut() else {
        return false;
    };
    let k = key(path);
    if append {
        match files.get_mut(&k) {
            Some(v) => v.extend_from_slice(data),
            None => {
                let mut v = std::fs::read(&k).unwrap_or_default();
                v.extend_from_slice(data);
                files.insert(k, v);
            }
        }
    } else {
        files.insert(k, data.to_vec());
    }
    true
}

/// What a check wrote at `path`, if it did.
pub fn read(path: &str) -> Option<Vec<u8>> {
    let f = FILES.lock().unwrap_or_else(|e| e.into_inner());
    f.as_ref()?.get(&key(path)).cloned()
}

/// Does `path` exist, on disk or among what a check wrote?
pub fn exists(path: &str) -> bool {
    std::path::Path::new(path).is_file() || read(path).is_some()
}
