//! Issue 8, point 6: no input crashes sable. Decks are generated from the command table
//! (`sable::commands::table()`, the style tables of pair, fix and compute, the variable styles)
//! with argument words drawn from numbers, IDs, keywords and `$`, quote and continuation
//! characters, after an optional valid set-up, and run through the library: none may panic,
//! take longer than 20 s (a hang), or overflow the stack (that would abort this test). The
//! corpus in tests/fuzz/corpus/ (decks that once gave a message of a new kind) runs first.
//!
//!   SABLE_FUZZ_SECONDS=600 cargo test --release --test fuzz_decks -- --nocapture   (10 minutes)
//!   SABLE_FUZZ_SAVE=1 ...   also writes decks with new kinds of message to the corpus
//!
//! By default (CI) it runs for 60 s.

use std::collections::HashSet;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// splitmix64: a small deterministic generator (the run is reproducible from its seed)
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn pick<'a>(&mut self, xs: &[&'a str]) -> &'a str {
        xs[self.below(xs.len())]
    }
    fn chance(&mut self, p: f64) -> bool {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 <= p
    }
}

const NUMBERS: &[&str] = &[
    "0",
    "1",
    "2",
    "3",
    "-1",
    "0.5",
    "1.0",
    "10",
    "1e-3",
    "1e400",
    "-1e400",
    "nan",
    "inf",
    "1e9",
    "2147483648",
    "99999999999999999999",
    "0.0001",
    "5200",
    "6.3",
    "-0",
    "1.5e",
    "0x10",
    "",
];
const WORDS: &[&str] = &[
    "all",
    "box",
    "NULL",
    "INF",
    "EDGE",
    "SELF",
    "then",
    "else",
    "elif",
    "yes",
    "no",
    "in",
    "out",
    "side",
    "units",
    "lattice",
    "region",
    "group",
    "type",
    "id",
    "x",
    "y",
    "z",
    "vx",
    "xmu",
    "wiggle",
    "shear",
    "zplane",
    "xplane",
    "zcylinder",
    "granular",
    "hooke",
    "tangential",
    "linear_history",
    "damping",
    "mass_velocity",
    "limit_damping",
    "mindlin",
    "rolling",
    "twisting",
    "sds",
    "marshall",
    "jkr",
    "hertz/material",
    "open",
    "move",
    "variable",
    "linear",
    "every",
    "upto",
    "pre",
    "post",
    "sort",
    "format",
    "float",
    "%.17g",
    "%d",
    "first",
    "delete",
    "clear",
    "loop",
    "pad",
    "next",
    "label",
    "top",
    "v_x",
    "v_nope",
    "c_1",
    "c_thermo_temp",
    "f_1",
    "${x}",
    "$x",
    "$(1/0)",
    "$(v_x*2)",
    "${undefined}",
    "$",
    "\"",
    "'",
    "\"a b\"",
    "&",
    "#",
    "*",
    "1*2",
    "*3",
    "1:2",
    "<",
    ">=",
    "<>",
    "==",
    "count(all)",
    "xcm(all,x)",
    "dump.*",
    "data.x",
    "custom",
    "xyz",
    "id",
    "mol",
    "basis",
    "random",
    "single",
    "overlap",
    "maxtry",
    "seed",
    "dist",
    "gaussian",
    "mom",
    "rot",
    "temp",
    "sum",
    "zero",
    "angular",
    "compress",
    "fraction",
    "ave",
    "running",
    "window",
    "norm",
    "mode",
    "vector",
    "scalar",
    "bin/1d",
    "chunk/atom",
    "c_m[*]",
    "v_w[9]",
    "prism",
    "rotate",
];

/// A valid start, so that generated commands reach the engine.
const PREFIXES: &[&str] = &[
    "units si\natom_style sphere\nboundary p p fm\nregion box block 0 6 0 6 0 10\ncreate_box 2 box\ncreate_atoms 1 random 20 5 NULL\nvariable x equal 1.5\npair_style gran/hooke/history 5200 NULL 5.2 NULL 0.5 0\npair_coeff * *\nfix 1 all nve/sphere\nfix 2 all gravity 1 vector 0 0 -1\ncompute 1 all erotate/sphere\n",
    "units lj\natom_style sphere\nlattice fcc 0.8\nregion box block 0 3 0 3 0 3\ncreate_box 1 box\ncreate_atoms 1 box\nvelocity all create 1.0 87287\nvariable x equal 2\n",
    "variable x index 1 2 3\nlabel top\n",
    "dimension 2\natom_style sphere\nboundary f fm p\nregion box block 0 20 0 20 -0.5 0.5\ncreate_box 2 box\ncreate_atoms 1 random 20 5 NULL\nvariable x equal 1.5\npair_style gran/hertz/history 4000 NULL 100 NULL 0.5 0\npair_coeff * *\nfix 1 all nve/sphere disc\nfix 2 all gravity 1 spherical 0 -180\nfix 3 all enforce2d\n",
    "",
];

