//! `sable units`: the report's conversion between its dimensionless units and SI (§4.2.2).
//!
//! The decks set the bead diameter D, its density ρ and gravity g to 1, so the unit of length is
//! D, of time the fall time √(D/g) (T_chute), of mass ρD³ (a bead's mass is then π/6 = 0.52,
//! §4.2.3). Every quantity G converts as G = G* × Ψ (eq. 4.2), Ψ made of those three units.
//!
//! The report's worked example (100 µm glass beads, ρ = 2400 kg/m³) rounds in two places, which
//! the table says: its kn = 1.24 kg/s² comes from m/kn with the bead mass rounded up to
//! 1.27e-9 kg (it is 1.257e-9), and its viscosity factor ρV/(D√(D/g)) = 3.9e-3 kg/(m s) (eq.
//! 5.18) takes the bead's mass ρV as the mass unit, π/6 of the deck's ρD³.

use sable_core::error::{Diag, Result};

/// The command line of `sable units`.
pub fn command() -> clap::Command {
    use crate::cli::opt;
    clap::Command::new("units")
        .bin_name("sable units")
        .disable_version_flag(true)
        .about(
            "The report's conversion between its dimensionless units and SI (§4.2.2, eq. 4.2: \
             G = G*·Ψ): unit of length D, of time √(D/g), of mass ρD³ (the decks set D = ρ = g \
             = 1).",
        )
        .arg(opt(
            "diameter",
            "D",
            "bead diameter in metres, or with a unit: 100um, 0.1mm [default: 100um, the report's \
             example]",
        ))
        .arg(opt(
            "density",
            "RHO",
            "bead density in kg/m³ [default: 2400, glass]",
        ))
        .arg(opt("g", "G", "gravity in m/s² [default: 9.81]"))
        .arg(opt(
            "period",
            "T",
            "a dimensionless period to convert [default: 10]",
        ))
        .arg(opt(
            "amplitude",
            "A",
            "a dimensionless amplitude [default: 1]",
        ))
        .arg(opt(
            "timestep",
            "DT",
            "a dimensionless timestep [default: 0.001]",
        ))
        .arg(opt("kn", "KN", "a dimensionless kn [default: 5200]"))
        .arg(opt("gamman", "GN", "a dimensionless γn [default: 5.2]"))
        .arg(opt(
            "viscosity",
            "MU",
            "a dimensionless viscosity [default: 1]",
        ))
        .arg(opt(
            "velocity",
            "V",
            "a dimensionless velocity [default: 1]",
        ))
}

/// A length with an optional unit suffix, in metres.
pub fn parse_length(s: &str) -> Option<f64> {
    let s = s.trim();
    for (suffix, f) in [
        ("um", 1e-6),
        ("µm", 1e-6),
        ("mm", 1e-3),
        ("cm", 1e-2),
        ("nm", 1e-9),
        ("m", 1.0),
    ] {
        if let Some(v) = s.strip_suffix(suffix) {
            return v.trim().parse::<f64>().ok().map(|x| x * f);
        }
    }
    s.parse().ok()
}

/// The units of the dimensionless system for beads of diameter `d` (m), density `rho`, gravity
/// `g`.
#[derive(Clone, Copy, Debug)]
pub struct Units {
    pub length: f64,
    pub time: f64,
    pub mass: f64,
}

impl Units {
    pub fn new(d: f64, rho: f64, g: f64) -> Units {
        Units {
            length: d,
            time: (d / g).sqrt(),
            mass: rho * d * d * d,
        }
    }
    pub fn velocity(&self) -> f64 {
        self.length / self.time
    }
    pub fn frequency(&self) -> f64 {
        1.0 / self.time
    }
    /// kn: force per length = mass / time²
    pub fn stiffness(&self) -> f64 {
        self.mass / (self.time * self.time)
    }
    /// γn: mass / time
    pub fn damping(&self) -> f64 {
        self.mass / self.time
    }
    /// dynamic viscosity: mass / (length time)
    pub fn viscosity(&self) -> f64 {
        self.mass / (self.length * self.time)
    }
    /// a bead's mass ρπD³/6
    pub fn bead_mass(&self) -> f64 {
        self.mass * std::f64::consts::PI / 6.0
    }
    /// the report's viscosity factor of eq. 5.18, ρV/(D√(D/g)): the bead's mass as mass unit
    pub fn report_viscosity_factor(&self) -> f64 {
        self.bead_mass() / (self.length * self.time)
    }
}

/// The values of the report's example, converted.
pub struct Converted {
    pub period: f64,
    pub frequency: f64,
    pub amplitude: f64,
    pub timestep: f64,
    pub kn: f64,
    pub gamman: f64,
    pub viscosity: f64,
    pub viscosity_report: f64,
    pub velocity: f64,
}

/// Dimensionless values to convert; the default is the report's (Table 4.2, §4.2.3).
#[derive(Clone, Copy, Debug)]
pub struct Values {
    pub period: f64,
    pub amplitude: f64,
    pub timestep: f64,
    pub kn: f64,
    pub gamman: f64,
    pub viscosity: f64,
    pub velocity: f64,
}

impl Default for Values {
    fn default() -> Values {
        Values {
            period: 10.0,
            amplitude: 1.0,
            timestep: 0.001,
            kn: 5200.0,
            gamman: 5.2,
            viscosity: 1.0,
            velocity: 1.0,
        }
    }
}

pub fn convert(u: &Units, v: &Values) -> Converted {
    Converted {
        period: v.period * u.time,
        frequency: 1.0 / (v.period * u.time),
        amplitude: v.amplitude * u.length,
        timestep: v.timestep * u.time,
        kn: v.kn * u.stiffness(),
        gamman: v.gamman * u.damping(),
        viscosity: v.viscosity * u.viscosity(),
        viscosity_report: v.viscosity * u.report_viscosity_factor(),
        velocity: v.velocity * u.velocity(),
    }
}

