//! What the readers of a run's results need from the force computation.
//!
//! The plan leaves out what nothing reads: torques when nothing integrates rotation, the pair
//! virial on steps without output, the per-atom virial of `compute stress/atom`. A value that a
//! deck reads must then be computed whatever path it is read through: a dump column, a compute
//! read by a dump, a thermo keyword or column, a variable (at any depth), `fix ave/*`, `fix
//! print`, `compute reduce`. This module walks every reader down to the quantities it reads.
//!
//! LAMMPS does the same at run time: each reader that invoked a compute with a time flag
//! (pressure, stress/atom) registers its next output step (`Modify::addstep_compute`), and
//! `Integrate::ev_set` tallies the virial on the steps some compute asked for. sable decides
//! from the deck before the run: what each reader needs ([`Needs`]), and at each step, which
//! readers read on it ([`Readers::due`]).

use crate::compute::eval::PerAtomRef;
use crate::input::expr::{Expr, Index, Node, NodeKind, VectorSource};
use crate::input::variables::Var;
use crate::io::dump::{LocalColumn, Style};
use crate::io::thermo::Col;
use crate::sim::Sim;
use std::collections::HashMap;

pub use crate::engine::force::Needs;

/// A reader of results, and when it reads.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Reader {
    /// the thermo output (its columns), on thermo steps
    Thermo,
    /// a dump, on its output steps
    Dump(String),
    /// a fix that reads on its own schedule (ave/time, ave/chunk, ave/atom, print)
    Fix(String),
    /// what is read on every step: the variables of `fix move variable` and of moving regions
    /// (evaluated in the middle of a step, they read the values of the step before)
    EveryStep(String),
}

/// Every reader of the deck and what it needs, decided at the start of a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Readers {
    pub list: Vec<(Reader, Needs)>,
    /// what the computes of the deck need: computed on the last step of a run (and on every
    /// step once a signal asked the run to stop), for whatever reads them between runs
    pub after: Needs,
}

impl Readers {
    pub fn new(sim: &Sim) -> Readers {
        let mut list = Vec::new();
        let mut w = Walk::new(sim);
        let mut thermo = Needs::default();
        for (_, c) in &sim.thermo.cols {
            thermo.or(w.thermo_col(c));
        }
        list.push((Reader::Thermo, thermo));
        for d in sim.dumps.values() {
            let mut n = Needs::default();
            match &d.style {
                Style::Xyz => {}
                Style::Custom(cols) => {
                    for (_, c) in cols {
                        n.or(w.peratom_ref(c));
                    }
                }
                Style::Local(cols) => {
                    for (_, c) in cols {
                        if let LocalColumn::Compute(id, _) = c {
                            n.or(w.compute(id));
                        }
                    }
                }
            }
            // `dump_modify skip v_name` is read on the dump's steps
            if let Some(v) = &d.skip {
                n.or(w.variable(v));
            }
            list.push((Reader::Dump(d.id.clone()), n));
        }
        for f in sim.fixes.values() {
            let Some((when, reads)) = f.state.reads() else {
                continue;
            };
            let mut n = Needs::default();
            for r in &reads {
                n.or(w.reads(r));
            }
            let reader = match when {
                crate::fix::ReadsWhen::ItsSteps => Reader::Fix(f.id.clone()),
                crate::fix::ReadsWhen::EveryStep => Reader::EveryStep(format!("fix {}", f.id)),
            };
            list.push((reader, n));
        }
        for r in sim.regions.values() {
            if let Some(m) = &r.motion {
                let mut n = Needs::default();
                for name in m.dvar.iter().chain(std::iter::once(&m.theta_var)).flatten() {
                    n.or(w.variable(name));
                }
                list.push((Reader::EveryStep(format!("region {}", r.id)), n));
            }
        }
        // what the commands after a run may read (print, variables, write_dump, if): the
        // state of its last step, with every quantity a compute of the deck can ask for
        let mut after = Needs::default();
        for c in sim.computes.values() {
            after.or(w.compute(&c.id));
        }
        Readers { list, after }
    }

