use super::eval::MAXBIGINT_DOUBLE;
use super::*;
use crate::printf::c_format;
use std::collections::HashMap;

/// A small engine stand-in.
#[derive(Default)]
struct Ctx {
    thermo: HashMap<&'static str, f64>,
    vars: HashMap<String, f64>,
    vecs: HashMap<String, Vec<f64>>,
    step: Option<StepInfo>,
    uniform: Vec<f64>,
    gauss: Vec<f64>,
    seeds: Vec<i32>,
    calls: Vec<String>,
}

impl ExprContext for Ctx {
    fn thermo(&mut self, k: &str) -> Option<Result<f64, String>> {
        self.thermo.get(k).map(|&v| Ok(v))
    }
    fn variable(&mut self, name: &str) -> Result<f64, String> {
        self.calls.push(format!("v_{name}"));
        self.vars.get(name).copied().ok_or(format!(
            "Invalid variable reference v_{name} in variable formula"
        ))
    }
    fn variable_vector_element(&mut self, name: &str, i: u64) -> Result<f64, String> {
        let v = self.vecs.get(name).ok_or("no such vector")?;
        v.get(i as usize - 1)
            .copied()
            .ok_or_else(|| "Invalid index into vector-style variable".into())
    }
    fn compute(&mut self, id: &str, index: Option<u64>) -> Result<f64, String> {
        Ok(match index {
            None => 100.0 + id.len() as f64,
            Some(i) => 200.0 + i as f64,
        })
    }
    fn compute_array(&mut self, _id: &str, r: u64, c: u64) -> Result<f64, String> {
        Ok((10 * r + c) as f64)
    }
    fn compute_peratom(&mut self, _id: &str, a: u64, c: Option<u64>) -> Result<f64, String> {
        Ok(1000.0 * a as f64 + c.unwrap_or(0) as f64)
    }
    fn fix(&mut self, _id: &str, index: Option<u64>) -> Result<f64, String> {
        Ok(-(index.unwrap_or(0) as f64))
    }
    fn fix_array(&mut self, _id: &str, r: u64, c: u64) -> Result<f64, String> {
        Ok(-((10 * r + c) as f64))
    }
    fn fix_peratom(&mut self, _id: &str, a: u64, c: Option<u64>) -> Result<f64, String> {
        Ok(-(1000.0 * a as f64 + c.unwrap_or(0) as f64))
    }
    fn global_vector(&mut self, s: &VectorSource) -> Result<Vec<f64>, String> {
        let key = match s {
            VectorSource::Compute { id, column } => format!(
                "c_{id}{}",
                column.map(|c| format!("[{c}]")).unwrap_or_default()
            ),
            VectorSource::Fix { id, column } => format!(
                "f_{id}{}",
                column.map(|c| format!("[{c}]")).unwrap_or_default()
            ),
            VectorSource::Variable { name } => format!("v_{name}"),
        };
        self.vecs
            .get(&key)
            .cloned()
            .ok_or(format!("no vector {key}"))
    }
    fn group_function(&mut self, func: &str, args: &[&str]) -> Option<Result<f64, String>> {
        self.calls.push(format!("{func}({})", args.join(",")));
        if args[0] != "all" {
            return Some(Err(format!(
                "Group {} in variable formula does not exist",
                args[0]
            )));
        }
        Some(Ok(2.0))
    }
    fn region_function(
        &mut self,
        func: &str,
        args: &[&str],
        region: &str,
    ) -> Option<Result<f64, String>> {
        self.calls
            .push(format!("{func}({};{region})", args.join(",")));
        Some(Ok(1.0))
    }
    fn atom_value(&mut self, name: &str, atom: u64) -> Result<f64, String> {
        Ok(match name {
            "x" => 1.5 * atom as f64,
            "mass" => 2.0,
            _ => 0.0,
        })
    }
    fn custom_atom_value(
        &mut self,
        name: &str,
        atom: u64,
        col: Option<u64>,
    ) -> Result<f64, String> {
        Ok(name.len() as f64 * 100.0 + atom as f64 + 0.5 * col.unwrap_or(0) as f64)
    }
    fn random_uniform(&mut self, seed: i32) -> Result<f64, String> {
        if self.seeds.is_empty() && seed <= 0 {
            return Err("Invalid math function in variable formula".into());
        }
        self.seeds.push(seed);
        Ok(self.uniform.remove(0))
    }
    fn random_normal(&mut self, seed: i32) -> Result<f64, String> {
        self.seeds.push(seed);
        Ok(self.gauss.remove(0))
    }
    fn step_info(&mut self) -> Option<StepInfo> {
        self.step
    }
    fn special_function(&mut self, func: &str, args: &[&str]) -> Option<Result<f64, String>> {
        self.calls.push(format!("{func}[{}]", args.join("|")));
        match func {
            "is_defined" | "is_active" | "is_available" | "is_timeout" => Some(Ok(1.0)),
            "next" => Some(Ok(42.0)),
            "label2type" => Some(Ok(3.0)),
            _ => None,
        }
    }
}

fn ev(s: &str) -> f64 {
    let e = parse(s).unwrap_or_else(|e| panic!("parse {s:?}: {e:?}"));
    e.eval(&mut NoContext)
        .unwrap_or_else(|e| panic!("eval {s:?}: {e:?}"))
}

fn ev_ctx(s: &str, ctx: &mut Ctx) -> f64 {
    let e = parse(s).unwrap_or_else(|e| panic!("parse {s:?}: {e:?}"));
    e.eval(ctx).unwrap_or_else(|e| panic!("eval {s:?}: {e:?}"))
}

fn perr(s: &str) -> ExprError {
    match parse(s) {
        Ok(e) => panic!("{s:?} parsed as {:?}", e.root()),
        Err(e) => e,
    }
}

fn eerr_ctx(s: &str, ctx: &mut Ctx) -> ExprError {
    let e = parse(s).unwrap_or_else(|e| panic!("parse {s:?}: {e:?}"));
    match e.eval(ctx) {
        Ok(v) => panic!("{s:?} evaluated to {v}"),
        Err(e) => e,
    }
}

fn eerr(s: &str) -> ExprError {
    eerr_ctx(s, &mut Ctx::default())
}

fn g17(v: f64) -> String {
    c_format("%.17g", v).unwrap()
}

// ---------------------------------------------------------------- precedence, associativity

#[test]
fn precedence_levels() {
    assert_eq!(ev("1+2*3"), 7.0);
    assert_eq!(ev("(1+2)*3"), 9.0);
    assert_eq!(ev("2*3^2"), 18.0);
    assert_eq!(ev("1+2<4"), 1.0); // + before <
    assert_eq!(ev("3<2==0"), 1.0); // < before ==
    assert_eq!(ev("1==1&&0"), 0.0); // == before &&
    assert_eq!(ev("1||0&&0"), 1.0); // && before ||
    assert_eq!(ev("0&&1||1"), 1.0);
    assert_eq!(ev("2*3%4"), 2.0); // * and % same level, left to right
    assert_eq!(ev("10 % 3 * 2"), 2.0);
}