/// Valid commands of granular decks: a generated deck takes some of them with one word changed,
/// so that it gets past its set-up and into the engine.
const TEMPLATES: &[&str] = &[
    "run 5",
    "region fc cone z 0 0 0.5 3 0 5 side in units box open 1 open 2",
    "region fp cylinder z 0 0 0.5 -2 0 side in units box open 2",
    "region fu union 2 fc fp",
    "fix fw all wall/gran/region hertz/history 2000 NULL 50 NULL 0.5 1 region fu",
    "region fb block -2 2 -2 2 0 3 side out units box open 6 rotate v_x 0 0 0 0 0 1",
    "region fi intersect 2 fp fb side in",
    "fix fw2 all wall/gran/region hooke 2000 NULL 50 NULL 0.5 0 region fi",
    "change_box all x scale 1.1 y volume z volume remap",
    "change_box all boundary p p fm z delta -0.5 0.5 units box",
    "change_box all x final -3 3 set y delta 0.1 -0.1 remap ortho units lattice",
    "group gv variable x",
    "group gi id <> 2 9",
    "group gt type 1:3:2",
    "group gv clear",
    "group gi delete",
    "group gd dynamic all region box every 3",
    "group gd static",
    "group gd dynamic all var v",
    "fix fa gd addforce 0 0 1",
    "region fpl plane 0 0 0 0 0 1 side in units box rotate v_x 0 0 0 0 0 1",
    "fix fw3 all wall/gran/region granular hertz/material 1e4 0.2 0.3 tangential mindlin NULL 1.0 0.5 damping tsuji region fpl",
    "region fsp sphere 0 0 0 3 side in units box move v_x NULL NULL",
    "fix fw4 all wall/gran/region hooke/history 2000 NULL 50 NULL 0.5 1 region fsp",
    "set atom 1:3 type 1",
    "set atom 1*3 type 1",
    "processors * * 1 grid onelevel map xyz",
    "processors 1 1 1 grid twolevel 1 * * 1 map cart/reorder file procs.fz",
    "comm_style tiled",
    "comm_style brick",
    "balance 1.1 shift xy 10 1.1",
    "balance 1.0 x uniform y uniform z uniform out balance.fz",
    "balance 0.9 rcb sort yes old",
    "fix b all balance 10 1.1 shift xyz 5 1.05",
    "fix b all balance 0 0.5 rcb weight time 1.0 out fix_balance.fz",
    "run 3 upto",
    "fix w all wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7 0 0.5 damping mass_velocity zplane 0 2000 wiggle z 1 6.3",
    "fix w all wall/gran 5200 NULL 5.2 NULL 0.5 0 zplane 0.0 2000.0",
    "pair_style granular",
    "pair_coeff * * hertz/material 1e6 0.5 0.3 tangential mindlin NULL 0.5 0.3 damping tsuji rolling sds 100 1 0.1 twisting marshall",
    "pair_coeff * * jkr 1e6 0.5 0.3 10 tangential mindlin_rescale/force NULL 1 0.3 twisting sds 10 1 0.1",
    "pair_coeff * * hooke 5200 5.2 tangential linear_history 1485.7 0.5 0.5 damping mass_velocity limit_damping cutoff 2",
    "fix p all pour 10 1 4767548 vol 0.4 10 diam 1 1 region box",
    "fix m all move wiggle 0 0 0.5 2.0",
    "fix f all freeze",
    "fix prop all property/atom mol ghost yes",
    "fix r all rigid/small molecule",
    "fix r all rigid/small molecule mol m reinit yes",
    "molecule m mol.fz scale 1.5 toff 0",
    "fix p all pour 4 0 4767548 vol 0.1 10 region box mol m rigid r",
    "dump d all custom 2 dump.fz id type x y z vx c_1",
    "dump_modify d sort id format float %.17g",
    "dump a all atom 3 dump.atom.fz",
    "dump_modify a scale no image yes",
    "thermo_style custom step atoms ke c_1 v_x",
    "thermo 1",
    "variable a loop 3",
    "variable s string abc",
    "variable e equal v_x*2+step",
    "if \"${x} > 1\" then \"print big\" else \"print small\"",
    "displace_atoms all random 0.1 0.1 0.1 5",
    "displace_atoms all move 0.1 0 0 units box",
    "delete_atoms overlap 0.5 all all",
    "delete_atoms region box compress no",
    "set group all diameter 0.9 density 2.5",
    "set type 1 type/fraction 2 0.5 77",
    "velocity all create 1.0 5 dist gaussian loop geom",
    "velocity all zero angular",
    "compute d all displace/atom",
    "compute s all stress/atom NULL virial",
    "neigh_modify delay 0 every 1 check yes",
    "neighbor 0.2 bin",
    "timestep 0.001",
    "group low region box",
    "create_atoms 1 single 1 1 1",
    "lattice sc 1.0",
    "region c cylinder z 3 3 2 0 10",
    "write_restart restart.fz",
    "read_restart restart.fz",
    "write_data data.fz",
    "label here",
    "jump SELF here",
    "next a",
    "print \"x is ${x} $(v_x*2:%.3f)\"",
    "clear",
    "include in.nothing",
    "pair_style hybrid/overlay gran/hooke/history 5200 NULL 5.2 NULL 0.5 0 lubricate 1 1 1 1.05 1.5",
    "pair_coeff * * gran/hooke/history",
    "pair_coeff 1 1 lubricate",
    "compute m all msd com yes",
    "compute r all reduce max vz c_d[4] v_a",
    "compute k all chunk/atom bin/1d z lower 0.5 units box",
    "compute n all coord/atom cutoff 1.0",
    "compute ct all contact/atom",
    "compute pa all property/atom radius omegaz",
    "compute pl all pair/local dist force p1",
    "compute pr all property/local patom1 patom2",
    "compute cm all com",
    "fix t all ave/time 1 2 2 c_1 v_x file avt.fz mode scalar",
    "fix t all ave/time 1 1 1 c_m[*] mode vector ave running",
    "fix c all ave/chunk 1 2 2 k density/mass vz norm sample file chunks.fz",
    "fix a all ave/atom 1 2 2 vx c_d[4]",
    "fix pf all print 2 \"step $(step) ${x}\" file print.fz screen no",
    "dump l all local 2 dump.local.fz c_pl[*]",
    "variable v atom vz*mass+gmask(all)",
    "variable w vector [1,2,3]",
    "variable u vector c_m*2",
    "region p prism 0 4 0 4 0 4 1 0 0",
    "region mv sphere 2 2 2 1 move v_x NULL NULL",
    "region rt block 0 2 0 2 0 2 rotate v_x 1 1 1 0 0 1",
    "thermo_style custom step c_r f_t v_w[2] c_cm[3]",
    "displace_atoms all ramp x 0 1 z 0 4 units box",
    "displace_atoms all rotate 3 3 3 0 0 1 45 units box",
    "displace_atoms all move v_x v_v 0",
    "delete_atoms random fraction 0.3 yes all NULL 99",
    "delete_atoms random count 5 no all box 99",
    "delete_atoms variable v",
    "delete_atoms porosity box 0.2 77",
    "region k cone z 3 3 0.5 2 EDGE 4 units box",
    "region k2 cone y 3 3 1 0 0 INF side out",
    "region el ellipsoid 3 3 3 2 1 0.5 units box",
    "print \"2\" file af.fz screen no",
    "print \"1 0.5\" append af.fz screen no",
    "variable af atomfile af.fz",
    "next af",
    "variable tw atom v_af*2",
    "compute k2 all chunk/atom bin/2d x lower 1 z lower 0.5 units box",
    "compute k3 all chunk/atom bin/3d x 0.5 2 y center 1 z upper 3 bound z 0 4 discard no",
    "fix c2 all ave/chunk 1 2 2 k2 vx vz density/number file map.fz",
    "compute ma all msd average yes com yes",
    "compute rr all reduce max vz z x replace 2 1 replace 3 1",
    "compute rx all reduce maxabs vx c_d[4] inputs peratom",
    "fix to all ave/time 1 2 2 c_1 v_x off 2 ave running overwrite file avo.fz",
    "fix ta all ave/time 1 2 4 c_1 ave window 3 append avo.fz",
    "fix co all ave/chunk 1 2 2 k vz ave running overwrite append cho.fz",
    "compute ks all chunk/atom bin/sphere 3 3 3 0 3 4 pbc yes",
    "compute kc all chunk/atom bin/cylinder z lower 1 3 3 0.5 2.5 3 discard yes",
    "fix cs all ave/chunk 1 1 1 ks density/mass vx file sph.fz",
    "create_atoms 1 box subset 5 77",
    "create_atoms 1 region box ratio 0.3 77 basis 1 1",
    "variable ix internal 0",
    "create_atoms 1 box var x set x ix",
    "set group all diameter v_v density v_v",
    "set type 1 type/ratio 2 0.5 77",
    "set group all type/subset 2 3 77 omega v_v 0 1",
    "compute pl all pair/local dist force",
    "compute gl all reduce max c_pl[1] c_pl[2] replace 2 1 inputs local",
    "displace_atoms all move 1e300 -1e300 0 units box",
    "replicate 2 1 1",
    "replicate 1 2 1 bond/periodic",
    "fix p2 all pour 30 1 4767548 vol 0.3 10 diam range 0.5 1.0 vel -1 1 -0.5 region box",
    "fix e all enforce2d",
    "fix g all gravity 1 vector 1 -1 0",
    "fix g all gravity 1 chute 20",
    "create_atoms 2 single 5 5 0",
    "compute ts all temp/sphere dof rotate",
    "velocity all create 1.0 4928459 loop geom",
    "neighbor 0.3 multi",
    "neigh_modify collection/type 2 1 2",
    "neigh_modify collection/interval 2 0.5 1.5",
];

