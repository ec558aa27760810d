//! No input may panic. Thousands of decks are made, deterministically, by small edits of the real
//! ones (the report's deck, tests/decks, the LAMMPS reference decks and tests/bad): a word deleted
//! or duplicated, a number replaced by `x`, `-1`, `0`, `1e400` or `NULL`, a line cut short, two
//! lines swapped, a `$`, `${`, `"`, `&` or `#` inserted. Each runs through the library inside
//! `catch_unwind`; runs are shortened to 0 or 3 steps and the commands that write files are
//! removed (the process also works in a scratch folder, in case a mutant writes one anyway).

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// xorshift64
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        self.0 = x;
        x
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }
}

struct Seed {
    name: String,
    text: String,
    /// mutants made from this deck
    count: usize,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn files(dir: &Path, keep: impl Fn(&str) -> bool) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file() && keep(&p.file_name().unwrap().to_string_lossy()))
        .collect();
    v.sort();
    v
}

/// A deck with the files it reads (`read_data`, `include`) named by absolute path, since the
/// mutants run elsewhere.
fn seed(path: &Path, count: usize) -> Seed {
    let dir = path.parent().unwrap();
    // bytes: some bad decks hold Latin-1 bytes on purpose
    let text = String::from_utf8_lossy(&std::fs::read(path).unwrap()).to_string();
    let text = text
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            match w.as_slice() {
                [c @ ("read_data" | "include"), f, rest @ ..] if dir.join(f).is_file() => {
                    let mut s = format!("{c} {}", dir.join(f).display());
                    for r in rest {
                        s.push(' ');
                        s.push_str(r);
                    }
                    s
                }
                _ => l.to_string(),
            }
        })
        .collect::<Vec<_>>()
        .join("\n");
    Seed {
        name: path.file_name().unwrap().to_string_lossy().to_string(),
        text,
        count,
    }
}