#[test]
fn unary_binds_tighter_than_power() {
    // variable.rst "Math Operators": -2^2 is 4
    assert_eq!(ev("-2^2"), 4.0);
    assert_eq!(ev("-(2^2)"), -4.0);
    assert_eq!(ev("2^-2"), 0.25);
    assert_eq!(ev("-2^-2"), 0.25);
    assert_eq!(ev("2*-3^2"), 18.0);
    assert_eq!(ev("1 - -2^2"), -3.0);
    assert_eq!(ev("--2"), 2.0);
    assert_eq!(ev("!0+1"), 2.0);
    assert_eq!(ev("!2+1"), 1.0);
    assert_eq!(ev("!!3"), 1.0);
    assert_eq!(ev("-!0"), -1.0);
    assert_eq!(ev("!-1"), 0.0);
}

#[test]
fn every_level_is_left_associative() {
    assert_eq!(ev("2^3^2"), 64.0);
    assert_eq!(ev("2 ^ 2 ^ 3"), 64.0);
    assert_eq!(ev("2^-1^-1"), 2.0);
    assert_eq!(ev("10-3-2"), 5.0);
    assert_eq!(ev("64/4/2"), 8.0);
    assert_eq!(ev("7%4%2"), 1.0);
    assert_eq!(ev("3>2>1"), 0.0);
    assert_eq!(ev("1==1==1"), 1.0);
    assert_eq!(ev("1||1|^1"), 0.0); // (1||1)|^1
    assert_eq!(ev("1|^1||1"), 1.0);
}

#[test]
fn comparisons_and_logic_return_one_or_zero() {
    for (f, v) in [
        ("2<3", 1.0),
        ("3<3", 0.0),
        ("3<=3", 1.0),
        ("4>3", 1.0),
        ("3>3", 0.0),
        ("3>=3", 1.0),
        ("2==2", 1.0),
        ("2!=2", 0.0),
        ("1 == 1.0", 1.0),
        ("0.1+0.2 == 0.3", 0.0),
        ("5&&-2", 1.0),
        ("5&&0", 0.0),
        ("0||0", 0.0),
        ("0||3", 1.0),
        ("2 |^ 3", 0.0),
        ("0|^3", 1.0),
        ("0|^0", 0.0),
        ("!0", 1.0),
        ("!7", 0.0),
    ] {
        assert_eq!(ev(f), v, "{f}");
    }
    // NaN compares false, is "true" for && and !
    assert_eq!(ev("(-1)^0.5 == (-1)^0.5"), 0.0);
    assert_eq!(ev("(-1)^0.5 != 1"), 1.0);
    assert_eq!(ev("!((-1)^0.5)"), 0.0);
}

#[test]
fn whitespace_is_skipped_between_tokens() {
    assert_eq!(ev(" \t1 +\n2 *\r3 "), 7.0);
    assert_eq!(ev("sqrt( 4 )"), 2.0);
}

// ---------------------------------------------------------------- numbers and constants

#[test]
fn number_forms() {
    for (f, v) in [
        ("1e-3", 1e-3),
        (".5", 0.5),
        ("2.", 2.0),
        ("1E+5", 1e5),
        ("1.e2", 100.0),
        ("007", 7.0),
        (".5e1", 5.0),
        ("2.5e+2", 250.0),
        ("3.0E-20", 3.0e-20),
        ("0", 0.0),
        // LAMMPS scans [0-9.]+ and an exponent, then std::stod takes the longest valid prefix
        ("1.2.3", 1.2),
        ("1e", 1.0),
        ("1e+", 1.0),
    ] {
        assert_eq!(ev(f), v, "{f}");
    }
    assert_eq!(ev("123456789012345678901234"), 1.2345678901234568e23);
    assert_eq!(ev("2.2250738585072014e-308"), f64::MIN_POSITIVE);
}

#[test]
fn constants() {
    assert_eq!(ev("PI"), std::f64::consts::PI);
    assert_eq!(ev("yes+on+true"), 3.0);
    assert_eq!(ev("no+off+false"), 0.0);
    assert_eq!(ev("version"), 20250722.0);
    assert_eq!(ev("version >= 20250722"), 1.0);
}

#[test]
fn negative_zero_result_is_reported_as_zero() {
    assert_eq!(ev("0*-1").to_bits(), 0.0f64.to_bits());
    assert_eq!(ev("-0").to_bits(), 0.0f64.to_bits());
    // ... but inner values keep their sign, as in LAMMPS: atan2(-0,-1) = -PI
    assert_eq!(ev("atan2(0*-1,-1)"), -std::f64::consts::PI);
}

// ---------------------------------------------------------------- math functions

#[test]
fn math_functions() {
    let pi = std::f64::consts::PI;
    for (f, v) in [
        ("sqrt(16)", 4.0),
        ("exp(0)", 1.0),
        ("exp(1)", 1f64.exp()),
        ("ln(1)", 0.0),
        ("ln(2)", 2f64.ln()),
        ("log(1000)", 3.0),
        ("abs(-3)", 3.0),
        ("abs(3)", 3.0),
        ("sign(-2.5)", -1.0),
        ("sign(0)", 1.0),
        ("sign(0*-1)", 1.0),
        ("sign(3)", 1.0),
        ("sin(PI/2)", 1.0),
        ("cos(0)", 1.0),
        ("tan(0)", 0.0),
        ("asin(1)", pi / 2.0),
        ("acos(1)", 0.0),
        ("atan(1)", pi / 4.0),
        ("atan2(1,1)", pi / 4.0),
        ("atan2(-1,-1)", -3.0 * pi / 4.0),
        ("ceil(2.1)", 3.0),
        ("ceil(-2.5)", -2.0),
        ("floor(-2.5)", -3.0),
        ("floor(2.9)", 2.0),
        ("round(2.5)", 3.0),
        ("round(-2.5)", -2.0),
        ("round(-2.6)", -3.0),
        ("round(2.4999)", 2.0),
        ("ternary(1,2,3)", 2.0),
        ("ternary(0,2,3)", 3.0),
        ("ternary(2>1, 10, 20)", 10.0),
        ("ternary(-0.5,2,3)", 2.0),
        ("ternary(2,3,4)*2", 6.0),
    ] {
        assert_eq!(ev(f), v, "{f}");
    }
    assert!(ev("ln((-1)^0.5)").is_nan()); // NaN passes the <= 0 check, as in LAMMPS
    assert_eq!(ev("sign((-1)^0.5)"), -1.0); // NaN >= 0 is false
}

