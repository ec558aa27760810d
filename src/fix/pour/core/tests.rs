//! Tests of the pour algorithm against LAMMPS 22 Jul 2025 (values printed by its binary).

#![allow(clippy::excessive_precision, clippy::neg_multiply)]
use super::*;
use crate::domain::Bound;

fn slab() -> PourRegion {
    PourRegion::Block {
        lo: [-9.0, -9.0, 150.0],
        hi: [9.0, 9.0, 199.0],
    }
}
const BLO: [f64; 3] = [-10.0, -10.0, -0.5];
const BHI: [f64; 3] = [10.0, 10.0, 200.0];
const PER: [bool; 3] = [true, true, false];

/// A box periodic where `per` says, fixed elsewhere.
fn boxed(lo: [f64; 3], hi: [f64; 3], per: [bool; 3]) -> Domain {
    let b = per.map(|p| {
        if p {
            [Bound::Periodic; 2]
        } else {
            [Bound::Fixed; 2]
        }
    });
    Domain::new(lo, hi, b)
}

fn report_box() -> Domain {
    boxed(BLO, BHI, PER)
}

fn report_params() -> PourParams {
    let mut p = PourParams::with_defaults(10000, 1, 300719, "slab", slab());
    p.diam = PourDiameter::One(1.0);
    p.vol_fraction = 0.3;
    p.max_attempt = 100;
    p.dens = (1.0, 1.0);
    p
}

fn regions(id: &str) -> Option<RegionInfo> {
    let shape = match id {
        "slab" => RegionShape::Block {
            lo: [-9.0, -9.0, 150.0],
            hi: [9.0, 9.0, 199.0],
        },
        "cyl" => RegionShape::Cylinder {
            axis: 'z',
            c1: 0.0,
            c2: 0.0,
            radius: 5.0,
            lo: 150.0,
            hi: 199.0,
        },
        "xcyl" => RegionShape::Cylinder {
            axis: 'x',
            c1: 0.0,
            c2: 170.0,
            radius: 5.0,
            lo: -5.0,
            hi: 5.0,
        },
        "sph" => RegionShape::Other("sphere".into()),
        "out" => {
            return Some(RegionInfo {
                shape: RegionShape::Block {
                    lo: [-9.0; 3],
                    hi: [9.0; 3],
                },
                has_bbox: false,
                dynamic: false,
            });
        }
        _ => return None,
    };
    Some(RegionInfo {
        shape,
        has_bbox: true,
        dynamic: false,
    })
}

fn parse(s: &str) -> Result<PourParams, String> {
    let w: Vec<&str> = s.split_whitespace().collect();
    PourParams::parse(&w, 1, &regions, 3)
}

#[test]
fn constants_match_lammps_literals() {
    assert_eq!(MY_PI, "3.14159265358979323846".parse::<f64>().unwrap());
    assert_eq!(MY_4PI3, "4.18879020478639098461".parse::<f64>().unwrap());
    // the mass formula (4*pi)/3 * r^3 * rho of a unit bead
    assert_eq!(
        (4.0 * MY_PI / 3.0 * 0.5 * 0.5 * 0.5 * 1.0f64).to_bits(),
        0.52359877559829882f64.to_bits()
    );
}