    /// What the readers need over the whole run.
    pub fn all(&self) -> Needs {
        let mut n = Needs::default();
        for (_, r) in &self.list {
            n.or(*r);
        }
        n
    }

    /// What the readers that read at the current step need (the forces of this step are
    /// about to be computed; the readers run after them, at the end of the step). At the run's
    /// setup every reader counts: each may write its first output there. On the run's last
    /// step, and on every step after a stopping signal (the run stops at a step not known in
    /// advance, and writes a frame of every dump there), what any compute needs counts too.
    pub(crate) fn due(&self, sim: &Sim, setup: bool) -> Needs {
        let mut n = Needs::default();
        if sim.sys.step == sim.run_last || crate::run::signals::signal_received().is_some() {
            n.or(self.after);
        }
        for (r, need) in &self.list {
            if !(need.virial || need.vatom) || n.virial && n.vatom {
                continue;
            }
            if setup || reads_at(sim, r) {
                n.virial |= need.virial;
                n.vatom |= need.vatom;
            }
        }
        n
    }
}

/// Does reader `r` read at the current step?
fn reads_at(sim: &Sim, r: &Reader) -> bool {
    let step = sim.sys.step;
    match r {
        Reader::Thermo => {
            let t = &sim.thermo;
            !sim.running
                || step == sim.run_first
                || (t.every > 0 && step % t.every == 0)
                || step == sim.run_last
        }
        Reader::Dump(id) => sim.dumps.get(id).is_some_and(|d| d.due_at(step, false)),
        Reader::Fix(id) => sim.fixes.get(id).is_some_and(|f| f.state.acts_on(step)),
        Reader::EveryStep(_) => true,
    }
}

/// A walk from readers down to the quantities they read, through computes and variables. What
/// a compute or variable needs is found once and remembered (a variable that reads itself is
/// the formula evaluator's error to give: the walk stops there).
struct Walk<'a> {
    sim: &'a Sim,
    known: HashMap<(char, String), Needs>,
}

