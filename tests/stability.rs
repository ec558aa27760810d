//! The stability checks never stop a run that is physically fine, and name the true cause when
//! they stop one (issue 17, point 2). Only a non-finite value or a bead moving farther than its
//! radius in one step stops a run, and an energy gain only when the time step explains it;
//! `-stability warn|off` relaxes them.

mod common;
use common::*;
use std::process::Command;

fn run(name: &str, deck: &str, extra: &[&str]) -> (bool, String) {
    let dir = fresh_dir(name);
    std::fs::write(dir.join("in.deck"), deck).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.deck", "-log", "log.lammps"])
        .args(extra)
        .current_dir(&dir)
        .output()
        .unwrap();
    let screen =
        String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    (o.status.success(), screen)
}

/// The thermo rows of a screen: (step, values...).
fn rows(screen: &str) -> Vec<Vec<f64>> {
    screen
        .lines()
        .filter_map(|l| {
            let v: Vec<f64> = l
                .split_whitespace()
                .map(|w| w.parse().ok())
                .collect::<Option<_>>()?;
            (!v.is_empty()).then_some(v)
        })
        .collect()
}

#[test]
fn gravity_along_a_periodic_axis_does_work_and_the_run_goes_on() {
    // tests/decks/chute_periodic.in: 320 beads on a floor under gravity tilted by 26 degrees
    // along the periodic x axis (fix gravity chute, as the second run of LAMMPS's
    // examples/pour): gravity keeps doing work, the beads wrap around x and speed up. The old
    // energy guard counted the potential energy from wrapped positions and stopped this run at
    // step 100 as "unstable"; the work of gravity is now counted on unwrapped positions
    let deck = std::fs::read_to_string(root().join("tests/decks/chute_periodic.in")).unwrap();
    let (ok, screen) = run("stability-chute", &deck, &[]);
    assert!(ok, "{screen}");
    assert!(!screen.contains("energy grew"), "{screen}");
    let r = rows(&screen);
    let last = r.last().unwrap();
    assert_eq!(last[0], 12000.0, "{screen}");
    // the kinetic energy grows as the beads run down the chute: more than tenfold
    assert!(last[2] > 10.0 * r[0][2], "ke {} -> {}", r[0][2], last[2]);
}

/// Two beads of diameter 1 and density 1 at `x2` from each other, gran/hooke/history kn 2000,
/// gamma_n 10, no friction, no gravity, released from rest.
fn pair_deck(x2: f64, kn: f64, dt: f64, steps: i64) -> String {
    format!(
        "units lj\natom_style sphere\nboundary p p p\nnewton off\ncomm_modify vel yes\n\
         region box block -10 10 -10 10 -10 10 units box\ncreate_box 1 box\n\
         create_atoms 1 single 0 0 0 units box\ncreate_atoms 1 single {x2} 0 0 units box\n\
         set type 1 diameter 1.0\nset type 1 density 1.0\nneighbor 0.2 bin\n\
         pair_style gran/hooke/history {kn} NULL 10 NULL 0 0\npair_coeff * *\n\
         timestep {dt}\nfix 1 all nve/sphere\n\
         variable dv equal vx[2]-vx[1]\nthermo_style custom step ke v_dv\n\
         thermo_modify format float %.15g\nthermo 1000\nrun {steps}\n"
    )
}

#[test]
fn beads_created_overlapping_fly_apart_at_the_speed_of_their_elastic_energy() {
    // Two beads created 40 % of a diameter into each other: the released elastic energy
    // (kn delta^2 / 2, counted by the energy watch) is no instability. The run goes on, and the
    // beads part at the speed of the damped spring released from rest at -delta0: with
    // w0^2 = kn/meff, gamma = gamma_n, wd = sqrt(w0^2 - gamma^2/4), the overlap closes at
    // wd t* = pi - atan(2 wd / gamma), at relative speed delta0 w0^2/wd exp(-gamma t*/2) sin(wd t*).
    // dt = 1e-4 is 1/360 of the contact time: velocity Verlet's error is O((w0 dt)^2) ~ 1e-5
    let (kn, gn, delta0) = (2000.0f64, 10.0f64, 0.4f64);
    let (ok, screen) = run(
        "stability-overlap",
        &pair_deck(1.0 - delta0, kn, 1e-4, 5000),
        &[],
    );
    assert!(ok, "{screen}");
    assert!(
        !screen.contains("WARNING: the mechanical energy"),
        "{screen}"
    );
    let m = std::f64::consts::PI / 6.0;
    let w0 = (kn / (m / 2.0)).sqrt();
    let wd = (w0 * w0 - gn * gn / 4.0).sqrt();
    let ts = (std::f64::consts::PI - (2.0 * wd / gn).atan()) / wd;
    let v = delta0 * w0 * w0 / wd * (-gn * ts / 2.0).exp() * (wd * ts).sin();
    let last = rows(&screen).last().unwrap().clone();
    assert_eq!(last[0], 5000.0);
    let rel = (last[2] - v).abs() / v;
    eprintln!(
        "separation speed {} (analytic {v}): relative error {rel:.2e}",
        last[2]
    );
    assert!(rel < 1e-3, "separation speed {} against {v}", last[2]);
}

