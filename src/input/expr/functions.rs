//! The names a formula knows: the math, group, special and feature functions, the atom
//! properties, the constants and the thermo keywords; and the suggestions made for a name that
//! is none of them.

/// Math functions: their arguments are formulas themselves (variable.rst "Math Functions").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MathFn {
    Sqrt,
    Exp,
    Ln,
    Log,
    Abs,
    Sign,
    Sin,
    Cos,
    Tan,
    Asin,
    Acos,
    Atan,
    Atan2,
    Random,
    Normal,
    Ceil,
    Floor,
    Round,
    Ternary,
    Ramp,
    Stagger,
    Logfreq,
    Logfreq2,
    Logfreq3,
    Stride,
    Stride2,
    Vdisplace,
    Swiggle,
    Cwiggle,
}

/// (name, function, signature). The arity is the number of commas in the signature + 1.
pub(super) const MATH_FUNCS: &[(&str, MathFn, &str)] = &[
    ("sqrt", MathFn::Sqrt, "sqrt(x)"),
    ("exp", MathFn::Exp, "exp(x)"),
    ("ln", MathFn::Ln, "ln(x)"),
    ("log", MathFn::Log, "log(x)"),
    ("abs", MathFn::Abs, "abs(x)"),
    ("sign", MathFn::Sign, "sign(x)"),
    ("sin", MathFn::Sin, "sin(x)"),
    ("cos", MathFn::Cos, "cos(x)"),
    ("tan", MathFn::Tan, "tan(x)"),
    ("asin", MathFn::Asin, "asin(x)"),
    ("acos", MathFn::Acos, "acos(x)"),
    ("atan", MathFn::Atan, "atan(x)"),
    ("atan2", MathFn::Atan2, "atan2(y,x)"),
    ("random", MathFn::Random, "random(lo,hi,seed)"),
    ("normal", MathFn::Normal, "normal(mu,sigma,seed)"),
    ("ceil", MathFn::Ceil, "ceil(x)"),
    ("floor", MathFn::Floor, "floor(x)"),
    ("round", MathFn::Round, "round(x)"),
    ("ternary", MathFn::Ternary, "ternary(cond,x,y)"),
    ("ramp", MathFn::Ramp, "ramp(x,y)"),
    ("stagger", MathFn::Stagger, "stagger(x,y)"),
    ("logfreq", MathFn::Logfreq, "logfreq(x,y,z)"),
    ("logfreq2", MathFn::Logfreq2, "logfreq2(x,y,z)"),
    ("logfreq3", MathFn::Logfreq3, "logfreq3(x,y,z)"),
    ("stride", MathFn::Stride, "stride(x,y,z)"),
    ("stride2", MathFn::Stride2, "stride2(x,y,z,a,b,c)"),
    ("vdisplace", MathFn::Vdisplace, "vdisplace(x,y)"),
    ("swiggle", MathFn::Swiggle, "swiggle(x,y,z)"),
    ("cwiggle", MathFn::Cwiggle, "cwiggle(x,y,z)"),
];

impl MathFn {
    fn entry(self) -> &'static (&'static str, MathFn, &'static str) {
        MATH_FUNCS
            .iter()
            .find(|e| e.1 == self)
            .expect("every MathFn is in MATH_FUNCS")
    }
    pub fn name(self) -> &'static str {
        self.entry().0
    }
    pub(crate) fn signature(self) -> &'static str {
        self.entry().2
    }
    pub(crate) fn arity(self) -> usize {
        self.signature().matches(',').count() + 1
    }
}

/// What the second argument of a group function is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum GroupArg {
    None,
    /// x, y or z
    Dim,
    /// xmin, xmax, ymin, ymax, zmin, zmax
    Dir,
    /// xx, yy, zz, xy, yz, xz
    DimDim,
}