#[test]
fn ternary_evaluates_only_the_chosen_branch() {
    // LAMMPS: ternary(1,2,sqrt(-1)) = 2 and ternary(0,1/0,3) = 3
    assert_eq!(ev("ternary(1,2,sqrt(-1))"), 2.0);
    assert_eq!(ev("ternary(0,1/0,3)"), 3.0);
    let mut c = Ctx {
        uniform: vec![0.25, 0.5],
        ..Default::default()
    };
    assert_eq!(
        ev_ctx("ternary(1,2,random(0,1,5))+random(0,1,5)", &mut c),
        2.25
    );
    assert_eq!(c.uniform, vec![0.5]);
}

#[test]
fn power_rules() {
    assert_eq!(ev("0^0"), 1.0);
    assert_eq!(ev("((-1)^0.5)^0"), 1.0); // exponent 0 gives 1 before anything else
    assert_eq!(ev("0^2"), 0.0);
    assert!(ev("(-8)^(1/3)").is_nan());
    assert_eq!(ev("2^0.5^2"), 2.0000000000000004);
}

#[test]
fn modulo_is_fmod() {
    assert_eq!(ev("-7%3"), -1.0);
    assert_eq!(ev("7.5%-2"), 1.5);
    assert_eq!(ev("-7.5%2"), -1.5);
}

#[test]
fn random_and_normal_use_the_context_generator() {
    let mut c = Ctx {
        uniform: vec![0.25],
        gauss: vec![-1.5],
        ..Default::default()
    };
    assert_eq!(ev_ctx("random(2,4,123)", &mut c), 2.5);
    assert_eq!(ev_ctx("normal(1,2,7.9)", &mut c), -2.0);
    assert_eq!(c.seeds, vec![123, 7]); // seeds are truncated to int
                                       // the first seed must be positive (checked by the context, as LAMMPS does at creation)
    let e = eerr_ctx(
        "random(0,1,0)",
        &mut Ctx {
            uniform: vec![0.5],
            ..Default::default()
        },
    );
    assert!(e.message.contains("Invalid math function"), "{e:?}");
    let e = eerr_ctx(
        "normal(0,-1,5)",
        &mut Ctx {
            gauss: vec![0.5],
            ..Default::default()
        },
    );
    assert!(e.message.contains("sigma"), "{e:?}");
    assert_eq!(e.word, "normal(0,-1,5)");
}

fn at(step: i64, begin: i64, end: i64) -> Ctx {
    Ctx {
        step: Some(StepInfo {
            step,
            begin,
            end,
            running: true,
            dt: 0.005,
            dt_reset: false,
        }),
        ..Default::default()
    }
}

#[test]
fn time_dependent_functions() {
    let mut c = at(50, 0, 100);
    assert_eq!(ev_ctx("ramp(1,3)", &mut c), 2.0);
    let mut c = at(0, 0, 100);
    c.step.as_mut().unwrap().running = false;
    assert_eq!(ev_ctx("ramp(1,3)", &mut c), 1.0); // between runs: x
    let mut c = at(7, 5, 5); // begin == end: delta is not divided (LAMMPS quirk)
    assert_eq!(ev_ctx("ramp(1,3)", &mut c), 5.0);
    // doc examples: stagger(1000,100) -> 100,1000,1100,2000,2100
    let seq = |f: &str, steps: &[i64]| -> Vec<f64> {
        steps.iter().map(|&s| ev_ctx(f, &mut at(s, 0, 0))).collect()
    };
    assert_eq!(
        seq("stagger(1000,100)", &[0, 100, 1000, 1100, 2050]),
        vec![100.0, 1000.0, 1100.0, 2000.0, 2100.0]
    );
    assert_eq!(
        seq("logfreq(100,4,10)", &[0, 100, 200, 399, 400, 1000, 4000]),
        vec![100.0, 200.0, 300.0, 400.0, 1000.0, 2000.0, 10000.0]
    );
    assert_eq!(
        seq("logfreq2(100,18,10)", &[0, 100, 150, 950, 1000]),
        vec![100.0, 150.0, 200.0, 1000.0, 1500.0]
    );
    assert_eq!(
        seq("stride(1000,2000,100)", &[0, 1000, 1950]),
        vec![1000.0, 1100.0, 2000.0]
    );
    assert_eq!(
        seq("stride(1000,2000,100)", &[2000]),
        vec![MAXBIGINT_DOUBLE]
    );
    assert_eq!(
        seq(
            "stride2(1000,2000,100,1350,1360,1)",
            &[0, 1200, 1300, 1350, 1359, 1360, 1400]
        ),
        vec![1000.0, 1300.0, 1350.0, 1351.0, 1360.0, 1400.0, 1500.0]
    );
    let mut c = at(40, 0, 0);
    assert_eq!(ev_ctx("vdisplace(1,2)", &mut c), 1.0 + 2.0 * 40.0 * 0.005);
    let mut c = at(40, 20, 0);
    let omega = 2.0 * std::f64::consts::PI / 0.3;
    assert_eq!(
        ev_ctx("swiggle(1,2,0.3)", &mut c),
        1.0 + 2.0 * (omega * 20.0 * 0.005).sin()
    );
    assert_eq!(
        ev_ctx("cwiggle(1,2,0.3)", &mut c),
        1.0 + 2.0 * (1.0 - (omega * 20.0 * 0.005).cos())
    );
}

// ---------------------------------------------------------------- engine-provided items

#[test]
fn thermo_keywords_and_references() {
    let mut c = Ctx::default();
    c.thermo.insert("vol", 1000.0);
    c.thermo.insert("step", 20.0);
    c.vars.insert("a".into(), 2.5);
    c.vars.insert("n".into(), 2.7);
    c.vecs.insert("vec".into(), vec![10.0, 20.0, 30.0]);
    assert_eq!(ev_ctx("vol/10*step", &mut c), 2000.0);
    assert_eq!(ev_ctx("v_a*2", &mut c), 5.0);
    assert_eq!(ev_ctx("v_vec[2]+v_vec[v_n]", &mut c), 40.0); // v_n = 2.7 truncates to 2
    assert_eq!(ev_ctx("c_thermo_temp", &mut c), 100.0 + 11.0);
    assert_eq!(ev_ctx("c_p[3]", &mut c), 203.0);
    assert_eq!(ev_ctx("c_p[3][2]", &mut c), 32.0);
    assert_eq!(ev_ctx("C_pe[7]", &mut c), 7000.0);
    assert_eq!(ev_ctx("C_pe[7][2]", &mut c), 7002.0);
    assert_eq!(
        ev_ctx("f_1+f_1[2]+f_1[1][2]+F_1[3]+F_1[3][1]", &mut c),
        -(0.0 + 2.0 + 12.0 + 3000.0 + 3001.0)
    );
    assert_eq!(ev_ctx("x[4]+mass[1]", &mut c), 8.0);
    assert_eq!(ev_ctx("x[v_n]", &mut c), 3.0);
    assert_eq!(ev_ctx("d_foo[2]", &mut c), 502.0);
    assert_eq!(ev_ctx("i2_bar[2][4]", &mut c), 604.0);
}