impl<'a> Walk<'a> {
    fn new(sim: &'a Sim) -> Walk<'a> {
        Walk {
            sim,
            known: HashMap::new(),
        }
    }

    fn thermo_col(&mut self, c: &Col) -> Needs {
        match c {
            Col::Keyword(k) => keyword(k),
            Col::Compute(id, _) => self.compute(id),
            Col::Variable(name) | Col::VariableElement(name, _) => self.variable(name),
            Col::Fix(..) => Needs::default(),
        }
    }

    fn peratom_ref(&mut self, r: &PerAtomRef) -> Needs {
        match r {
            PerAtomRef::Attr(a) => Needs {
                torque: matches!(a, crate::compute::attr::Attr::Torque(_)),
                ..Needs::default()
            },
            PerAtomRef::Compute(id, _) => self.compute(id),
            PerAtomRef::Var(name) => self.variable(name),
            // a fix's per-atom values are what it stored when it ran (fix ave/atom is a
            // reader of its own)
            PerAtomRef::Fix(..) => Needs::default(),
        }
    }

    fn compute(&mut self, id: &str) -> Needs {
        self.memo('c', id, Self::compute_uncached)
    }

    /// What `f` finds for the compute or variable `name`, found once; while it is being found a
    /// second visit (a variable that reads itself) finds nothing.
    fn memo(&mut self, kind: char, name: &str, f: fn(&mut Self, &str) -> Needs) -> Needs {
        let key = (kind, name.to_string());
        if let Some(n) = self.known.get(&key) {
            return *n;
        }
        self.known.insert(key.clone(), Needs::default());
        let n = f(self, name);
        self.known.insert(key, n);
        n
    }

    fn compute_uncached(&mut self, id: &str) -> Needs {
        let Some(c) = self.sim.computes.get(id) else {
            return Needs::default();
        };
        let mut n = c.state.needs();
        for r in c.state.reads() {
            n.or(self.reads(&r));
        }
        n
    }

    /// What a quantity a fix or compute reads needs.
    fn reads(&mut self, r: &crate::fix::Reads) -> Needs {
        match r {
            crate::fix::Reads::Compute(id) => self.compute(id),
            crate::fix::Reads::Variable(name) => self.variable(name),
            crate::fix::Reads::PerAtom(r) => self.peratom_ref(r),
            crate::fix::Reads::Text(t) => self.text(t),
        }
    }

    fn variable(&mut self, name: &str) -> Needs {
        self.memo('v', name, Self::variable_uncached)
    }

    fn variable_uncached(&mut self, name: &str) -> Needs {
        match self.sim.vars.map.get(name) {
            Some(Var::Equal { expr, .. }) | Some(Var::Atom { expr, .. }) => self.expr(expr),
            Some(Var::Vector {
                expr: Some(expr), ..
            }) => self.expr(expr),
            Some(Var::Format { var, .. }) => {
                let var = var.clone();
                self.variable(&var)
            }
            // strings, indexes, loops, files: text, substituted when the deck reads them
            Some(Var::Str(s)) | Some(Var::World(s)) => self.text(s),
            _ => Needs::default(),
        }
    }

    /// A text with `$name`, `${name}` and `$(formula)` in it (fix print, string variables).
    fn text(&mut self, text: &str) -> Needs {
        let mut names = Vec::new();
        let mut formulas = Vec::new();
        let _ = crate::input::lexer::substitute(text, |r| {
            match r {
                crate::input::lexer::DollarRef::Var(n) => names.push(n.to_string()),
                crate::input::lexer::DollarRef::Immediate { expr, .. } => {
                    formulas.push(expr.to_string())
                }
            }
            Ok(String::new())
        });
        let mut n = Needs::default();
        for v in names {
            n.or(self.variable(&v));
        }
        for f in formulas {
            if let Ok(e) = crate::input::expr::parse(&f) {
                n.or(self.expr(&e));
            }
        }
        n
    }

    fn expr(&mut self, e: &Expr) -> Needs {
        let mut n = Needs::default();
        self.node(e.root(), &mut n);
        n
    }

    fn node(&mut self, node: &Node, n: &mut Needs) {
        match &node.kind {
            NodeKind::Thermo(k) => n.or(keyword(k)),
            NodeKind::Paren(a) | NodeKind::Unary(_, a) => self.node(a, n),
            NodeKind::Binary { lhs, rhs, .. } => {
                self.node(lhs, n);
                self.node(rhs, n);
            }
            NodeKind::Math(_, args) => {
                for a in args {
                    self.node(a, n);
                }
            }
            NodeKind::Reduce { source, .. } | NodeKind::VectorValued { source, .. } => match source
            {
                VectorSource::Compute { id, .. } => n.or(self.compute(id)),
                VectorSource::Variable { name } => n.or(self.variable(name)),
                VectorSource::Fix { .. } => {}
            },
            NodeKind::Compute { id, indices, .. } => {
                n.or(self.compute(id));
                self.indices(indices, n);
            }
            NodeKind::Fix { indices, .. } | NodeKind::CustomAtom { indices, .. } => {
                self.indices(indices, n)
            }
            NodeKind::Variable { name, index } => {
                n.or(self.variable(name));
                if let Some(i) = index {
                    self.indices(std::slice::from_ref(i), n);
                }
            }
            NodeKind::AtomValue { atom, .. } => self.indices(std::slice::from_ref(atom), n),
            NodeKind::Number(_)
            | NodeKind::Version
            | NodeKind::Group { .. }
            | NodeKind::Mask { .. }
            | NodeKind::Special { .. }
            | NodeKind::AtomVector(_) => {}
        }
    }

    fn indices(&mut self, idx: &[Index], n: &mut Needs) {
        for i in idx {
            if let Index::Variable(v) = i {
                n.or(self.variable(v));
            }
        }
    }
}

/// What a thermo keyword reads: `press` is `thermo_press`, the pair virial.
fn keyword(k: &str) -> Needs {
    Needs {
        virial: k == "press",
        ..Needs::default()
    }
}

impl std::fmt::Display for Reader {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Reader::Thermo => write!(f, "thermo"),
            Reader::Dump(id) => write!(f, "dump {id}"),
            Reader::Fix(id) => write!(f, "fix {id}"),
            Reader::EveryStep(what) => write!(f, "{what}"),
        }
    }
}