/// Group functions (variable.rst "Group and Region Functions"); an extra last argument makes
/// them region functions.
pub(super) const GROUP_FUNCS: &[(&str, GroupArg)] = &[
    ("count", GroupArg::None),
    ("mass", GroupArg::None),
    ("charge", GroupArg::None),
    ("xcm", GroupArg::Dim),
    ("vcm", GroupArg::Dim),
    ("fcm", GroupArg::Dim),
    ("bound", GroupArg::Dir),
    ("gyration", GroupArg::None),
    ("ke", GroupArg::None),
    ("angmom", GroupArg::Dim),
    ("torque", GroupArg::Dim),
    ("inertia", GroupArg::DimDim),
    ("omega", GroupArg::Dim),
];

/// Special functions (variable.rst "Special Functions"); their arguments are not formulas.
pub(super) const SPECIAL_FUNCS: &[&str] = &[
    "sum",
    "min",
    "max",
    "ave",
    "trap",
    "slope",
    "sort",
    "rsort",
    "gmask",
    "rmask",
    "grmask",
    "next",
    "is_file",
    "is_os",
    "extract_setting",
    "label2type",
    "is_typelabel",
    "is_timeout",
];

/// Feature functions (variable.rst "Feature Functions").
pub(super) const FEATURE_FUNCS: &[&str] = &["is_available", "is_active", "is_defined"];

/// Atom properties that can be indexed by atom ID, `x[123]` (variable.rst "Atom Values").
/// LAMMPS 22 Jul 2025 also accepts `radius[i]`.
pub const ATOM_VALUES: &[&str] = &[
    "id", "mass", "type", "mol", "radius", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "q",
];

/// Atom properties usable as per-atom vectors in atom-style formulas.
pub const ATOM_VECTORS: &[&str] = ATOM_VALUES;

/// Named constants (variable.rst "Numbers, constants, and thermo keywords"); `version` is
/// asked of the context.
pub(super) const CONSTANTS: &[(&str, f64)] = &[
    ("PI", std::f64::consts::PI),
    ("yes", 1.0),
    ("no", 0.0),
    ("on", 1.0),
    ("off", 0.0),
    ("true", 1.0),
    ("false", 0.0),
];

/// thermo_style custom keywords, used only to suggest corrections for misspelt names.
const THERMO_KEYWORDS: &[&str] = &[
    "step",
    "elapsed",
    "elaplong",
    "dt",
    "time",
    "cpu",
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "timeremain",
    "atoms",
    "temp",
    "press",
    "pe",
    "ke",
    "etotal",
    "evdwl",
    "ecoul",
    "epair",
    "ebond",
    "eangle",
    "edihed",
    "eimp",
    "emol",
    "elong",
    "etail",
    "enthalpy",
    "ecouple",
    "econserve",
    "vol",
    "density",
    "lx",
    "ly",
    "lz",
    "xlo",
    "xhi",
    "ylo",
    "yhi",
    "zlo",
    "zhi",
    "xy",
    "xz",
    "yz",
    "xlat",
    "ylat",
    "zlat",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "pxx",
    "pyy",
    "pzz",
    "pxy",
    "pxz",
    "pyz",
    "fmax",
    "fnorm",
    "nbuild",
    "ndanger",
    "cella",
    "cellb",
    "cellc",
    "cellalpha",
    "cellbeta",
    "cellgamma",
];

pub(super) fn is_function_name(w: &str) -> bool {
    MATH_FUNCS.iter().any(|e| e.0 == w)
        || GROUP_FUNCS.iter().any(|e| e.0 == w)
        || SPECIAL_FUNCS.contains(&w)
        || FEATURE_FUNCS.contains(&w)
}

fn all_function_names() -> impl Iterator<Item = &'static str> {
    MATH_FUNCS
        .iter()
        .map(|e| e.0)
        .chain(GROUP_FUNCS.iter().map(|e| e.0))
        .chain(SPECIAL_FUNCS.iter().copied())
        .chain(FEATURE_FUNCS.iter().copied())
}