#[test]
fn group_and_region_functions() {
    let mut c = Ctx::default();
    assert_eq!(
        ev_ctx(
            "count(all)+xcm(all,x)+bound( all , zmax )+inertia(all,xy)",
            &mut c
        ),
        8.0
    );
    assert_eq!(ev_ctx("count(all,box)+vcm(all,z,box)", &mut c), 2.0);
    assert_eq!(
        c.calls,
        [
            "count(all)",
            "xcm(all,x)",
            "bound(all,zmax)",
            "inertia(all,xy)",
            "count(all;box)",
            "vcm(all,z;box)"
        ]
    );
    let e = eerr_ctx("mass(nogroup)", &mut c);
    assert_eq!(
        e.message,
        "Group nogroup in variable formula does not exist"
    );
    assert_eq!(e.word, "mass(nogroup)");
    // "ke" is the thermo keyword, "ke(all)" the group function
    c.thermo.insert("ke", 0.5);
    assert_eq!(ev_ctx("ke+ke(all)", &mut c), 2.5);
}

#[test]
fn reductions_follow_lammps() {
    let mut c = Ctx::default();
    c.vecs.insert("c_v".into(), vec![1.0, 2.0, 4.0]);
    c.vecs.insert("f_a[2]".into(), vec![3.0, 1.0]);
    c.vecs.insert("v_w".into(), vec![]);
    c.vecs.insert("c_big".into(), vec![3e20, 5e20]);
    c.vecs.insert("c_one".into(), vec![7.0]);
    assert_eq!(ev_ctx("sum(c_v)", &mut c), 7.0);
    assert_eq!(ev_ctx("min(c_v)+max(f_a[2])", &mut c), 4.0);
    assert_eq!(ev_ctx("ave(c_v)", &mut c), 7.0 / 3.0);
    assert_eq!(ev_ctx("trap(c_v)", &mut c), 7.0 - 2.5);
    assert_eq!(ev_ctx("slope(c_v)", &mut c), 1.5);
    assert_eq!(ev_ctx("slope(c_one)", &mut c), 1e20);
    assert_eq!(ev_ctx("min(c_big)", &mut c), 1e20); // min starts from BIG = 1e20
    assert_eq!(ev_ctx("sum(v_w)", &mut c), 0.0);
    assert!(eerr_ctx("ave(v_w)", &mut c)
        .message
        .contains("empty vector"));
    assert!(eerr_ctx("sort(c_v)", &mut c)
        .message
        .contains("returns a vector"));
}

#[test]
fn special_and_feature_functions() {
    let mut c = Ctx::default();
    assert_eq!(
        ev_ctx(
            "is_defined(variable,a)+is_active(package , omp)+is_available(command,run)",
            &mut c
        ),
        3.0
    );
    assert_eq!(ev_ctx("next(f)+is_timeout()", &mut c), 43.0);
    assert_eq!(ev_ctx("label2type(atom,C1,x)", &mut c), 3.0);
    assert_eq!(
        c.calls,
        [
            "is_defined[variable|a]",
            "is_active[package|omp]",
            "is_available[command|run]",
            "next[f]",
            "is_timeout[]",
            "label2type[atom|C1,x]"
        ]
    );
    assert_eq!(ev_ctx("is_file(/nonexistent/file/x)", &mut c), 0.0);
    assert!(eerr_ctx("is_os(Linux)", &mut c)
        .message
        .contains("not available"));
    assert!(eerr_ctx("gmask(all)", &mut c)
        .message
        .contains("atom-style"));
}

#[test]
fn both_sides_of_logic_operators_are_evaluated() {
    let mut c = Ctx {
        uniform: vec![0.1, 0.2],
        ..Default::default()
    };
    ev_ctx("0 && random(0,1,3) || random(0,1,3)", &mut c);
    assert!(c.uniform.is_empty());
}

#[test]
fn per_atom_items_are_rejected_in_scalar_evaluation() {
    for f in ["x", "vx*2", "radius", "d_foo"] {
        let e = eerr(f);
        assert!(e.message.starts_with("per-atom value"), "{f}: {e:?}");
    }
}

#[test]
fn lammps_stack_depth_flags_formulas_lammps_gets_wrong() {
    // LAMMPS 22 Jul 2025: "----1" -> 1 and "!!!!0" -> 0 (fine), but "-----1" and
    // "!!!!!!0" -> "Invalid syntax in variable formula", "0|^0 != 0<=1+!4" -> 0 (should
    // be 1), "0|^0 != 0<=1" -> 1 (fine): its stacks hold 4 entries.
    let d = |f: &str| parse(f).unwrap().lammps_stack_depth();
    assert_eq!(d("----1"), 4);
    assert_eq!(d("!!!!0"), 4);
    assert_eq!(d("-----1"), 5);
    assert_eq!(d("0|^0 != 0<=1"), 4);
    assert_eq!(d("0|^0 != 0<=1+!4"), 5);
    assert_eq!(ev("0|^0 != 0<=1+!4"), 1.0); // the documented precedence
    assert_eq!(d("0|^(0 != 0<=1+!4)"), 4); // parentheses get fresh stacks
    assert_eq!(d("1+2+3+4+5+6"), 2);
    assert_eq!(d("sqrt(1+2*3^4)"), 4);
}

#[test]
fn ast_is_reusable() {
    let e = parse("v_a*2").unwrap();
    let mut c = Ctx::default();
    c.vars.insert("a".into(), 1.0);
    assert_eq!(e.eval(&mut c).unwrap(), 2.0);
    c.vars.insert("a".into(), 4.0);
    assert_eq!(e.eval(&mut c).unwrap(), 8.0);
    assert_eq!(e.text(), "v_a*2");
}

// ---------------------------------------------------------------- errors

fn check(e: &ExprError, pos: usize, word: &str, msg_part: &str) {
    assert_eq!((e.pos, e.word.as_str()), (pos, word), "{e:?}");
    assert!(
        e.message.contains(msg_part),
        "{:?} does not contain {msg_part:?}",
        e.message
    );
}