fn g3(x: f64) -> String {
    format!("{x:.3e}")
}

pub fn main(args: &[String]) -> i32 {
    let a = match crate::cli::parse(&command(), args) {
        Ok(Some(a)) => a,
        Ok(None) => return 0,
        Err(code) => return code,
    };
    match table(&a) {
        Ok(s) => {
            print!("{s}");
            0
        }
        Err(e) => {
            eprintln!("sable units: {e}");
            2
        }
    }
}

/// The table printed by `sable units` for these arguments.
pub fn run(args: &[String]) -> Result<String> {
    match crate::cli::parse(&command(), args) {
        Ok(Some(a)) => table(&a),
        _ => Err(Diag::new("bad command line (sable units --help)")),
    }
}

fn table(a: &crate::frames::Args) -> Result<String> {
    let mut d = 100e-6;
    let mut rho = 2400.0;
    let mut g = 9.81;
    let mut vals = [10.0, 1.0, 0.001, 5200.0, 5.2, 1.0, 1.0];
    let names = [
        "--period",
        "--amplitude",
        "--timestep",
        "--kn",
        "--gamman",
        "--viscosity",
        "--velocity",
    ];
    for (key, v) in &a.opts {
        let key = key.as_str();
        let bad = || Diag::new(format!("{key}: expected a positive number, not '{v}'"));
        let x = if key == "--diameter" {
            parse_length(v).ok_or_else(bad)?
        } else {
            v.trim().parse::<f64>().map_err(|_| bad())?
        };
        if !(x.is_finite() && x >= 0.0)
            || (x == 0.0 && matches!(key, "--diameter" | "--g" | "--density" | "--period"))
        {
            return Err(bad());
        }
        match key {
            "--diameter" => d = x,
            "--density" => rho = x,
            "--g" => g = x,
            k => match names.iter().position(|n| *n == k) {
                Some(i) => vals[i] = x,
                None => return Err(Diag::new(format!("unknown option {k}"))),
            },
        }
    }
    let u = Units::new(d, rho, g);
    let c = convert(
        &u,
        &Values {
            period: vals[0],
            amplitude: vals[1],
            timestep: vals[2],
            kn: vals[3],
            gamman: vals[4],
            viscosity: vals[5],
            velocity: vals[6],
        },
    );
    let mut s = String::new();
    s.push_str(&format!(
        "sable units: beads of diameter D = {} m, density ρ = {} kg/m³, g = {} m/s² (report §4.2.2)\n\n",
        g3(d),
        rho,
        g
    ));
    s.push_str("unit (eq. 4.2: G = G*·Ψ)        Ψ in SI\n");
    let rows = [
        ("length        D", u.length, "m"),
        ("time          √(D/g)", u.time, "s"),
        ("mass          ρD³", u.mass, "kg"),
        ("velocity      √(gD)", u.velocity(), "m/s"),
        ("frequency     1/√(D/g)", u.frequency(), "Hz"),
        ("kn            ρD³·g/D", u.stiffness(), "kg/s²"),
        ("γn            ρD³/√(D/g)", u.damping(), "kg/s"),
        ("viscosity     ρD²/√(D/g)", u.viscosity(), "kg/(m s)"),
    ];
    for (n, v, unit) in rows {
        s.push_str(&format!("  {n:<28} {:>10} {unit}\n", g3(v)));
    }
    s.push_str(&format!(
        "  a bead's mass ρπD³/6 = {} kg (dimensionless π/6 = 0.5236)\n\n",
        g3(u.bead_mass())
    ));
    s.push_str(
        "the values (dimensionless -> SI), and the report's (§4.2.2, Table 4.2, eq. 5.18)\n",
    );
    let pr = |name: &str, star: f64, si: f64, unit: &str, report: &str| {
        format!(
            "  {name:<12} {:>10} -> {:>10} {unit:<9} {report}\n",
            star,
            g3(si)
        )
    };
    s.push_str(&pr("T", vals[0], c.period, "s", "report: T = 3,19e-2 s"));
    s.push_str(&format!(
        "  {:<12} {:>10} -> {:>10} {:<9} report: f = 31,3 Hz\n",
        "f = 1/T",
        1.0 / vals[0],
        format!("{:.1}", c.frequency),
        "Hz"
    ));
    s.push_str(&pr(
        "A",
        vals[1],
        c.amplitude,
        "m",
        "report: A = 50-300 µm for A* = 0,5-3",
    ));
    s.push_str(&pr(
        "dt",
        vals[2],
        c.timestep,
        "s",
        "report: dt = 3,19e-6 s",
    ));
    s.push_str(&pr(
        "kn",
        vals[3],
        c.kn,
        "kg/s²",
        "report: 1,24 kg/s² (from m/kn with m rounded to 1,27e-9 kg; exactly 1.257e-9)",
    ));
    s.push_str(&pr("γn", vals[4], c.gamman, "kg/s", "report: 4e-6 kg/s"));
    s.push_str(&pr("velocity", vals[6], c.velocity, "m/s", ""));
    s.push_str(&pr(
        "viscosity",
        vals[5],
        c.viscosity,
        "kg/(m s)",
        "in the decks' units (mass ρD³)",
    ));
    s.push_str(&pr(
        "viscosity",
        vals[5],
        c.viscosity_report,
        "kg/(m s)",
        "report's eq. 5.18 factor ρV/(D√(D/g)) = 3,9e-3: mass unit the bead's ρV, π/6 of ρD³",
    ));
    Ok(s)
}