#[test]
fn two_beads_at_one_point_are_a_bad_start_not_a_bad_time_step() {
    let (ok, screen) = run(
        "stability-same-point",
        &pair_deck(0.0, 2000.0, 1e-4, 100),
        &[],
    );
    assert!(!ok, "{screen}");
    assert!(
        screen.contains("a bad start, not the time step: atoms 1 and 2 started at the same point"),
        "{screen}"
    );
    assert!(!screen.contains("likely cause: dt"), "{screen}");
}

#[test]
fn a_blow_up_from_a_deep_overlap_names_the_overlap() {
    // a bead of diameter 0.2 created 27 % into one of diameter 2 (centres 0.8 apart, contact at
    // 1.1): its elastic energy throws the small bead out at about delta w0 = 200, farther
    // than its radius in one step of dt = 8e-4, although dt is only 28 % of the contact's
    // stability limit 2/w0 (w0 = sqrt(kn/meff), meff about the small bead's mass): the cause is
    // the start, and the message says so
    let deck = pair_deck(0.8, 2000.0, 8e-4, 100).replace(
        "set type 1 diameter 1.0\n",
        "set atom 1 diameter 2.0\nset atom 2 diameter 0.2\n",
    );
    assert!(deck.contains("set atom 2 diameter 0.2"));
    let (ok, screen) = run("stability-deep", &deck, &[]);
    assert!(!ok, "{screen}");
    assert!(screen.contains("more than its radius"), "{screen}");
    assert!(
        screen
            .contains("a bad start, not the time step: atoms 1 and 2 started 27% into each other"),
        "{screen}"
    );
}

#[test]
fn a_time_step_beyond_the_limit_stops_and_names_it_and_stability_off_lets_it_run() {
    // dt = 3 x the stability limit 2/w0 of the bead-bead contact, beads touching at rest
    let m = std::f64::consts::PI / 6.0;
    let dt = 3.0 * 2.0 / (2000.0f64 / (m / 2.0)).sqrt();
    let deck = pair_deck(0.95, 2000.0, dt, 200);
    let (ok, screen) = run("stability-dt", &deck, &[]);
    assert!(!ok, "{screen}");
    assert!(screen.contains("likely cause: dt"), "{screen}");
    assert!(screen.contains("is beyond the stability limit"), "{screen}");
    // -stability warn: the displacement stop is a warning, a non-finite value still stops
    let (_, warn) = run("stability-dt-warn", &deck, &["-stability", "warn"]);
    assert!(
        warn.contains("WARNING: the run went unstable") && warn.contains("-stability warn"),
        "{warn}"
    );
    // -stability off: nothing is checked, as in LAMMPS: the run reaches its end
    let (ok, off) = run("stability-dt-off", &deck, &["-stability", "off"]);
    assert!(ok, "{off}");
    assert_eq!(rows(&off).last().unwrap()[0], 200.0, "{off}");
    // a bad value of the option is refused
    let (ok, bad) = run("stability-bad-option", &deck, &["-stability", "maybe"]);
    assert!(
        !ok && bad.contains("-stability takes stop, warn or off, not 'maybe'"),
        "{bad}"
    );
}

#[test]
fn the_checks_change_no_result() {
    // a physically fine run gives the same bytes with the checks on and off
    let deck = std::fs::read_to_string(root().join("tests/decks/chute_periodic.in"))
        .unwrap()
        .replace("run             12000", "run             3000")
        + "write_dump all custom final.dump id x y z vx vy vz modify sort id format float %.17g\n";
    let (ok, _) = run("stability-same-on", &deck, &[]);
    assert!(ok);
    let (ok, _) = run("stability-same-off", &deck, &["-stability", "off"]);
    assert!(ok);
    let read = |n: &str| std::fs::read(fresh_dir_path(n).join("final.dump")).unwrap();
    assert_eq!(read("stability-same-on"), read("stability-same-off"));
}

fn fresh_dir_path(name: &str) -> std::path::PathBuf {
    std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("runs")
        .join(name)
}

#[test]
fn a_start_overlap_is_not_blamed_for_another_bead() {
    // beads 1 and 2 start 25 % into each other; bead 3, far away, is thrown at a speed that
    // crosses its radius in one step: the start is not the cause of that
    let deck = pair_deck(0.75, 2000.0, 1e-4, 100).replace(
        "set type 1 diameter 1.0\n",
        "create_atoms 1 single 5 5 5 units box\nset type 1 diameter 1.0\nset atom 3 vx 1e4\n",
    );
    let (ok, screen) = run("stability-other-bead", &deck, &[]);
    assert!(!ok, "{screen}");
    assert!(screen.contains("atom 3 moved"), "{screen}");
    assert!(!screen.contains("bad start"), "{screen}");
}

#[test]
fn clear_keeps_the_stability_option() {
    // -stability off survives `clear` at the top of a deck: the run beyond the limit finishes
    let m = std::f64::consts::PI / 6.0;
    let dt = 3.0 * 2.0 / (2000.0f64 / (m / 2.0)).sqrt();
    let deck = format!("clear\n{}", pair_deck(0.95, 2000.0, dt, 200));
    let (ok, off) = run("stability-clear-off", &deck, &["-stability", "off"]);
    assert!(ok, "{off}");
}