#[test]
fn parse_errors() {
    check(
        &perr("sqr(2)"),
        0,
        "sqr",
        "unknown math function 'sqr': did you mean 'sqrt'?",
    );
    check(&perr("1+(2*3"), 2, "(", "unbalanced parenthesis");
    check(&perr("1+2)"), 3, ")", "unbalanced parenthesis");
    check(&perr(""), 0, "", "empty formula");
    check(&perr("   "), 0, "", "empty formula");
    check(&perr("1+"), 2, "", "ends after '+'");
    check(&perr("1 + * 2"), 4, "*", "expected a value");
    check(&perr("()"), 0, "()", "empty parentheses");
    check(&perr("+1"), 0, "+", "no unary '+'");
    check(&perr("2 3"), 2, "3", "missing operator");
    check(&perr("2 (3)"), 2, "(", "missing operator before '('");
    check(&perr("2x"), 1, "x", "missing operator");
    check(&perr("1e5e5"), 3, "e5", "missing operator");
    check(&perr("1,2"), 1, ",", "between the arguments");
    check(&perr("2=3"), 1, "=", "use '=='");
    check(&perr("2&3"), 1, "&", "use '&&'");
    check(&perr("2|3"), 1, "|", "'||'");
    check(&perr("1 ! 2"), 2, "!", "'!'");
    check(&perr("a ? b"), 2, "?", "unexpected character '?'");
    check(&perr("."), 0, ".", "not a number");
    check(&perr(".e5"), 0, ".e5", "not a number");
    check(&perr("1e400"), 0, "1e400", "out of the range");
    check(&perr("1e-310"), 0, "1e-310", "out of the range");
    check(&perr("sqrt (4)"), 0, "sqrt", "no space is allowed");
    check(
        &perr("sqrt()"),
        0,
        "sqrt",
        "takes 1 argument (sqrt(x)), but 0 were given",
    );
    check(&perr("sqrt(1,2)"), 0, "sqrt", "but 2 were given");
    check(&perr("atan2(1,)"), 8, ")", "empty argument");
    check(&perr("1+atan2(1"), 7, "(", "'atan2(' is never closed");
    check(&perr("ternary(1,2)"), 0, "ternary", "takes 3 arguments");
    check(&perr("stride2(1,2,3,4,5,6,7)"), 19, ",", "at most 6");
    check(
        &perr("vol(1)"),
        0,
        "vol",
        "is a thermo keyword, not a function",
    );
    check(&perr("PI(1)"), 0, "PI", "is a constant");
    check(&perr("xcm(all)"), 0, "xcm", "xcm(group,dim)");
    check(&perr("xcm(all,q)"), 8, "q", "invalid argument 'q' to xcm()");
    check(&perr("bound(all,xlo)"), 10, "xlo", "xmin");
    check(&perr("count()"), 0, "count", "missing group ID");
    check(&perr("sum(x)"), 4, "x", "needs a global vector");
    check(
        &perr("sum(v_a[2])"),
        4,
        "v_a[2]",
        "whole vector-style variable",
    );
    check(&perr("is_timeout(1)"), 0, "is_timeout", "no arguments");
    check(&perr("label2type(atoms,C)"), 11, "atoms", "invalid kind");
    check(
        &perr("is_active(pair)"),
        0,
        "is_active",
        "is_active(category,feature)",
    );
    check(&perr("x[]"), 1, "[]", "empty brackets");
    check(&perr("x[0]"), 2, "0", "must be positive");
    check(&perr("x[1+2]"), 2, "1+2", "only an integer or v_name");
    check(&perr("x[1"), 1, "[", "never closed");
    check(&perr("c_p[1][2][3]"), 9, "[", "at most 2");
    check(&perr("v_a[1][2]"), 6, "[", "at most 1");
    check(&perr("foo[1]"), 0, "foo", "not an atom property");
    check(&perr("C_pe"), 0, "C_pe", "needs an atom ID");
    check(&perr("c_"), 0, "c_", "no compute ID");
    check(&perr("v_"), 0, "v_", "no variable name");
    check(
        &perr("x[v_a-b]"),
        2,
        "v_a-b",
        "letters, numbers or underscores",
    );
}

#[test]
fn evaluation_errors() {
    check(&eerr("1/0"), 1, "/", "division by zero");
    check(
        &eerr("2 / (1-1)"),
        2,
        "/",
        "division by zero: '(1-1)' evaluates to 0",
    );
    check(&eerr("5%0"), 1, "%", "modulo by zero");
    check(&eerr("0^-1"), 1, "^", "0 raised to the negative power -1");
    check(
        &eerr("1+sqrt(-1)"),
        2,
        "sqrt(-1)",
        "sqrt() of negative value -1",
    );
    check(
        &eerr("ln(0)"),
        0,
        "ln(0)",
        "ln() of zero or negative value 0",
    );
    check(
        &eerr("log(-2)"),
        0,
        "log(-2)",
        "log() of zero or negative value -2",
    );
    check(&eerr("asin(2)"), 0, "asin(2)", "outside [-1,1]");
    check(&eerr("acos(-1.5)"), 0, "acos(-1.5)", "outside [-1,1]");
    check(
        &eerr("stagger(100,1000)"),
        0,
        "stagger(100,1000)",
        "x > y > 0",
    );
    check(
        &eerr("logfreq(100,10,10)"),
        0,
        "logfreq(100,10,10)",
        "y < z",
    );
    check(&eerr("stride(5,1,1)"), 0, "stride(5,1,1)", "x <= y");
    check(
        &eerr("ramp(1,2)"),
        0,
        "ramp(1,2)",
        "needs the current timestep",
    );
    check(
        &eerr_ctx("swiggle(1,2,0)", &mut at(5, 0, 10)),
        0,
        "swiggle(1,2,0)",
        "period z must not be 0",
    );
    check(
        &eerr_ctx("logfreq3(10,25,1000)", &mut at(1001, 0, 2000)),
        0,
        "logfreq3(10,25,1000)",
        "past the last step",
    );
    check(
        &eerr_ctx("logfreq2(10,5,1)", &mut at(20, 0, 0)),
        0,
        "logfreq2(10,5,1)",
        "never advances",
    );
    let mut c = at(5, 0, 10);
    c.step.as_mut().unwrap().dt_reset = true;
    check(
        &eerr_ctx("vdisplace(1,2)", &mut c),
        0,
        "vdisplace(1,2)",
        "fix dt/reset",
    );
    check(&eerr("2*foo"), 2, "foo", "unknown thermo keyword 'foo'");
    check(&eerr("tmep"), 0, "tmep", "did you mean 'temp'?");
    check(&eerr("pi*2"), 0, "pi", "did you mean 'PI'?");
    check(
        &eerr("v_nope+1"),
        0,
        "v_nope",
        "Invalid variable reference v_nope",
    );
    check(
        &eerr("x"),
        0,
        "x",
        "per-atom value in an equal-style formula",
    );
    check(&eerr("x[v_nope]"), 0, "x[v_nope]", "v_nope");
    let mut c = Ctx::default();
    c.vars.insert("z".into(), 0.4);
    check(
        &eerr_ctx("x[v_z]", &mut c),
        0,
        "x[v_z]",
        "must be a positive integer",
    );
    check(
        &eerr("gmask(all)"),
        0,
        "gmask(all)",
        "only be used in atom-style",
    );
    let none = |f: &str| parse(f).unwrap().eval(&mut NoContext).unwrap_err();
    check(&none("count(all)"), 0, "count(all)", "not available here");
    check(&none("is_os(x)"), 0, "is_os(x)", "not available here");
    check(
        &none("c_foo"),
        0,
        "c_foo",
        "compute 'foo' is not available here",
    );
    check(
        &none("vol"),
        0,
        "vol",
        "thermo keyword 'vol' is not available here",
    );
    check(
        &none("random(0,1,5)"),
        0,
        "random(0,1,5)",
        "not available here",
    );
}