fn seeds() -> Vec<Seed> {
    let r = root();
    let mut v = Vec::new();
    for p in files(&r.join("reference/decks/report"), |n| !n.ends_with(".md")) {
        v.push(seed(&p, 400));
    }
    for p in files(&r.join("tests/decks"), |n| n.ends_with(".in")) {
        v.push(seed(&p, 250));
    }
    let mut cases: Vec<PathBuf> = std::fs::read_dir(r.join("reference/lammps"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_dir())
        .flat_map(|d| files(&d, |n| n.starts_with("in.")))
        .collect();
    cases.sort();
    for p in cases {
        v.push(seed(&p, 250));
    }
    for p in files(&r.join("tests/bad"), |n| n.ends_with(".in")) {
        v.push(seed(&p, 8));
    }
    v
}

fn is_number(w: &str) -> bool {
    w.parse::<f64>().is_ok()
}

/// One random edit of `lines`.
fn mutate(lines: &mut Vec<String>, rng: &mut Rng) {
    if lines.is_empty() {
        lines.push(String::new());
    }
    let li = rng.below(lines.len());
    let mut words: Vec<String> = lines[li].split_whitespace().map(String::from).collect();
    match rng.below(6) {
        0 if !words.is_empty() => {
            let k = rng.below(words.len());
            words.remove(k);
        }
        1 if !words.is_empty() => {
            let k = rng.below(words.len());
            let w = words[k].clone();
            words.insert(k, w);
        }
        2 => {
            // a number of this line, or of any line, replaced
            let nums: Vec<usize> = (0..words.len()).filter(|&k| is_number(&words[k])).collect();
            if nums.is_empty() {
                let k = rng.below(words.len() + 1);
                words.insert(k, "1".into());
            } else {
                let k = nums[rng.below(nums.len())];
                words[k] = rng.pick(&["x", "-1", "0", "1e400", "NULL"]).to_string();
            }
        }
        3 => {
            let l = &lines[li];
            let cut = rng.below(l.len() + 1);
            let cut = (0..=cut).rev().find(|&c| l.is_char_boundary(c)).unwrap();
            lines[li] = l[..cut].to_string();
            return;
        }
        4 => {
            let lj = rng.below(lines.len());
            lines.swap(li, lj);
            return;
        }
        _ => {
            let ins = rng.pick(&["$", "${", "\"", "&", "#"]);
            let k = rng.below(words.len() + 1);
            if rng.below(2) == 0 || words.is_empty() {
                words.insert(k, ins.to_string());
            } else {
                // glued to a word
                let k = k.min(words.len() - 1);
                if rng.below(2) == 0 {
                    words[k].insert_str(0, ins);
                } else {
                    words[k].push_str(ins);
                }
            }
        }
    }
    lines[li] = words.join(" ");
}

/// Shorten runs, drop the commands that write files (and dump_modify, undump with them).
fn tame(lines: Vec<String>, rng: &mut Rng) -> String {
    let mut out = Vec::new();
    for l in lines {
        let mut w: Vec<&str> = l.split_whitespace().collect();
        let first = w.first().copied().unwrap_or("");
        if first.starts_with("dump")
            || first == "undump"
            || first == "restart"
            || first == "log"
            || first.starts_with("write_")
            || (first == "print" && w.iter().any(|x| *x == "file" || *x == "append"))
        {
            continue;
        }
        // (a run whose length is a variable, `run ${nrun}`, is shortened too)
        if first == "run"
            && w.len() > 1
            && (w[1].parse::<u64>().is_ok_and(|n| n > 3) || w[1].contains('$'))
        {
            w[1] = if rng.below(2) == 0 { "0" } else { "3" };
            out.push(w.join(" "));
            continue;
        }
        out.push(l);
    }
    out.join("\n") + "\n"
}

#[test]
fn mutated_decks_never_panic() {
    // a scratch folder as the working directory, in case a mutant writes a file after all
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("no-panic");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    std::env::set_current_dir(&scratch).unwrap();
    // the decks that read the settled pile (`../make_pile/pile.data`) find it, so that their
    // mutants run their analysis commands instead of stopping at read_data
    let pile = scratch.parent().unwrap().join("make_pile");
    std::fs::create_dir_all(&pile).unwrap();
    std::fs::copy(
        root().join("reference/lammps/make_pile/pile.data"),
        pile.join("pile.data"),
    )
    .unwrap();

    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let mut mutants = Vec::new();
    for s in seeds() {
        let lines: Vec<String> = s.text.lines().map(String::from).collect();
        for k in 0..s.count {
            let mut m = lines.clone();
            // one edit for half of the mutants, two or three for the others
            let edits = [1, 1, 2, 3][rng.below(4)];
            for _ in 0..edits {
                mutate(&mut m, &mut rng);
            }
            mutants.push((format!("{}#{k}", s.name), tame(m, &mut rng)));
        }
    }
    assert!(mutants.len() >= 2000, "only {} mutants", mutants.len());

    let failures = Mutex::new(Vec::new());
    let start = std::time::Instant::now();
    let next = AtomicUsize::new(0);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    std::thread::scope(|s| {
        for _ in 0..threads {
            s.spawn(|| {
                while let Some((name, text)) = mutants.get(next.fetch_add(1, Ordering::Relaxed)) {
                    let r = catch_unwind(AssertUnwindSafe(|| {
                        // a mutant may loop for ever (a loop with a run in it whose next was
                        // removed): a budget of commands stops it
                        let _ = sable::run_deck_text_with_budget(name, text, Some(20_000));
                    }));
                    if let Err(p) = r {
                        let msg = p
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                            .unwrap_or_default();
                        failures
                            .lock()
                            .unwrap()
                            .push(format!("--- {name}: panic: {msg}\n{text}"));
                    }
                }
            });
        }
    });
    let mut failures = failures.into_inner().unwrap();
    failures.sort();
    eprintln!(
        "{} mutants in {:.1} s",
        mutants.len(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {} mutants panicked:\n{}",
        failures.len(),
        mutants.len(),
        failures.join("\n")
    );
}