#[test]
fn report_schedule() {
    let pour = Pour::new(report_params(), 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    assert_eq!(pour.nper(), 9096);
    assert_eq!(pour.nfreq(), 9899);
    assert_eq!(pour.next_insertion_step(), Some(1));
    assert_eq!(
        pour.info_line(),
        "Particle insertion: 9096 every 9899 steps, 10000 by step 9900"
    );
    assert_eq!(pour.max_radius(), 0.5);
    assert_eq!(pour.radius_for_type(1), 0.5);
    assert_eq!(pour.radius_for_type(2), 0.0);
}

#[test]
fn schedule_variants_seen_in_lammps() {
    // values printed by LAMMPS 22 Jul 2025 for the same settings
    let p = parse("100 1 5 region slab").unwrap();
    let pour = Pour::new(p.clone(), 0, 0.002, [0.0, 0.0, -1.0], &report_box()).unwrap();
    assert_eq!(
        pour.info_line(),
        "Particle insertion: 7580 every 4950 steps, 100 by step 1"
    );
    let p2 = parse("5000 1 5 region slab vol 0.01 10").unwrap();
    let pour = Pour::new(p2, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    assert_eq!(
        pour.info_line(),
        "Particle insertion: 303 every 9899 steps, 5000 by step 158385"
    );
    // thin slab: y extent raised to one max diameter
    let mut p3 = p.clone();
    p3.region = PourRegion::Block {
        lo: [-9.0, -0.25, 150.0],
        hi: [9.0, 0.25, 199.0],
    };
    p3.diam = PourDiameter::One(2.0);
    let pour = Pour::new(p3, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    assert_eq!(pour.nper(), 105);
}

#[test]
fn gravity_checks() {
    let p = report_params();
    let e = Pour::new(p.clone(), 0, 0.001, [0.0, 0.0, 1.0], &report_box()).unwrap_err();
    assert_eq!(e, "Gravity must point in -z to use with fix pour in 3d");
    let e = Pour::new(
        p.clone(),
        0,
        0.001,
        PourGravity::from_fix_vector(-1.0, [0.0, 0.0, 1.0]),
        &report_box(),
    );
    assert!(e.is_err());
    assert!(Pour::new(
        p.clone(),
        0,
        0.001,
        PourGravity::from_fix_vector(1.0, [0.001, 0.0, -1.0]),
        &report_box()
    )
    .is_ok());
    let e = Pour::new(
        p.clone(),
        0,
        0.001,
        PourGravity::from_fix_vector(1.0, [0.0015, 0.0, -1.0]),
        &report_box(),
    );
    assert_eq!(
        e.unwrap_err(),
        "Gravity must point in -z to use with fix pour in 3d"
    );
    let pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -9.81], &report_box()).unwrap();
    assert!(pour.recheck([0.0, 0.0, -9.81]).is_ok());
    assert_eq!(
        pour.recheck([0.0, 0.0, -9.8]).unwrap_err(),
        "Gravity changed since fix pour was created"
    );
}

#[test]
fn region_and_count_errors() {
    let mut p = report_params();
    p.region = PourRegion::Block {
        lo: [-11.0, -9.0, 150.0],
        hi: [9.0, 9.0, 199.0],
    };
    assert_eq!(
        Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap_err(),
        "Insertion region extends outside simulation box"
    );
    let mut p = report_params();
    p.vol_fraction = 1e-5;
    assert_eq!(
        Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap_err(),
        "Fix pour insertion count per timestep is 0"
    );
}

#[test]
fn parse_keywords_and_errors() {
    let p = parse("10000 1 300719 region slab diam one 1 vol 0.3 100 dens 1 1").unwrap();
    assert_eq!(p, report_params());
    let p = parse(
        "10 1 5 region cyl diam poly 2 0.7 0.4 1.5 0.6 vel -1 1 -2 2 -0.5 rate 0.1 id next ignore",
    )
    .unwrap();
    assert_eq!(p.diam, PourDiameter::Poly(vec![(0.7, 0.4), (1.5, 0.6)]));
    assert_eq!(
        p.region,
        PourRegion::ZCylinder {
            center: [0.0, 0.0],
            radius: 5.0,
            lo: 150.0,
            hi: 199.0
        }
    );
    assert_eq!(
        (p.vx, p.vy, p.vz, p.rate, p.id_mode, p.ignore),
        ((-1.0, 1.0), (-2.0, 2.0), -0.5, 0.1, PourIdMode::Next, true)
    );
    assert_eq!(p.max_radius(), 0.75);

    let cases = [
        ("5 1 0 region slab", "Illegal fix pour command"),
        ("5 1", "Illegal fix pour command"),
        ("5 2 5 region slab", "Invalid atom type in fix pour command"),
        ("5 1 5", "Must specify a region in fix pour"),
        ("5 1 5 region nope", "Fix pour region nope does not exist"),
        (
            "5 1 5 region sph",
            "Must use a block or cylinder region with fix pour",
        ),
        (
            "5 1 5 region xcyl",
            "Must use a z-axis cylinder region with fix pour",
        ),
        (
            "5 1 5 region out",
            "Fix pour region out does not support a bounding box",
        ),
        (
            "5 1 5 region slab overlap 0.1",
            "Illegal fix pour command argument: overlap",
        ),
        ("5 1 5 reg slab", "Illegal fix pour command argument: reg"),
        ("5 1 5 region slab diam 1 1", "Illegal fix pour command"),
        (
            "5 1 5 region slab diam range 2 1",
            "Illegal fix pour radii: 1 exceeds 0.5",
        ),
        (
            "5 1 5 region slab diam poly 2 1 0.5 2 0.4",
            "Fix pour polydisperse fractions do not sum to 1.0",
        ),
        (
            "5 1 5 region slab dens 2 1",
            "Illegal fix pour densities: 2 exceeds 1",
        ),
        (
            "5 1 5 region slab vel 1 0 0 0 0",
            "Illegal fix pour x velocities: 1 exceeds 0",
        ),
        (
            "5 1 5 region slab id foo",
            "Illegal fix pour command id argument: foo",
        ),
        (
            "5 1 5 region slab vol 0.3",
            "Illegal pour vol command: missing argument(s)",
        ),
        (
            "5 1 5 region slab rigid foo",
            "Cannot use fix pour rigid and not molecule",
        ),
    ];
    for (s, msg) in cases {
        assert_eq!(parse(s).unwrap_err(), msg, "for '{s}'");
    }
    // molecule mode: the params name the template (the fix resolves it), shake is refused
    let p = parse("5 0 5 region slab mol foo rigid r").unwrap();
    assert_eq!(
        (p.mol.as_deref(), p.rigid.as_deref(), p.molfrac.as_slice()),
        (Some("foo"), Some("r"), &[1.0][..])
    );
    assert!(parse("5 0 5 region slab mol foo shake s")
        .unwrap_err()
        .contains("not supported"));
}

#[test]
fn legacy_translation() {
    assert_eq!(
        modernize_legacy_pour(
            "fix ins all pour 10000 1 300719 vol 0.3 100 diam 1 1 dens 1 1 region slab",
            3
        )
        .unwrap(),
        "fix ins all pour 10000 1 300719 vol 0.3 100 diam range 1 1 dens 1 1 region slab"
    );
    assert_eq!(
        modernize_legacy_pour("10 1 5 diam 0.8 1.2", 3).unwrap(),
        "10 1 5 diam range 0.8 1.2"
    );
    // already modern: unchanged
    let m = "10 1 5 region r diam poly 2 0.7 0.4 1.5 0.6 dens 1 2";
    assert_eq!(modernize_legacy_pour(m, 3).unwrap(), m);
    assert_eq!(
        modernize_legacy_pour("10 1 5 region diam diam one 1", 3).unwrap(),
        "10 1 5 region diam diam one 1"
    );
    assert!(modernize_legacy_pour("10 1 5 diam 1", 3).is_err());
    assert!(modernize_legacy_pour("10 1 5 diam 2 1", 3).is_err());
    // the translated line parses in 2025 syntax
    let t = modernize_legacy_pour(
        "10000 1 300719 region slab diam 1 1 vol 0.3 100 dens 1 1",
        3,
    )
    .unwrap();
    let p = parse(&t).unwrap();
    assert_eq!(p.diam, PourDiameter::Range(1.0, 1.0));
}

#[test]
fn first_event_draw_order_by_hand() {
    // replay the documented draw order with a bare generator
    let mut p = report_params();
    p.n_insert = 3;
    let mut pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    let ins = pour.insert(1, &[], &[], &report_box());
    let mut r = RanPark::new(300719).unwrap();
    for _ in 0..30 {
        r.uniform();
    }
    for b in &ins.beads {
        let u = r.uniform();
        let h = 199.0 - u * u * (199.0 - 150.0);
        let x = -9.0 + r.uniform() * 18.0;
        let y = -9.0 + r.uniform() * 18.0;
        let vx = 0.0 + r.uniform() * 0.0;
        let vy = 0.0 + r.uniform() * 0.0;
        let vz = -(0.0 + 2.0 * -1.0 * (h - 199.0f64)).sqrt();
        let d = 1.0 + r.uniform() * 0.0;
        assert_eq!(b.x, [x, y, h]);
        assert_eq!(b.v, [vx, vy, vz]);
        assert_eq!(b.rmass, 4.0 * MY_PI / 3.0 * 0.125 * d);
    }
    assert_eq!(ins.accepted, 3);
    assert_eq!(pour.next_insertion_step(), None);
    // not an insertion step any more
    assert!(!pour.insert(2, &[], &[], &report_box()).performed);
}

#[test]
fn first_beads_match_lammps_dumps() {
    // first bead of two LAMMPS 22 Jul 2025 runs (dump at step 1)
    let mut pour = Pour::new(report_params(), 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    let ins = pour.insert(1, &[], &[], &report_box());
    assert_eq!(ins.accepted, 2073);
    assert_eq!(
        ins.beads[1].x,
        [-8.9113531428907784, 4.8877274346946393, 189.62124062487041]
    );
    assert_eq!(
        (ins.beads[1].radius, ins.beads[1].rmass),
        (0.5, 0.52359877559829882)
    );
    // `diam poly 3 0.6 0.3 1.0 0.5 1.4 0.2 dens 0.5 1.5 vol 0.25 80`, seed 777
    let p = parse(
        "4000 1 777 region slab diam poly 3 0.6 0.3 1.0 0.5 1.4 0.2 dens 0.5 1.5 vol 0.25 80",
    )
    .unwrap();
    let mut pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    assert_eq!(
        pour.info_line(),
        "Particle insertion: 6806 every 9899 steps, 4000 by step 1"
    );
    let ins = pour.insert(1, &[], &[], &report_box());
    assert_eq!(ins.accepted, 1634);
    let b = &ins.beads[0];
    assert_eq!(
        b.x,
        [7.6675693870836739, 6.8386887152859419, 194.00478826135929]
    );
    assert_eq!(
        (b.radius, b.rmass),
        (0.29999999999999999, 0.11990209103446726)
    );
    // dumped vz = v0 + (dt/2/m) * (m * -1)
    let dtfm = 0.0005 / b.rmass;
    assert_eq!(b.v[2] + dtfm * (0.0 + b.rmass * -1.0), -3.1612631162871745);
}

#[test]
fn schedule_and_setup_run() {
    let mut p = report_params();
    p.vol_fraction = 0.01;
    p.max_attempt = 10;
    p.n_insert = 5000;
    let mut pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    assert_eq!(pour.nper(), 303);
    pour.setup_run(0);
    let a = pour.insert(1, &[], &[], &report_box());
    assert!(a.performed && a.accepted == 303);
    assert_eq!(pour.next_insertion_step(), Some(1 + 9899));
    // a new run at step 3 inserts at step 4
    pour.setup_run(3);
    assert_eq!(pour.next_insertion_step(), Some(4));
}

#[test]
fn state_round_trip_resumes_identically() {
    let mut p = report_params();
    p.n_insert = 40;
    p.vol_fraction = 0.001;
    let mut a = Pour::new(p.clone(), 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    let first = a.insert(1, &[], &[], &report_box());
    let st = a.state();
    let txt = st.to_text();
    let mut b = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &report_box()).unwrap();
    b.restore_state(&PourState::from_text(&txt).unwrap())
        .unwrap();
    let step = a.next_insertion_step().unwrap();
    let xs: Vec<[f64; 3]> = first.beads.iter().map(|b| b.x).collect();
    let rs: Vec<f64> = first.beads.iter().map(|b| b.radius).collect();
    let ia = a.insert(step, &xs, &rs, &report_box());
    let ib = b.insert(step, &xs, &rs, &report_box());
    assert_eq!(ia, ib);
    assert_eq!(a.state(), b.state());
}

#[test]
fn outside_wraps_in_periodic_dims() {
    let d = boxed([-10.0; 3], [10.0; 3], [true, false, true]);
    // plain interval
    assert!(!outside(&d, 0, 0.0, -1.0, 1.0));
    assert!(outside(&d, 0, 5.0, -1.0, 1.0));
    // interval sticking out below: [-10.5, 0] wraps to include (9.5, 10]
    assert!(!outside(&d, 0, 9.7, -10.5, 0.0));
    assert!(outside(&d, 0, 9.3, -10.5, 0.0));
    // non-periodic: no wrap
    assert!(outside(&d, 1, 9.7, -10.5, 0.0));
    // above
    assert!(!outside(&d, 2, -9.7, 0.0, 10.5));
    // covering everything
    assert!(!outside(&d, 0, 3.0, -11.0, 11.0));
    let mut v = [19.0, 19.0, -11.0];
    minimum_image(d.periodic_flags(), [20.0; 3], &mut v);
    assert_eq!(v, [-1.0, 19.0, 9.0]);
}

#[test]
fn grid_agrees_with_plain_loop() {
    // random clouds, periodic and not, mixed radii
    let mut r = RanPark::new(2024).unwrap();
    for case in 0..6 {
        let per = [case % 2 == 0, case % 3 == 0, false];
        let dom = boxed([-5.0, -5.0, 0.0], [5.0, 5.0, 20.0], per);
        let mut p = report_params();
        p.region = PourRegion::Block {
            lo: [-5.0, -5.0, 5.0],
            hi: [5.0, 5.0, 15.0],
        };
        p.diam = PourDiameter::Range(0.4, 1.2);
        let pour = Pour::new(p, 0, 0.001, [0.0, 0.0, -1.0], &dom).unwrap();
        let mut near = NearList::new(pour.max_radius(), &dom);
        for _ in 0..300 {
            let x = [
                -5.3 + 10.6 * r.uniform(),
                -5.3 + 10.6 * r.uniform(),
                4.0 + 12.0 * r.uniform(),
            ];
            let rad = if r.uniform() < 0.05 {
                2.0
            } else {
                0.2 + 0.4 * r.uniform()
            };
            near.push(x, rad);
        }
        near.build(5.0, 15.0, &pour);
        for _ in 0..3000 {
            let c = [
                -5.0 + 10.0 * r.uniform(),
                -5.0 + 10.0 * r.uniform(),
                5.0 + 10.0 * r.uniform(),
            ];
            let rad = 0.2 + 0.4 * r.uniform();
            assert_eq!(near.overlaps(c, rad), near.overlaps_brute(c, rad));
            if r.uniform() < 0.05 && !near.overlaps(c, rad) {
                near.add(c, rad);
            }
        }
    }
}

#[test]
fn numbers_parse_like_lammps() {
    assert!(
        is_double("1")
            && is_double("-1.5e3")
            && is_double(".5")
            && is_double("5.")
            && is_double("+2E-2")
    );
    assert!(
        !is_double("")
            && !is_double(".")
            && !is_double("1e")
            && !is_double("abc")
            && !is_double("1.0x")
    );
    assert_eq!(int_arg("12").unwrap(), 12);
    assert!(int_arg("1.0").is_err());
}