#[test]
fn caret_points_at_the_problem() {
    let e = perr("1 + sqr(2)");
    assert_eq!(e.caret("1 + sqr(2)"), "1 + sqr(2)\n    ^");
}

// ---------------------------------------------------------------- formatting

#[test]
fn immediate_format_rules() {
    // default %.20g
    assert_eq!(
        format_immediate(1.0 / 3.0, None).unwrap(),
        "0.33333333333333331483"
    );
    assert_eq!(format_immediate(100.0, None).unwrap(), "100");
    assert_eq!(format_immediate(1e21, None).unwrap(), "1e+21");
    // accepted forms (regex search for %[0-9 ]*\.[0-9]+[efgEFG])
    assert_eq!(format_immediate(1.0, Some("%.3f m")).unwrap(), "1.000 m");
    assert_eq!(format_immediate(1.0, Some("%10.4f")).unwrap(), "    1.0000");
    assert_eq!(format_immediate(1.0, Some("%08.3f")).unwrap(), "0001.000");
    assert_eq!(format_immediate(1.0, Some("% .3f")).unwrap(), " 1.000");
    assert_eq!(format_immediate(1.0, Some("%.3f%%")).unwrap(), "1.000%");
    assert_eq!(format_immediate(1.0, Some("%.3F")).unwrap(), "1.000");
    // rejected by LAMMPS: "Incorrect conversion in format string"
    for f in ["%g", "%d", "%5.1d", "%-10.4f", "%+.3e", "%#.3g", "%f"] {
        let e = format_immediate(1.0, Some(f)).unwrap_err();
        assert!(
            e.message
                .starts_with("Incorrect conversion in format string"),
            "{f}"
        );
    }
    // result is cut at 255 bytes (LAMMPS snprintf into a 256-byte buffer)
    let long = format_immediate(1.0, Some("%.300f")).unwrap();
    assert_eq!(long.len(), 255);
    assert!(long.starts_with("1.000"));
    // splitting $(...) text
    assert_eq!(split_immediate("v_a/2:%.3f"), ("v_a/2", Some("%.3f")));
    assert_eq!(split_immediate("1:x%.3f"), ("1:x%.3f", None));
    assert_eq!(split_immediate("1:%1.3e:%.2f"), ("1:%1.3e", Some("%.2f")));
    assert_eq!(split_immediate("1+2"), ("1+2", None));
}

#[test]
fn format_variable_rule() {
    for f in ["%.15g", "%g", "%10.4f", "% -10.4f", "%e", "%.3E", "%5G"] {
        assert!(check_format_variable(f).is_ok(), "{f}");
    }
    for f in ["%d", "%.3f m", "x%g", "%+g", "%#g", "%-.3f%%"] {
        assert!(check_format_variable(f).is_err(), "{f}");
    }
}

#[test]
fn equal_style_values_are_passed_through_15_digits() {
    // LAMMPS 22 Jul 2025:  variable a equal 1/3 ; variable b equal v_a*3-1
    //                      print "$(v_b:%.17g) $(v_a:%.17g)"
    // printed: -1.1102230246251601e-15 0.33333333333333298
    let a = equal_style_round_trip(1.0 / 3.0);
    assert_eq!(g17(a), "0.33333333333333298");
    let mut c = Ctx::default();
    c.vars.insert("a".into(), a);
    let b = ev_ctx("v_a*3-1", &mut c);
    assert_eq!(g17(equal_style_round_trip(b)), "-1.1102230246251601e-15");
}

// ---------------------------------------------------------------- against LAMMPS

/// Ground truth from LAMMPS 22 Jul 2025 (pip wheel 2025.7.22.4). For each formula F the
/// deck had `variable aN equal "F"` and `print "$(F:%.17g)|$(v_aN:%.17g)|$(F)"`; the three
/// printed fields are kept: full value, value read back through v_aN (15 digits), and the
/// default %.20g form.
const LAMMPS_FORMULAS: &[(&str, &str, &str, &str)] = &[
    ("1+2*3^2-4/8", "18.5", "18.5", "18.5"),
    ("-2^2+3*-1", "1", "1", "1"),
    ("2^3^2", "64", "64", "64"),
    ("2^-3^2", "0.015625", "0.015625", "0.015625"),
    ("1||1|^1", "0", "0", "0"),
    ("1|^1||1", "1", "1", "1"),
    ("7%4%2", "1", "1", "1"),
    ("2*3%4", "2", "2", "2"),
    ("-7.5%2", "-1.5", "-1.5", "-1.5"),
    ("10-3-2", "5", "5", "5"),
    ("64/4/2", "8", "8", "8"),
    ("!0+!5*3", "1", "1", "1"),
    ("1<2==1&&3>=3", "1", "1", "1"),
    ("1 - -2^2", "-3", "-3", "-3"),
    (
        "(1.5e-3+.5)*2.-1E+2",
        "-98.997",
        "-98.997",
        "-98.996999999999999886",
    ),
    (
        "sqrt(2)*exp(-1.5)+ln(10)-log(2)",
        "2.3171087959864547",
        "2.3171087959864498",
        "2.3171087959864546946",
    ),
    ("sin(PI/6)+cos(PI/3)+tan(PI/4)", "2", "2", "2"),
    (
        "asin(0.5)+acos(-0.25)+atan(3)+atan2(-1,-2)",
        "0.91817608534454198",
        "0.91817608534454198",
        "0.91817608534454198121",
    ),
    (
        "ceil(-2.5)+floor(-2.5)*10+round(-3.5)*100+round(3.49999)*1000",
        "2668",
        "2668",
        "2668",
    ),
    (
        "abs(-3.25)*sign(-0.1)+ternary(0.0,1,2)",
        "-1.25",
        "-1.25",
        "-1.25",
    ),
    (
        "1/3",
        "0.33333333333333331",
        "0.33333333333333298",
        "0.33333333333333331483",
    ),
    (
        "0.1*3",
        "0.30000000000000004",
        "0.29999999999999999",
        "0.30000000000000004441",
    ),
    (
        "exp(700)",
        "1.0142320547350045e+304",
        "1.014232054735e+304",
        "1.0142320547350044928e+304",
    ),
    (
        "2^0.5",
        "1.4142135623730951",
        "1.4142135623731",
        "1.4142135623730951455",
    ),
    (
        "ln(1e-300)",
        "-690.77552789821368",
        "-690.77552789821402",
        "-690.77552789821368151",
    ),
    ("(2>1)*7+(1>2)*5+(1!=1)*3+(2<=2)", "8", "8", "8"),
    (
        "2^0.5^2",
        "2.0000000000000004",
        "2",
        "2.0000000000000004441",
    ),
    (
        "0.1+0.2",
        "0.30000000000000004",
        "0.29999999999999999",
        "0.30000000000000004441",
    ),
    (
        "PI",
        "3.1415926535897931",
        "3.14159265358979",
        "3.141592653589793116",
    ),
    (
        "1e-5",
        "1.0000000000000001e-05",
        "1.0000000000000001e-05",
        "1.0000000000000000818e-05",
    ),
    (
        "2^64",
        "1.8446744073709552e+19",
        "1.8446744073709601e+19",
        "18446744073709551616",
    ),
    (
        "123456789012345678901234",
        "1.2345678901234569e+23",
        "1.23456789012346e+23",
        "1.234567890123456858e+23",
    ),
];

