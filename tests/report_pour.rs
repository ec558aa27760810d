//! The report's pour deck (Appendix C, deck 1), as printed in 2013 syntax, runs on sable and
//! follows LAMMPS 2025 on the same deck in modern syntax (reference/lammps/pour_full).
//! The whole deck runs (110,000 steps, 10,000 beads): a few minutes.

mod common;
use common::*;
use sable::io::dump_read::read_thermo;

#[test]
fn report_pour_deck_runs_as_printed_and_follows_lammps() {
    let deck = root().join("reference/decks/report/in.pour");
    let r = run_sable("report-pour", &deck, &[], &["-log", "log.lammps"]);
    assert!(r.ok, "{}\n{}", r.stdout, r.stderr);

    // each 2013 form accepted, with one line naming its modern form
    for (old, modern) in [
        ("communicate single vel yes", "comm_modify mode single vel yes"),
        ("wall/gran 5200 NULL 5.2 NULL 0.5 0", "wall/gran granular hooke 5200 5.2 tangential linear_history 1485.7142857142858 0 0.5 damping mass_velocity zplane 0.0 2000.0"),
        ("diam 1 1", "diam one 1"),
        ("dynamic yes", "dynamic/dof yes"),
    ] {
        let line = r.stdout.lines().find(|l| l.contains(old) && l.contains(modern));
        assert!(line.is_some(), "no one-line note for '{old}' -> '{modern}':\n{}", r.stdout);
    }
    // the folder of the restart file is created at once, with a note
    assert!(
        r.stdout.contains("created the folder ./initialisation"),
        "{}",
        r.stdout
    );
    assert!(r
        .dir
        .join("initialisation/nom_du_fichier_depart.110000")
        .exists());
    assert!(r.dir.join("nom_du_fichier").exists());

    let ours = read_thermo(&r.log());
    let lammps =
        read_thermo(&std::fs::read_to_string(reference("pour_full").join("log.lammps")).unwrap());
    assert_eq!(ours.len(), 2, "two runs");
    assert_eq!(lammps.len(), 2);
    for run in 0..2 {
        let (a, b) = (&ours[run].1, &lammps[run].1);
        assert_eq!(a.len(), b.len(), "thermo lines of run {run}");
        for (x, y) in a.iter().zip(b) {
            assert_eq!(x[0], y[0], "step");
            // the same beads inserted at every event: the same atom count at every thermo line
            assert_eq!(x[1], y[1], "atoms at step {}", x[0]);
            // before the first beads reach the floor (step ~11,500) the pour is deterministic:
            // ke and erotate agree to the 8 digits sable prints for this deck
            if x[0] <= 11000.0 {
                for k in 2..4 {
                    let tol = 5e-8 * y[k].abs() + 1e-300;
                    assert!(
                        (x[k] - y[k]).abs() <= tol,
                        "step {} column {k}: {} vs LAMMPS {}",
                        x[0],
                        x[k],
                        y[k]
                    );
                }
            }
        }
    }
    let last = ours[1].1.last().unwrap();
    assert_eq!(last[1], 10000.0, "final atom count");

    // the restart file reads back: 10,000 beads in the same box
    let check = r.dir.join("in.check");
    std::fs::write(
        &check,
        "read_restart initialisation/nom_du_fichier_depart.110000\nprint \"ATOMS $(atoms) STEP $(step) ZLO $(zlo)\"\n",
    )
    .unwrap();
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_sable"))
        .args(["-in", "in.check", "-log", "none"])
        .current_dir(&r.dir)
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{s}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(s.contains("ATOMS 10000 STEP 110000 ZLO -0.5"), "{s}");
}