pub(super) fn unknown_function_message(name: &str) -> String {
    if THERMO_KEYWORDS.contains(&name) {
        return format!(
            "'{name}' is a thermo keyword, not a function: write '{name}' without parentheses"
        );
    }
    if name == "version" || CONSTANTS.iter().any(|c| c.0 == name) {
        return format!(
            "'{name}' is a constant, not a function: write '{name}' without parentheses"
        );
    }
    if ATOM_VECTORS.contains(&name) {
        return format!("'{name}' is an atom property, not a function: write {name}[atomID] for one atom's value");
    }
    let kind = if GROUP_FUNCS.iter().any(|e| closest_ok(name, e.0)) {
        "group"
    } else {
        "math"
    };
    match closest(name, all_function_names()) {
        Some(s) => format!("unknown {kind} function '{name}': did you mean '{s}'?"),
        None => {
            format!(
            "unknown function '{name}()': the math functions are {}; the group functions are {}; \
             the special functions are {}, {}",
            MATH_FUNCS.iter().map(|e| e.0).collect::<Vec<_>>().join(", "),
            GROUP_FUNCS.iter().map(|e| e.0).collect::<Vec<_>>().join(", "),
            SPECIAL_FUNCS.join(", "),
            FEATURE_FUNCS.join(", ")
        )
        }
    }
}

/// Edit distance with adjacent transpositions (optimal string alignment), for suggestions:
/// "tmep" is 1 away from "temp".
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut d = vec![vec![0usize; b.len() + 1]; a.len() + 1];
    for (i, row) in d.iter_mut().enumerate() {
        row[0] = i;
    }
    for (j, cell) in d[0].iter_mut().enumerate() {
        *cell = j;
    }
    for i in 1..=a.len() {
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (d[i - 1][j] + 1)
                .min(d[i][j - 1] + 1)
                .min(d[i - 1][j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(d[i - 2][j - 2] + 1);
            }
            d[i][j] = v;
        }
    }
    d[a.len()][b.len()]
}

fn closest_ok(word: &str, cand: &str) -> bool {
    if word.len() > 64 {
        return false;
    }
    let limit = if word.chars().count() <= 3 { 1 } else { 2 };
    edit_distance(&word.to_ascii_lowercase(), &cand.to_ascii_lowercase()) <= limit
}

fn closest<'c>(word: &str, cands: impl Iterator<Item = &'c str>) -> Option<&'c str> {
    // no name is that long: a huge word (a 1 MB line) is no typo, and the distance would cost
    // its length times each candidate's
    if word.len() > 64 {
        return None;
    }
    let lw = word.to_ascii_lowercase();
    let mut best: Option<(usize, &str)> = None;
    for c in cands {
        if c == word {
            continue;
        }
        let d = edit_distance(&lw, &c.to_ascii_lowercase());
        if closest_ok(word, c) && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|b| b.1)
}

pub(super) fn unknown_name_message(k: &str) -> String {
    if THERMO_KEYWORDS.contains(&k) {
        return format!("thermo keyword '{k}' is not available here");
    }
    if let Some(rest) = k.strip_prefix("V_") {
        return format!(
            "unknown name '{k}': variable references are written with a lowercase v, v_{rest}"
        );
    }
    let consts = CONSTANTS
        .iter()
        .map(|c| c.0)
        .chain(std::iter::once("version"));
    if let Some(s) = closest(k, THERMO_KEYWORDS.iter().copied().chain(consts)) {
        return format!("unknown thermo keyword '{k}': did you mean '{s}'?");
    }
    if let Some(s) = closest(k, all_function_names()) {
        return format!("unknown thermo keyword '{k}': did you mean the function '{s}(...)'?");
    }
    format!(
        "unknown thermo keyword '{k}' (names in a formula are thermo keywords unless they start \
         with c_, f_ or v_, are constants like PI, or are followed by '(' or '[')"
    )
}