#[test]
fn lammps_formulas() {
    for &(f, full, via_v, default) in LAMMPS_FORMULAS {
        let v = ev(f);
        assert_eq!(g17(v), full, "{f}");
        assert_eq!(g17(equal_style_round_trip(v)), via_v, "{f} through v_");
        assert_eq!(
            format_immediate(v, None).unwrap(),
            default,
            "{f} with %.20g"
        );
    }
    // printed by LAMMPS as "-nan" (NaN sign bit set by pow) and "inf"
    assert!(ev("-3^0.5").is_nan());
    assert!(ev("(-8)^(1/3)").is_nan());
    assert_eq!(format_immediate(ev("1e308*10"), None).unwrap(), "inf");
    assert_eq!(format_immediate(ev("-0.5"), Some("%.0f")).unwrap(), "-0");
    assert_eq!(format_immediate(ev("0*-1"), Some("%.3f")).unwrap(), "0.000");
}

/// Random formulas (generated by a script, 8600 in all, every one whose LAMMPS stack depth
/// is <= 4 agreed to the last printed digit); these 50 are kept. Ground truth from LAMMPS
/// 22 Jul 2025, deck lines `print "R<n>|$(F:%.17g)"`.
const LAMMPS_RANDOM: &[(&str, &str)] = &[
    ("asin(sin(10^ 1.5/2))", "-0.10342503289293009"),
    (
        "round(floor(6.02e23^1.5!= 123456.789 |^1.^2))---1.5e1",
        "-15",
    ),
    (
        "log(1+abs((sign(!.25))/(0.5+abs(sign(1.25e-3)^2))%(1.5+abs((4)))))",
        "0.22184874961635634",
    ),
    ("7+ceil(- 0.5) -sign(6.02e23)", "6"),
    ("atan2(7!=1.25e-3,cos(123456.789))", "1.51916970996627"),
    ("(ln(1+abs((0.1))))", "0.095310179804324935"),
    ("tan(2.5E+0)*(4)", "-2.9880891889546413"),
    ("(atan2(1.5e1,1))^1.5", "1.8448904097800676"),
    (
        "(exp(sin((!123456.789<=1.25e-3+ sign(123456.789/0.5)))))",
        "2.319776824715853",
    ),
    ("acos(sin(1.!=2<2<=1e-2))", "1.5707963267948966"),
    ("asin(sin((1E5)))/2", "0.017878208354286752"),
    ("(1.) * acos(sin(1.25e-3))", "1.5695463267948966"),
    (
        "atan(cos((.25>(1e-2))) <=!(2* 0.1 >=7))",
        "0.78539816339744828",
    ),
    ("atan2(1.25e-3,0.5)", "0.0024999947916861977"),
    ("ceil(tan(1E5)|| 1.5e1) /-4", "-0.25"),
    ("atan2(!!1,((.25)))", "1.3258176636680326"),
    ("atan(3.<=7^1.5)", "0.78539816339744828"),
    ("sin(1.5e1 - 1.5e1|^4 !=.25^2)", "0.8414709848078965"),
    ("ln(1+abs(-round(2.5E+0 % 7)))", "1.3862943611198906"),
    (
        "atan2(1.25e-3,(3./ 7)|^sign((0.5))&& (123456.789))",
        "1.5707963267948966",
    ),
    ("cos(1 !=3.- !1E5) *-(10)/ -4", "1.3507557646703494"),
    (
        "(! 1< (0.5))* ternary(1.<=4 -1.5e1 +.25,6.02e23>0.5/7,round(10+0.5))",
        "11",
    ),
    (
        "abs(log(1+abs(exp(sin(4|^2))))!=10 +0.5>= 1.5e1 ==1.^3)/ 3",
        "0.33333333333333331",
    ),
    ("(exp(sin(-1e-2))^1.5)", "0.98511218587984706"),
    (
        "sin(2.5E+0-1.&&(3.)|^-2.5E+0 ^2*0>2.5E+0)",
        "0.8414709848078965",
    ),
    (
        "((1e-2)*asin(sin((1E5||1.25e-3)<=acos(sin(1e-2))!=sin(2))))",
        "0.01",
    ),
    ("acos(sin(((1.5e1))))", "0.86283305884593053"),
    ("(ceil(ln(1+abs(123456.789))))", "12"),
    ("(acos(sin(0< 0)))", "1.5707963267948966"),
    ("sqrt(abs(1.5e1))", "3.872983346207417"),
    ("log(1+abs(123456.789%2^3))", "0.25261034056841863"),
    ("((acos(sin(ceil(0.5^1.5)))))/ 0.5", "1.1415926535897933"),
    ("(0.5)*acos(sin(1))", "0.28539816339744833"),
    ("acos(sin(0)) % 7", "1.5707963267948966"),
    ("asin(sin((0.5)))", "0.5"),
    (
        "acos(sin(asin(sin(7|^ 123456.789))))^2",
        "2.4674011002723395",
    ),
    ("sqrt(abs(2-1E5 !=-1e-2))^ 1.5/7", "0.14285714285714285"),
    (
        "acos(sin(10* 2^3> asin(sin(0.5)) |^1e-2-123456.789^ 2))",
        "1.5707963267948966",
    ),
    ("!1E5*10*1e-2+6.02e23/0.5", "1.204e+24"),
    ("acos(sin(round(1.25e-3)))", "1.5707963267948966"),
    ("atan(-(6.02e23>1E5% 3))", "-0.78539816339744828"),
    ("-acos(sin(4 <=1E5))", "-0.57079632679489667"),
    ("sign(2||1e-2+0.5^2) -123456.789/0.5", "-246912.57800000001"),
    (
        "atan(! !4==2.5E+0 ^0.5+ acos(sin(7))%2>=(!7/ 2))",
        "0.78539816339744828",
    ),
    ("(((sin(1E5 !=4))))", "0.8414709848078965"),
    ("(.25)/(0.5+abs(1))%(1.5+abs(1E5))", "0.16666666666666666"),
    ("acos(sin(1.5e1))", "0.86283305884593053"),
    ("acos(sin(cos(1)))", "1.0304940209267568"),
    ("(cos(exp(sin(!3.))))", "0.54030230586813977"),
    ("asin(sin(0.5^2))", "0.25"),
];

