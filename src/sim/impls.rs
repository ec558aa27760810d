//! The deck as the styles and the outputs see it: [`Pointers`] and [`OutputPointers`] for
//! [`Sim`], and what of the deck needs the variables' evaluation. Apart from src/sim.rs, so that
//! the deck's state imports only the types it holds: the files that work on the deck (the
//! commands, the run, the variables' evaluation) import it, not the other way round.

use super::*;
use crate::input::variables;
use crate::io::OutputPointers;
use crate::pointers::{Parts, Pointers};

impl Sim {
    /// LAMMPS `Region::prematch`: a moving region's variables evaluated now, for the command
    /// about to match atoms against it (a static region is left as it is).
    pub(crate) fn prematch_region(&mut self, id: &str) -> Result<()> {
        match self.regions.get(id) {
            Some(r) if r.dynamic() => {
                // a union's or intersect's regions move too (LAMMPS RegUnion::pretransform):
                // the copy is brought up to date, then put back
                let mut r = r.clone();
                self.pretransform(&mut r)?;
                self.regions.insert(id.to_string(), r);
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// LAMMPS `Region::pretransform` (and a union's or intersect's, on each of its regions in
    /// turn): the displacement variables, then the angle's.
    fn pretransform(&mut self, r: &mut crate::domain::Region) -> Result<()> {
        if let Some(m) = r.motion.as_mut() {
            let mut d = [0.0; 3];
            for (k, v) in m.dvar.iter().enumerate() {
                if let Some(name) = v {
                    d[k] = crate::input::variables::eval::compute_equal(self, name)?;
                }
            }
            let theta = match &m.theta_var {
                Some(name) => crate::input::variables::eval::compute_equal(self, name)?,
                None => 0.0,
            };
            m.d = d;
            m.theta = theta;
        }
        if let crate::domain::Shape::Union(rs) | crate::domain::Shape::Intersect(rs) = &mut r.shape
        {
            for s in rs {
                self.pretransform(s)?;
            }
        }
        Ok(())
    }
}

/// The styles reach the deck through [`Pointers`], as LAMMPS's styles reach the `LAMMPS`
/// instance's parts through theirs.
impl Pointers for Sim {
    fn sys(&self) -> &System {
        &self.sys
    }
    fn sys_mut(&mut self) -> &mut System {
        &mut self.sys
    }
    fn units(&self) -> Units {
        self.units
    }
    fn dimension(&self) -> usize {
        self.dimension
    }
    fn ntypes(&self) -> usize {
        self.ntypes
    }
    fn atom_style(&self) -> Option<&str> {
        self.atom_style.as_deref()
    }
    fn boundary(&self) -> &Boundary {
        &self.boundary
    }
    fn lattice(&self) -> &Lattice {
        &self.lattice
    }
    fn groups(&self) -> &Groups {
        &self.groups
    }
    fn molecule(&self, id: &str) -> Result<std::sync::Arc<crate::molecule::Molecule>> {
        self.molecules.get(id).cloned().ok_or_else(|| {
            let mut d = Diag::new(
                "no molecule template with this ID (define it with the molecule command)",
            )
            .word(id);
            if let Some(h) =
                crate::error::did_you_mean(id, self.molecules.keys().map(|s| s.as_str()))
            {
                d = d.help(h);
            }
            d
        })
    }
    fn regions(&self) -> &IndexMap<String, Region> {
        &self.regions
    }
    fn region(&self, id: &str) -> Result<&Region> {
        Sim::region(self, id)
    }
    fn prematch_region(&mut self, id: &str) -> Result<()> {
        Sim::prematch_region(self, id)
    }
    fn pair_style(&self) -> Option<&dyn PairStyle> {
        self.pair.as_deref()
    }
    fn newton_pair(&self) -> bool {
        self.newton_pair
    }
    fn comm_vel(&self) -> bool {
        self.comm_vel
    }
    fn comm_tiled(&self) -> bool {
        self.comm_tiled
    }
    fn virial(&self) -> Option<[f64; 6]> {
        self.virial
    }
    fn vatom(&self) -> Option<&[[f64; 6]]> {
        self.vatom.as_deref()
    }
    fn fixes(&self) -> &IndexMap<String, Fix> {
        &self.fixes
    }
    fn fixes_mut(&mut self) -> &mut IndexMap<String, Fix> {
        &mut self.fixes
    }
    fn computes(&self) -> &IndexMap<String, Compute> {
        &self.computes
    }
    fn computes_mut(&mut self) -> &mut IndexMap<String, Compute> {
        &mut self.computes
    }
    fn read_epoch(&self) -> u64 {
        self.read_epoch
    }
    fn next_read_epoch(&mut self) {
        self.read_epoch += 1;
    }
    fn running(&self) -> bool {
        self.running
    }
    fn nruns(&self) -> usize {
        self.nruns
    }
    fn check_mode(&self) -> bool {
        self.check_mode
    }
    fn check_bead(&self) -> Option<Bead> {
        self.check_bead.clone()
    }
    fn create_dirs(&self) -> bool {
        self.create_dirs
    }
    fn line(&mut self, text: &str) {
        self.out.line(text);
    }
    fn note_once(&mut self, text: &str) {
        Sim::note_once(self, text);
    }
    fn warn(&mut self, text: &str) {
        Sim::warn(self, text);
    }
    fn warn_once(&mut self, text: &str) {
        Sim::warn_once(self, text);
    }
    fn variable_style(&self, name: &str) -> Option<&'static str> {
        self.vars.map.get(name).map(|v| v.style())
    }
    fn variable_names(&self) -> Vec<&str> {
        self.vars.map.keys().map(|s| s.as_str()).collect()
    }
    fn compute_equal(&mut self, name: &str) -> Result<f64> {
        variables::eval::compute_equal(self, name)
    }
    fn compute_atom(&mut self, name: &str) -> Result<Vec<f64>> {
        variables::eval::compute_atom(self, name)
    }
    fn compute_vector(&mut self, name: &str) -> Result<Vec<f64>> {
        variables::eval::compute_vector(self, name)
    }
    fn evaluate_equal(&mut self, name: &str) -> Result<f64> {
        variables::eval::evaluate_equal(self, name)
    }
    fn evaluate_text(&mut self, text: &str) -> Result<f64> {
        variables::eval::evaluate_text(self, text)
    }
    fn substitute(&mut self, text: &str) -> Result<String> {
        crate::commands::substitute_all(self, text)
    }
    fn parts(&mut self) -> Parts<'_> {
        Parts {
            sys: &mut self.sys,
            units: &mut self.units,
            units_set: &mut self.units_set,
            atom_style: &mut self.atom_style,
            dimension: &mut self.dimension,
            boundary: &mut self.boundary,
            newton_pair: &mut self.newton_pair,
            comm_vel: &mut self.comm_vel,
            ntypes: &mut self.ntypes,
            groups: &mut self.groups,
            regions: &mut self.regions,
            pair: &mut self.pair,
            fixes: &mut self.fixes,
            computes: &mut self.computes,
        }
    }
}

/// The outputs reach the deck through [`OutputPointers`].
impl OutputPointers for Sim {
    fn out(&mut self) -> &mut Output {
        &mut self.out
    }
    fn thermo(&self) -> &Thermo {
        &self.thermo
    }
    fn thermo_mut(&mut self) -> &mut Thermo {
        &mut self.thermo
    }
    fn dumps(&self) -> &IndexMap<String, Dump> {
        &self.dumps
    }
    fn dumps_mut(&mut self) -> &mut IndexMap<String, Dump> {
        &mut self.dumps
    }
    fn restart(&self) -> Option<&RestartSettings> {
        self.restart.as_ref()
    }
    fn restart_mut(&mut self) -> Option<&mut RestartSettings> {
        self.restart.as_mut()
    }
    fn pending(&self) -> &Pending {
        &self.pending
    }
    fn pending_mut(&mut self) -> &mut Pending {
        &mut self.pending
    }
    fn timers(&self) -> &Timers {
        &self.timers
    }
    fn loop_started(&self) -> Option<Instant> {
        self.loop_started
    }
    fn nthreads(&self) -> usize {
        self.nthreads
    }
    fn run_first(&self) -> i64 {
        self.run_first
    }
    fn run_last(&self) -> i64 {
        self.run_last
    }
    fn current(&self) -> Option<&(Origin, String)> {
        self.current.as_ref()
    }
    fn non_finite(&self) -> Option<Diag> {
        crate::run::stability::non_finite(self)
    }
    fn choose_skin(&self) -> (f64, Option<String>) {
        crate::run::plan::choose_skin(self)
    }
}