fn generated_deck(rng: &mut Rng) -> String {
    let commands: Vec<&str> = sable::commands::table().keys().copied().collect();
    let pair: Vec<&str> = sable::pair::table::styles().keys().copied().collect();
    let fix: Vec<&str> = sable::fix::table::styles().keys().copied().collect();
    let compute: Vec<&str> = sable::compute::table::styles().keys().copied().collect();
    let var = sable::input::variables::STYLES;
    let mut deck = String::from(rng.pick(PREFIXES));
    let word = |rng: &mut Rng| -> String {
        match rng.below(10) {
            0..=3 => rng.pick(NUMBERS).to_string(),
            4..=8 => rng.pick(WORDS).to_string(),
            _ => rng.pick(&commands).to_string(),
        }
    };
    if rng.chance(0.5) {
        // valid commands with one word changed (or none)
        for _ in 0..1 + rng.below(8) {
            let mut w: Vec<String> = rng
                .pick(TEMPLATES)
                .split_whitespace()
                .map(String::from)
                .collect();
            if rng.chance(0.7) {
                let k = rng.below(w.len());
                w[k] = if rng.chance(0.5) {
                    rng.pick(NUMBERS).to_string()
                } else {
                    rng.pick(WORDS).to_string()
                };
            }
            deck.push_str(&w.join(" "));
            deck.push('\n');
        }
        return deck;
    }
    for _ in 0..1 + rng.below(12) {
        let c = if rng.chance(0.03) {
            rng.pick(sable::commands::NOT_YET)
        } else {
            rng.pick(&commands)
        };
        let mut line = vec![c.to_string()];
        // the leading words the command expects, so that its style's parser runs
        match c {
            "fix" => {
                line.push(rng.pick(&["1", "w", "p", "9"]).into());
                line.push(rng.pick(&["all", "nope"]).into());
                line.push(rng.pick(&fix).into());
            }
            "compute" => {
                line.push(rng.pick(&["c1", "1"]).into());
                line.push("all".into());
                line.push(rng.pick(&compute).into());
            }
            "pair_style" => line.push(rng.pick(&pair).into()),
            "variable" => {
                line.push(rng.pick(&["x", "y", "a"]).into());
                line.push(rng.pick(var).into());
            }
            "region" => {
                line.push(rng.pick(&["r", "box"]).into());
                line.push(rng.pick(&["block", "cylinder", "sphere"]).into());
            }
            "if" => {
                line.push(format!(
                    "\"{} {} {}\"",
                    word(rng),
                    rng.pick(&["<", "==", "&&", "!="]),
                    word(rng)
                ));
                line.push("then".into());
                line.push(format!("\"{} {}\"", rng.pick(&commands), word(rng)));
            }
            _ => {}
        }
        for _ in 0..rng.below(9) {
            line.push(word(rng));
        }
        let mut text = line.join(" ");
        if rng.chance(0.05) {
            text.push_str(" &");
        }
        deck.push_str(&text);
        deck.push('\n');
    }
    deck
}