#[test]
fn lammps_random_formulas() {
    for &(f, want) in LAMMPS_RANDOM {
        let e = parse(f).unwrap();
        assert!(e.lammps_stack_depth() <= LAMMPS_MAXLEVEL, "{f}");
        let v = e.eval(&mut NoContext).unwrap();
        assert_eq!(format_immediate(v, Some("%.17g")).unwrap(), want, "{f}");
    }
}

/// From LAMMPS 22 Jul 2025: `print "[F] => [$(F:FMT)]"` for each (F, FMT).
const LAMMPS_FORMATS: &[(&str, &str, &str)] = &[
    ("1e-5", "%.3g", "1e-05"),
    ("123.456", "%12.3e", "   1.235e+02"),
    ("-123.456", "%012.3f", "-0000123.456"),
    ("0.000123456", "%.10g", "0.000123456"),
    ("1e15", "%.20g", "1000000000000000"),
    ("123456789", "%.3g", "1.23e+08"),
    ("5e-5", "%.0e", "5e-05"),
    ("0.15", "%.1f", "0.1"),
    ("0.25", "%.1f", "0.2"),
    ("0.35", "%.1f", "0.3"),
    ("2.675", "%.2f", "2.67"),
    ("1", "% 10.3e", " 1.000e+00"),
    ("-1", "% .3f", "-1.000"),
    ("1.5", "%5.0f", "    2"),
    ("999.9999", "%.3f", "1000.000"),
    ("99.99", "%.1e", "1.0e+02"),
    ("0.0009999", "%.2g", "0.001"),
    ("2.5", "%.0f", "2"),
    ("3.5", "%.0f", "4"),
    ("2.5", "%.0e", "2e+00"),
    ("12345.6789", "%.3g", "1.23e+04"),
    ("9.9999996", "%.6g", "10"),
    ("1", "%.3fabc", "1.000abc"),
    ("1e22", "%.3f", "10000000000000000000000.000"),
    ("2^70", "%.0f", "1180591620717411303424"),
    (
        "PI",
        "%.50f",
        "3.14159265358979311599796346854418516159057617187500",
    ),
    ("-0.4", "%.0f", "-0"),
    ("-0", "%.3f", "0.000"),
];

#[test]
fn lammps_formats() {
    for &(f, fmt, want) in LAMMPS_FORMATS {
        assert_eq!(
            format_immediate(ev(f), Some(fmt)).unwrap(),
            want,
            "$({f}:{fmt})"
        );
    }
}

/// LAMMPS 22 Jul 2025, deck: a 2-atom box, `timestep 0.005`, the variables
///   r=ramp(1,3) vd=vdisplace(1,2) sw=swiggle(1,2,0.3) cw=cwiggle(1,2,0.3)
///   sg=stagger(100,30) lf=logfreq(10,4,10) l2=logfreq2(10,18,10) l3=logfreq3(10,25,1000)
///   st=stride(20,150,25) s2=stride2(0,300,50,60,80,3) ds=stride(0,10,5)
/// `thermo_style custom step v_r ... v_ds`, `thermo_modify format float %.17g`,
/// `thermo 10`, `run 100 start 0 stop 200`. These are its thermo lines.
const LAMMPS_RUN: &str = "
         0  1 1 1 1 30 10 10 10 20 50 5
        10  1.1000000000000001 1.1000000000000001 2.7320508075688776 2 30 20 15 13 20 50 9.2233720368547748e+18
        20  1.2 1.2 2.7320508075688767 4 30 30 25 22 45 50 9.2233720368547748e+18
        30  1.3 1.3 1.0000000000000002 5 100 40 35 32 45 50 9.2233720368547748e+18
        40  1.3999999999999999 1.3999999999999999 -0.73205080756887764 3.9999999999999991 100 100 45 47 45 50 9.2233720368547748e+18
        50  1.5 1.5 -0.73205080756887719 1.9999999999999998 100 100 55 57 70 60 9.2233720368547748e+18
        60  1.6000000000000001 1.6000000000000001 0.99999999999999956 1 100 100 65 69 70 63 9.2233720368547748e+18
        70  1.7 1.7000000000000002 2.7320508075688776 2.0000000000000004 100 100 75 83 95 72 9.2233720368547748e+18
        80  1.8 1.8 2.7320508075688767 4.0000000000000018 100 100 85 83 95 100 9.2233720368547748e+18
        90  1.8999999999999999 1.8999999999999999 0.99999999999999722 5 100 100 95 100 95 100 9.2233720368547748e+18
       100  2 2 -0.73205080756887742 3.9999999999999996 130 200 150 122 120 150 9.2233720368547748e+18";

#[test]
fn lammps_time_dependent_run() {
    let formulas = [
        "ramp(1,3)",
        "vdisplace(1,2)",
        "swiggle(1,2,0.3)",
        "cwiggle(1,2,0.3)",
        "stagger(100,30)",
        "logfreq(10,4,10)",
        "logfreq2(10,18,10)",
        "logfreq3(10,25,1000)",
        "stride(20,150,25)",
        "stride2(0,300,50,60,80,3)",
        "stride(0,10,5)",
    ];
    let parsed: Vec<Expr> = formulas.iter().map(|f| parse(f).unwrap()).collect();
    for line in LAMMPS_RUN.lines().filter(|l| !l.trim().is_empty()) {
        let cols: Vec<&str> = line.split_whitespace().collect();
        let step: i64 = cols[0].parse().unwrap();
        let mut c = at(step, 0, 200);
        for (k, e) in parsed.iter().enumerate() {
            // thermo prints floats with %.17g and integer-valued ones as integers
            let v = e.eval(&mut c).unwrap();
            assert_eq!(g17(v), cols[k + 1], "{} at step {step}", formulas[k]);
        }
    }
    // after the run (not running any more, begin = 0, step = 100): LAMMPS printed
    // "after: 1 2 -0.73205080756887742" for ramp(1,3) vdisplace(1,2) swiggle(1,2,0.3)
    let mut c = at(100, 0, 200);
    c.step.as_mut().unwrap().running = false;
    assert_eq!(ev_ctx("ramp(1,3)", &mut c), 1.0);
    assert_eq!(g17(ev_ctx("vdisplace(1,2)", &mut c)), "2");
    assert_eq!(
        g17(ev_ctx("swiggle(1,2,0.3)", &mut c)),
        "-0.73205080756887742"
    );
}

#[test]
fn lammps_maxbigint_double() {
    // what stride() returns past its end: 9223372036854775807-512 as a double
    assert_eq!(
        format_immediate(MAXBIGINT_DOUBLE, Some("%.0f")).unwrap(),
        "9223372036854774784"
    );
}