/// The kind of a message: its command and the first four words of what it says, without the
/// file, line, offending word or numbers.
fn kind(msg: &str) -> String {
    let parts: Vec<&str> = msg.splitn(4, ": ").collect();
    let (command, rest) = match parts.as_slice() {
        [_, _, c, r] => (*c, *r),
        _ => ("", msg),
    };
    let rest = rest
        .strip_prefix('\'')
        .and_then(|r| r.split_once("': "))
        .map_or(rest, |(_, m)| m);
    let words: Vec<&str> = rest
        .split_whitespace()
        .filter(|w| !w.chars().any(|c| c.is_ascii_digit()))
        .take(4)
        .collect();
    format!("{command}: {}", words.join(" "))
}

#[test]
fn generated_decks_never_panic_or_hang() {
    let seconds: u64 = std::env::var("SABLE_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(60);
    let save = std::env::var("SABLE_FUZZ_SAVE").is_ok();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let corpus_dir = root.join("tests/fuzz/corpus");
    // a scratch folder as the working directory: decks may write files
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fuzz-decks");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    std::env::set_current_dir(&scratch).unwrap();

    let mut corpus: Vec<(String, String)> = std::fs::read_dir(&corpus_dir)
        .map(|d| {
            d.filter_map(|e| e.ok())
                .map(|e| e.path())
                .filter(|p| p.extension().is_some_and(|x| x == "in"))
                .map(|p| {
                    (
                        p.file_name().unwrap().to_string_lossy().to_string(),
                        std::fs::read_to_string(&p).unwrap(),
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    corpus.sort();
    let ncorpus = corpus.len();

    let start = Instant::now();
    // a deck that never ends would hang the test, and CI with it: a watchdog prints the deck
    // that runs past 60 s and ends the process with a failure
    let current: std::sync::Arc<std::sync::Mutex<(Instant, String)>> =
        std::sync::Arc::new(std::sync::Mutex::new((Instant::now(), String::new())));
    {
        let current = current.clone();
        std::thread::spawn(move || loop {
            std::thread::sleep(Duration::from_secs(1));
            let (since, deck) = current
                .lock()
                .map(|g| g.clone())
                .unwrap_or_else(|e| e.into_inner().clone());
            if !deck.is_empty() && since.elapsed() > Duration::from_secs(60) {
                eprintln!("--- a deck has run for over 60 s (a hang):\n{deck}");
                std::process::exit(101);
            }
        });
    }
    let mut rng = Rng(0x5AB1_E000_0000_0008);
    let mut kinds: HashSet<String> = HashSet::new();
    let mut failures = Vec::new();
    let (mut n, mut saved, mut slowest) = (0usize, 0usize, (0.0f64, String::new()));
    let mut queue = corpus.into_iter();
    loop {
        let (name, deck) = match queue.next() {
            Some(c) => c,
            None => {
                if start.elapsed() >= Duration::from_secs(seconds) {
                    break;
                }
                (format!("generated-{n}.in"), generated_deck(&mut rng))
            }
        };
        n += 1;
        let t = Instant::now();
        if let Ok(mut g) = current.lock() {
            *g = (t, deck.clone());
        }
        let r = catch_unwind(AssertUnwindSafe(|| {
            // the message only (the error's size does not matter here)
            sable::run_deck_text_with_budget(&name, &deck, Some(5_000))
                .1
                .map_err(|e| e.to_string())
        }));
        let dt = t.elapsed().as_secs_f64();
        if dt > slowest.0 {
            slowest = (dt, deck.clone());
        }
        match r {
            Err(p) => {
                let msg = p
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                failures.push(format!("--- {name}: panic: {msg}\n{deck}"));
            }
            Ok(res) => {
                if dt > 20.0 {
                    failures.push(format!("--- {name}: took {dt:.1} s (a hang?)\n{deck}"));
                }
                if let Err(e) = res {
                    let k = kind(&e);
                    if kinds.insert(k) && save && !name.starts_with("corpus-") && saved < 400 {
                        saved += 1;
                        let f = corpus_dir.join(format!("corpus-{:04}.in", ncorpus + saved));
                        std::fs::write(f, &deck).unwrap();
                    }
                }
            }
        }
    }
    eprintln!(
        "{n} decks ({ncorpus} from the corpus) in {:.1} s, {} kinds of error message, {saved} saved; slowest {:.2} s",
        start.elapsed().as_secs_f64(),
        kinds.len(),
        slowest.0
    );
    assert!(n > ncorpus, "no deck was generated");
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
